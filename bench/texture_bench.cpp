// Texture sampling alone (tessera/texture_sampling.h), per filter, format and lane width:
//
//   BM_Sample/filter:F/format:T/lanes:N   F 0 nearest, 1 bilinear, 2 trilinear; T 0 RGBA8,
//                                         1 R32F; N 4, 8 or 16 (skipped above this unit's ISA)
//
// A 1024x1024 texture with its mip chain (noise, so no two neighbours are alike) is sampled
// once per pixel of a 512x512 view of it, rotated by 30 degrees and scaled so that a pixel step
// is about 1.4 texels of level 0 (lambda about 0.5: trilinear reads levels 0 and 1). The view's
// pixels go in the fragment stage's groups (8x2 for 16 lanes), with uv and its derivatives
// computed beforehand: the loop is the sampler alone. items_per_second counts samples; the
// texels_per_second counter counts the texels the filter weighs (1, 4 or 8 a sample).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "tessera/simd/lanes.h"
#include "tessera/simd/pixel_group.h"
#include "tessera/texture.h"

namespace {

using namespace tessera;

constexpr int kTextureSize = 1024;
constexpr int kView = 512;

const Texture& bench_texture(TextureFormat format) {
    static const std::array<Texture, 2> textures = [] {
        std::mt19937 rng(7);
        std::vector<uint32_t> texels(size_t(kTextureSize) * kTextureSize);
        for (uint32_t& t : texels) t = rng();
        Texture rgba8 =
            Texture::create(TextureFormat::rgba8, kTextureSize, kTextureSize, texels.data(), true)
                .value();
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        std::vector<float> values(texels.size());
        for (float& v : values) v = unit(rng);
        Texture r32f =
            Texture::create(TextureFormat::r32f, kTextureSize, kTextureSize, values.data(), true)
                .value();
        return std::array<Texture, 2>{std::move(rgba8), std::move(r32f)};
    }();
    return textures[format == TextureFormat::rgba8 ? 0 : 1];
}

template <int N>
struct SampleGroups {
    std::vector<Float<N>> u, v;
    Vec2<Float<N>> duv_dx, duv_dy;
};

// The view's uv, pixel group by pixel group.
template <int N>
SampleGroups<N> make_groups() {
    using G = simd::PixelGroup<N>;
    const float angle = 0.5235988f, texels_per_pixel = 1.4f;
    const float step = texels_per_pixel / float(kTextureSize);
    const float c = std::cos(angle) * step, s = std::sin(angle) * step;
    SampleGroups<N> g;
    g.duv_dx = {Float<N>(c), Float<N>(s)};
    g.duv_dy = {Float<N>(-s), Float<N>(c)};
    for (int gy = 0; gy < kView; gy += G::height)
        for (int gx = 0; gx < kView; gx += G::width) {
            alignas(64) float u[N], v[N];
            for (int l = 0; l < N; ++l) {
                const float x = float(gx + l % G::width) + 0.5f;
                const float y = float(gy + l / G::width) + 0.5f;
                u[l] = 0.1f + x * c - y * s;
                v[l] = 0.2f + x * s + y * c;
            }
            g.u.push_back(Float<N>::load(u));
            g.v.push_back(Float<N>::load(v));
        }
    return g;
}

template <int N>
void run_sampler(benchmark::State& state, Filter filter, TextureFormat format) {
    const TextureView view = bench_texture(format).view();
    const Sampler sampler{filter, Wrap::repeat, Wrap::repeat};
    const SampleGroups<N> g = make_groups<N>();
    for (auto _ : state) {
        Vec4<Float<N>> sum(Float<N>(0.0f));
        for (size_t i = 0; i < g.u.size(); ++i)
            sum = sum + sample<N>(view, sampler, {g.u[i], g.v[i]}, g.duv_dx, g.duv_dy);
        benchmark::DoNotOptimize(sum);
    }
    const double samples = double(state.iterations()) * double(kView) * double(kView);
    const int texels = filter == Filter::nearest ? 1 : filter == Filter::bilinear ? 4 : 8;
    state.SetItemsProcessed(int64_t(samples));
    state.counters["texels_per_second"] =
        benchmark::Counter(samples * texels, benchmark::Counter::kIsRate);
}

void BM_Sample(benchmark::State& state) {
    const Filter filter = Filter(state.range(0));
    const TextureFormat format = state.range(1) == 0 ? TextureFormat::rgba8 : TextureFormat::r32f;
    switch (state.range(2)) {
        case 4:
            if constexpr (simd::kWidthAvailable<4>) return run_sampler<4>(state, filter, format);
            break;
        case 8:
            if constexpr (simd::kWidthAvailable<8>) return run_sampler<8>(state, filter, format);
            break;
        case 16:
            if constexpr (simd::kWidthAvailable<16>) return run_sampler<16>(state, filter, format);
            break;
    }
    state.SkipWithError("this build's ISA has no lanes of that width");
}
BENCHMARK(BM_Sample)
    ->ArgNames({"filter", "format", "lanes"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {4, 8, 16}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
