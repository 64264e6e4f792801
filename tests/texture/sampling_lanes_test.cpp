// Every lane width against width 1, bit for bit, and hostile inputs against guarded memory.
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tessera/texture.h"
#include "texture/texture_test_support.h"

namespace tessera {
namespace {

using test::compare_with_width1;
using test::Inputs;
using test::kSpecials;
using test::Lanes;
using test::load_lanes;
using test::random_inputs;

// Groups of lanes laid out as the fragment stage's pixel groups (rows of 8) over a patch of the
// texture, at one scale and angle a group: most groups read each row's two texels as a pair,
// and those that straddle a wrap edge do not.
std::vector<Inputs> coherent_inputs(std::mt19937& rng, int groups, int width, int height) {
    std::uniform_real_distribution<float> coord(-2.0f, 2.0f), lambda(-2.0f, 4.0f),
        angle(0.0f, 6.2832f);
    std::vector<Inputs> inputs;
    for (int g = 0; g < groups; ++g) {
        const float u0 = coord(rng), v0 = coord(rng), a = angle(rng);
        const float step = std::exp2(lambda(rng));
        const float du_dx = step * std::cos(a) / float(width),
                    dv_dx = step * std::sin(a) / float(height);
        const float du_dy = -step * std::sin(a) / float(width),
                    dv_dy = step * std::cos(a) / float(height);
        for (int l = 0; l < 16; ++l) {
            const float x = float(l % 8), y = float(l / 8);
            Inputs in{};
            in.u = u0 + x * du_dx + y * du_dy;
            in.v = v0 + x * dv_dx + y * dv_dy;
            in.dxu = du_dx;
            in.dxv = dv_dx;
            in.dyu = du_dy;
            in.dyv = dv_dy;
            in.lod = std::log2(step);
            in.x = int(in.u * float(width));
            in.y = int(in.v * float(height));
            in.level = g % 3;
            inputs.push_back(in);
        }
    }
    return inputs;
}

template <int N>
void check_width() {
    if constexpr (!simd::kWidthAvailable<N>) {
        GTEST_SKIP() << "width " << N << " is not available in this build (TESSERA_SIMD_WIDTH "
                     << simd::kWidth << ")";
    } else {
        std::mt19937 rng(N);
        const std::pair<int, int> sizes[] = {{1, 1},  {5, 3},   {16, 16}, {37, 1},
                                             {1, 64}, {61, 29}, {64, 32}, {100, 48}};
        for (auto [w, h] : sizes) {
            for (TextureFormat format : {TextureFormat::rgba8, TextureFormat::r32f}) {
                const std::vector<Rgba8> rgba = test::random_rgba8(rng, w * h);
                const std::vector<float> depth = test::random_r32f(rng, w * h, -2.0f, 2.0f);
                const void* texels = format == TextureFormat::rgba8
                                         ? static_cast<const void*>(rgba.data())
                                         : depth.data();
                Result<Texture> t = Texture::create(format, w, h, texels, true);
                ASSERT_TRUE(t.ok());
                const std::string name = std::to_string(w) + "x" + std::to_string(h) +
                                         (format == TextureFormat::rgba8 ? " rgba8" : " r32f");
                compare_with_width1<N>(t->view(), random_inputs(rng, 16 * 24, w, h), name);
                compare_with_width1<N>(t->view(), coherent_inputs(rng, 24, w, h),
                                       name + " coherent");
                if (::testing::Test::HasFatalFailure()) return;
            }
        }
        // An empty view at this width too.
        compare_with_width1<N>(TextureView{}, random_inputs(rng, 32, 1, 1), "empty");
    }
}

TEST(SamplingLanes, Width4MatchesWidth1) { check_width<4>(); }
TEST(SamplingLanes, Width8MatchesWidth1) { check_width<8>(); }
TEST(SamplingLanes, Width16MatchesWidth1) { check_width<16>(); }

// Hostile inputs against texture levels that end (or start) right at an inaccessible page: a
// single texel read outside a level crashes the test. The results must also stay finite and
// within the texel range (test::expect_hostile_inputs_bounded).
template <int N>
void hostile_inputs_all_textures() {
    std::mt19937 rng(77);
    struct Case {
        TextureFormat format;
        int w, h;
    };
    const Case cases[] = {{TextureFormat::rgba8, 1, 1},    {TextureFormat::rgba8, 3, 1},
                          {TextureFormat::rgba8, 1, 5},    {TextureFormat::rgba8, 7, 5},
                          {TextureFormat::rgba8, 8192, 1}, {TextureFormat::r32f, 5, 3},
                          {TextureFormat::r32f, 1, 8192}};
    for (const Case& c : cases) {
        const std::vector<Rgba8> rgba = test::random_rgba8(rng, c.w * c.h);
        const std::vector<float> depth = test::random_r32f(rng, c.w * c.h, -4.0f, 4.0f);
        const void* texels =
            c.format == TextureFormat::rgba8 ? static_cast<const void*>(rgba.data()) : depth.data();
        Result<Texture> t = Texture::create(c.format, c.w, c.h, texels, true);
        ASSERT_TRUE(t.ok());
        // R32F reads (r, 0, 0, 1): its red channel holds the texels' range, the rest 0 to 1.
        const float lo = c.format == TextureFormat::rgba8 ? 0.0f : -4.0f;
        const float hi = c.format == TextureFormat::rgba8 ? 1.0f : 4.0f;
        for (bool at_end : {true, false}) {
            const test::GuardedTexture guarded(t->view(), at_end);
            test::expect_hostile_inputs_bounded<N>(guarded.view(), vec4(lo, 0.0f, 0.0f, 0.0f),
                                                   vec4(hi, 1.0f, 1.0f, 1.0f),
                                                   std::to_string(c.w) + "x" + std::to_string(c.h) +
                                                       (at_end ? " guard after" : " guard before"));
            if (::testing::Test::HasFatalFailure()) return;
        }
    }
}

TEST(SamplingRobustness, HostileInputsStayInsideTheTextureAtWidth1) {
    hostile_inputs_all_textures<1>();
}

TEST(SamplingRobustness, HostileInputsStayInsideTheTextureAtTheBuildWidth) {
    if (simd::kWidth == 1) GTEST_SKIP() << "the build width is 1";
    hostile_inputs_all_textures<simd::kWidth>();
}

}  // namespace
}  // namespace tessera
