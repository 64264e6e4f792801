// Micro-benchmarks of the hot loops, one stage at a time, so that a regression shows where it
// is: vertex transform, small triangles (vertex + binning + block rasterization), fill
// (fragment loop), each on one thread.
#include <benchmark/benchmark.h>

#include <array>
#include <random>
#include <type_traits>
#include <vector>

#include "tessera/math/mat4.h"
#include "tessera/pipeline.h"

namespace {

using namespace tessera;

void BM_VertexTransform(benchmark::State& state) {
    const mat4 m = mat4::perspective(1.0f, 1.5f, 0.1f, 100.0f) *
                   mat4::look_at({1, 2, 3}, {0, 0, 0}, {0, 1, 0});
    std::vector<vec4> in(1 << 16, vec4(0.5f, 0.25f, -1.0f, 1.0f)), out(in.size());
    for (auto _ : state) {
        for (size_t i = 0; i < in.size(); ++i) out[i] = m * in[i];
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(in.size()));
}
BENCHMARK(BM_VertexTransform);

struct FlatShader {
    using Vertex = vec4;
    static constexpr int varying_count = 2;
    VertexOutput<2> vertex(const Vertex& v) const { return {v, {v.x, v.y}}; }
    template <int N>
    void fragment(const FragmentInput<N, 2>& in, FragmentOutput<N>& out) const {
        out.color = Vec4<Float<N>>(in[0], in[1], Float<N>(0.5f), Float<N>(1.0f));
    }
};

struct Scene {
    std::vector<vec4> vertices;
    std::vector<uint32_t> indices;
};

// Triangles of about `size` pixels at random places of a width x height target.
Scene triangle_soup(int count, float size, int width, int height) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> pos(-1.0f, 1.0f), jitter(-1.0f, 1.0f);
    Scene s;
    const float dx = 2.0f * size / float(width), dy = 2.0f * size / float(height);
    for (int i = 0; i < count; ++i) {
        const float x = pos(rng), y = pos(rng), z = pos(rng) * 0.9f;
        s.vertices.push_back({x, y, z, 1});
        s.vertices.push_back({x + dx * (1 + 0.3f * jitter(rng)), y, z, 1});
        s.vertices.push_back({x, y + dy * (1 + 0.3f * jitter(rng)), z, 1});
        for (int k = 0; k < 3; ++k) s.indices.push_back(uint32_t(3 * i + k));
    }
    return s;
}

// FlatShader's colour into a G-buffer of three targets: RGBA8, RGBA16F and R32F.
struct GBufferShader {
    using Vertex = vec4;
    static constexpr int varying_count = 2;
    static constexpr std::array<ColorFormat, 3> color_formats = {
        ColorFormat::rgba8, ColorFormat::rgba16f, ColorFormat::r32f};
    VertexOutput<2> vertex(const Vertex& v) const { return {v, {v.x, v.y}}; }
    template <int N>
    void fragment(const FragmentInput<N, 2>& in, FragmentOutput<N, 3>& out) const {
        out.color = Vec4<Float<N>>(in[0], in[1], Float<N>(0.5f), Float<N>(1.0f));
        out.more_colors[0] =
            Vec4<Float<N>>(in[0] * Float<N>(4.0f), in[1], in.depth, Float<N>(1.0f));
        out.more_colors[1].x = in.w;
    }
};

struct Targets {
    ColorImage color;
    FloatImage half, single;
    DepthImage depth;
    Targets(int width, int height)
        : color(ColorImage::create(width, height).value()),
          half(FloatImage::create(width, height, ColorFormat::rgba16f).value()),
          single(FloatImage::create(width, height, ColorFormat::r32f).value()),
          depth(DepthImage::create(width, height).value()) {}
    Framebuffer framebuffer(bool gbuffer) {
        Framebuffer f;
        f.color = &color;
        if (gbuffer) f.colors = {nullptr, &half, &single};
        f.depth = &depth;
        return f;
    }
};

template <class S = FlatShader>
void draw_scene(benchmark::State& state, const Scene& scene, const DrawState& draw_state, int width,
                int height) {
    auto pipeline = Pipeline::create({1, 64, 0});
    Targets targets(width, height);
    S shader;
    for (auto _ : state) {
        targets.depth.clear(1.0f);
        auto r = pipeline->draw(shader, std::span<const vec4>(scene.vertices),
                                std::span<const uint32_t>(scene.indices), draw_state,
                                targets.framebuffer(!std::is_same_v<S, FlatShader>));
        if (!r.ok()) state.SkipWithError(r.status().message().c_str());
    }
    const PipelineCounters& c = pipeline->counters();
    const double n = double(state.iterations());
    state.counters["vertex_ms"] = c.vertex_ms / n;
    state.counters["binning_ms"] = c.binning_ms / n;
    state.counters["raster_ms"] = c.raster_ms / n;
    state.counters["fragment_ms"] = c.fragment_ms / n;
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(scene.indices.size() / 3));
}

void BM_SmallTriangles(benchmark::State& state) {
    static const Scene scene = triangle_soup(200000, 3.0f, 1920, 1080);
    DrawState s;
    s.cull = CullMode::none;
    draw_scene(state, scene, s, 1920, 1080);
}
BENCHMARK(BM_SmallTriangles)->Unit(benchmark::kMillisecond);

Scene eight_layers() {
    Scene s;
    for (int layer = 0; layer < 8; ++layer) {
        const float z = 0.9f - 0.2f * float(layer);
        const uint32_t b = uint32_t(s.vertices.size());
        s.vertices.insert(s.vertices.end(),
                          {{-1, -1, z, 1}, {1, -1, z, 1}, {1, 1, z, 1}, {-1, 1, z, 1}});
        s.indices.insert(s.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
    }
    return s;
}

void BM_Fill(benchmark::State& state) {
    static const Scene scene = eight_layers();
    DrawState s;
    s.depth_func = DepthFunc::always;
    // Arg: 0 colour written, 1 blended with BlendState::alpha(), 2 with every factor taking
    // a source (one_minus_dst_color, src_alpha_saturate): blending costs the same whatever
    // its factors.
    if (state.range(0) == 1) s.blend = BlendState::alpha();
    if (state.range(0) == 2) {
        s.blend = BlendState::alpha();
        s.blend.src_color = BlendFactor::one_minus_dst_color;
        s.blend.dst_color = BlendFactor::src_alpha_saturate;
        s.blend.color_op = BlendOp::reverse_subtract;
    }
    draw_scene(state, scene, s, 1920, 1080);
    state.SetItemsProcessed(int64_t(state.iterations()) * 8 * 1920 * 1080);
}
BENCHMARK(BM_Fill)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The same fill into a G-buffer (RGBA8, RGBA16F, R32F: 14 bytes a pixel against BM_Fill's 4).
// Arg: 0 written, 1 every target blended additively.
void BM_FillGBuffer(benchmark::State& state) {
    static const Scene scene = eight_layers();
    DrawState s;
    s.depth_func = DepthFunc::always;
    if (state.range(0) == 1) s.blend = BlendState::additive();
    draw_scene<GBufferShader>(state, scene, s, 1920, 1080);
    state.SetItemsProcessed(int64_t(state.iterations()) * 8 * 1920 * 1080);
}
BENCHMARK(BM_FillGBuffer)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
