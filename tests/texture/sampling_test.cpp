// Sampling rules at width 1: hand-checked cases and an independent double-precision model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tessera/texture.h"
#include "texture/texture_test_support.h"

namespace tessera {
namespace {

using F1 = simd::Float<1>;
using I1 = simd::Int<1>;
using test::Colour;
using test::fetch1;
using test::sample1;
using test::sample_lod1;

float lod1(const TextureView& t, vec2 dx, vec2 dy) {
    return level_of_detail(t, Vec2<F1>(dx.x, dx.y), Vec2<F1>(dy.x, dy.y)).v;
}

void expect_exact(const vec4& got, const vec4& want, const std::string& what = "") {
    EXPECT_EQ(got.x, want.x) << what;
    EXPECT_EQ(got.y, want.y) << what;
    EXPECT_EQ(got.z, want.z) << what;
    EXPECT_EQ(got.w, want.w) << what;
}

void expect_near(const vec4& got, const vec4& want, double tolerance,
                 const std::string& what = "") {
    EXPECT_NEAR(got.x, want.x, tolerance) << what;
    EXPECT_NEAR(got.y, want.y, tolerance) << what;
    EXPECT_NEAR(got.z, want.z, tolerance) << what;
    EXPECT_NEAR(got.w, want.w, tolerance) << what;
}

vec4 mean(std::initializer_list<Rgba8> texels) {
    double sum[4] = {0, 0, 0, 0};
    for (Rgba8 t : texels) {
        sum[0] += t.r;
        sum[1] += t.g;
        sum[2] += t.b;
        sum[3] += t.a;
    }
    const double n = double(texels.size()) * 255.0;
    return {float(sum[0] / n), float(sum[1] / n), float(sum[2] / n), float(sum[3] / n)};
}

Sampler make_sampler(Filter f, Wrap u, Wrap v) {
    Sampler s;
    s.filter = f;
    s.wrap_u = u;
    s.wrap_v = v;
    return s;
}

const Rgba8 A{10, 20, 30, 40}, B{50, 60, 70, 80}, C{90, 100, 110, 120}, D{130, 140, 150, 160};

class TwoByTwo : public ::testing::Test {
  protected:
    void SetUp() override {
        Result<ColorImage> i = ColorImage::create(2, 2);
        ASSERT_TRUE(i.ok());
        image = std::move(*i);
        image.at(0, 0) = A;
        image.at(1, 0) = B;
        image.at(0, 1) = C;
        image.at(1, 1) = D;
        view = image.as_texture();
    }
    ColorImage image;
    TextureView view;
};

TEST_F(TwoByTwo, TexelCentresGiveTheTexelExactly) {
    for (Filter f : test::kFilters) {
        for (Wrap w : test::kWraps) {
            const Sampler s = make_sampler(f, w, w);
            const std::string what = std::string(test::filter_name(f)) + " " + test::wrap_name(w);
            expect_exact(sample1(view, s, 0.25f, 0.25f), to_vec4(A), what);
            expect_exact(sample1(view, s, 0.75f, 0.25f), to_vec4(B), what);
            expect_exact(sample1(view, s, 0.25f, 0.75f), to_vec4(C), what);
            expect_exact(sample1(view, s, 0.75f, 0.75f), to_vec4(D), what);
        }
    }
}

TEST_F(TwoByTwo, BilinearMidpoints) {
    for (Wrap w : test::kWraps) {
        const Sampler s = make_sampler(Filter::bilinear, w, w);
        expect_near(sample1(view, s, 0.5f, 0.5f), mean({A, B, C, D}), 1e-7);
        expect_near(sample1(view, s, 0.5f, 0.25f), mean({A, B}), 1e-7);
        expect_near(sample1(view, s, 0.5f, 0.75f), mean({C, D}), 1e-7);
        expect_near(sample1(view, s, 0.25f, 0.5f), mean({A, C}), 1e-7);
        // A quarter of the way from A's centre to B's.
        expect_near(sample1(view, s, 0.375f, 0.25f), (to_vec4(A) * 3.0f + to_vec4(B)) * 0.25f,
                    1e-6);
    }
}

TEST_F(TwoByTwo, BilinearAtTheEdgesFollowsTheWrap) {
    // u = 0 sits halfway between texel -1 and texel 0.
    const float u0 = 0.0f, u1 = 1.0f, v = 0.25f;
    expect_near(sample1(view, make_sampler(Filter::bilinear, Wrap::repeat, Wrap::repeat), u0, v),
                mean({A, B}), 1e-7);
    expect_near(
        sample1(view, make_sampler(Filter::bilinear, Wrap::clamp_to_edge, Wrap::repeat), u0, v),
        to_vec4(A), 1e-7);
    expect_near(
        sample1(view, make_sampler(Filter::bilinear, Wrap::mirrored_repeat, Wrap::repeat), u0, v),
        to_vec4(A), 1e-7);
    expect_near(sample1(view, make_sampler(Filter::bilinear, Wrap::repeat, Wrap::repeat), u1, v),
                mean({A, B}), 1e-7);
    expect_near(
        sample1(view, make_sampler(Filter::bilinear, Wrap::clamp_to_edge, Wrap::repeat), u1, v),
        to_vec4(B), 1e-7);
    expect_near(
        sample1(view, make_sampler(Filter::bilinear, Wrap::mirrored_repeat, Wrap::repeat), u1, v),
        to_vec4(B), 1e-7);
    // The corner (0, 0): all four texels under repeat, only A under clamp.
    expect_near(sample1(view, make_sampler(Filter::bilinear, Wrap::repeat, Wrap::repeat), 0, 0),
                mean({A, B, C, D}), 1e-7);
    expect_near(
        sample1(view, make_sampler(Filter::bilinear, Wrap::clamp_to_edge, Wrap::clamp_to_edge), 0,
                0),
        to_vec4(A), 1e-7);
}

// A 4x1 and a 1x4 texture of distinct texels T0..T3: which texel do u (or v) = -0.25, 1.25 and
// 2.75 (texel space -1, 5 and 11) pick?
TEST(SamplingWrap, NearestAtOutsideCoordinates) {
    const std::vector<Rgba8> texels = {
        {0, 0, 0, 255}, {1, 0, 0, 255}, {2, 0, 0, 255}, {3, 0, 0, 255}};
    Result<Texture> row = Texture::create(TextureFormat::rgba8, 4, 1, texels.data(), false);
    Result<Texture> column = Texture::create(TextureFormat::rgba8, 1, 4, texels.data(), false);
    ASSERT_TRUE(row.ok() && column.ok());
    struct Case {
        Wrap wrap;
        float coord;
        int texel;
    };
    const Case cases[] = {
        {Wrap::repeat, -0.25f, 3},          {Wrap::repeat, 1.25f, 1},
        {Wrap::repeat, 2.75f, 3},           {Wrap::clamp_to_edge, -0.25f, 0},
        {Wrap::clamp_to_edge, 1.25f, 3},    {Wrap::clamp_to_edge, 2.75f, 3},
        {Wrap::mirrored_repeat, -0.25f, 0}, {Wrap::mirrored_repeat, 1.25f, 2},
        {Wrap::mirrored_repeat, 2.75f, 3},  {Wrap::mirrored_repeat, -1.1f, 3},
        {Wrap::repeat, -1.1f, 3},           {Wrap::mirrored_repeat, 1.6f, 1},
    };
    for (const Case& c : cases) {
        const std::string what =
            std::string(test::wrap_name(c.wrap)) + " at " + std::to_string(c.coord);
        const vec4 want = to_vec4(texels[c.texel]);
        // The other axis uses a different wrap mode on purpose: it must not matter.
        expect_exact(
            sample1(row->view(), make_sampler(Filter::nearest, c.wrap, Wrap::mirrored_repeat),
                    c.coord, 0.5f),
            want, what + " (u)");
        expect_exact(sample1(column->view(), make_sampler(Filter::nearest, Wrap::repeat, c.wrap),
                             0.5f, c.coord),
                     want, what + " (v)");
    }
}

TEST(SamplingWrap, BilinearAtOutsideCoordinates) {
    const std::vector<Rgba8> texels = {
        {0, 0, 0, 255}, {40, 0, 0, 255}, {80, 0, 0, 255}, {120, 0, 0, 255}};
    Result<Texture> row = Texture::create(TextureFormat::rgba8, 4, 1, texels.data(), false);
    ASSERT_TRUE(row.ok());
    const auto red = [&](Wrap w, float u) {
        return sample1(row->view(), make_sampler(Filter::bilinear, w, Wrap::clamp_to_edge), u, 0.5f)
                   .x *
               255.0f;
    };
    // u = -0.25 is texel-space -1.5: halfway between texels -2 and -1.
    EXPECT_NEAR(red(Wrap::repeat, -0.25f), 100.0f, 1e-4);          // T2, T3
    EXPECT_NEAR(red(Wrap::clamp_to_edge, -0.25f), 0.0f, 1e-4);     // T0, T0
    EXPECT_NEAR(red(Wrap::mirrored_repeat, -0.25f), 20.0f, 1e-4);  // T1, T0
    // u = 1.25 is 4.5: texels 4 and 5.
    EXPECT_NEAR(red(Wrap::repeat, 1.25f), 20.0f, 1e-4);            // T0, T1
    EXPECT_NEAR(red(Wrap::clamp_to_edge, 1.25f), 120.0f, 1e-4);    // T3, T3
    EXPECT_NEAR(red(Wrap::mirrored_repeat, 1.25f), 100.0f, 1e-4);  // T3, T2
    // u = 2.75 is 10.5: texels 10 and 11.
    EXPECT_NEAR(red(Wrap::repeat, 2.75f), 100.0f, 1e-4);           // T2, T3
    EXPECT_NEAR(red(Wrap::clamp_to_edge, 2.75f), 120.0f, 1e-4);    // T3, T3
    EXPECT_NEAR(red(Wrap::mirrored_repeat, 2.75f), 100.0f, 1e-4);  // T2, T3
}

TEST(SamplingWrap, MirroredRepeatIsSymmetric) {
    std::mt19937 rng(7);
    const std::vector<Rgba8> texels = test::random_rgba8(rng, 5 * 3);
    Result<Texture> t = Texture::create(TextureFormat::rgba8, 5, 3, texels.data(), false);
    ASSERT_TRUE(t.ok());
    std::uniform_real_distribution<float> coord(0.01f, 0.99f);
    for (Filter f : {Filter::nearest, Filter::bilinear}) {
        const Sampler s = make_sampler(f, Wrap::mirrored_repeat, Wrap::mirrored_repeat);
        for (int i = 0; i < 200; ++i) {
            const float u = coord(rng), v = coord(rng);
            if (f == Filter::nearest) {
                // Stay off texel boundaries, where a rounding may pick either neighbour.
                const float x = u * 5, y = v * 3;
                if (std::fabs(x - std::round(x)) < 1e-3f || std::fabs(y - std::round(y)) < 1e-3f)
                    continue;
            }
            const vec4 at = sample1(t->view(), s, u, v);
            expect_near(sample1(t->view(), s, -u, v), at, 2e-6, "u -> -u");
            expect_near(sample1(t->view(), s, u, -v), at, 2e-6, "v -> -v");
            expect_near(sample1(t->view(), s, 2.0f - u, v), at, 2e-6, "u -> 2 - u");
            expect_near(sample1(t->view(), s, 2.0f + u, 4.0f - v), at, 2e-6, "periodic");
        }
    }
}

TEST(SamplingLod, KnownDerivatives) {
    const std::vector<uint32_t> texels(16 * 8, 0);
    Result<Texture> t = Texture::create(TextureFormat::rgba8, 16, 8, texels.data(), true);
    ASSERT_TRUE(t.ok());
    const TextureView v = t->view();
    EXPECT_EQ(lod1(v, {4.0f / 16, 0}, {0, 0}), 2.0f);
    EXPECT_EQ(lod1(v, {0, 0}, {0, 8.0f / 8}), 3.0f);
    EXPECT_EQ(lod1(v, {1.0f / 16, 0}, {0, 1.0f / 8}), 0.0f);
    EXPECT_EQ(lod1(v, {0.5f / 16, 0}, {0, 0.25f / 8}), -1.0f);
    EXPECT_EQ(lod1(v, {1.0f / 16, 0}, {0, 4.0f / 8}), 2.0f);  // the longer one wins
    EXPECT_EQ(lod1(v, {-4.0f / 16, 0}, {0, 0}), 2.0f);        // the sign does not matter
    EXPECT_NEAR(lod1(v, {3.0f / 16, 4.0f / 8}, {0, 0}), std::log2(5.0), 1e-6);  // |(3, 4)| = 5
    EXPECT_EQ(lod1(v, {0, 0}, {0, 0}), -std::numeric_limits<float>::infinity());
    EXPECT_EQ(lod1(v, {1e30f, 0}, {0, 0}), std::numeric_limits<float>::infinity());
}

TEST(SamplingLod, MatchesReferenceOnRandomDerivatives) {
    const std::vector<uint32_t> texels(64 * 32, 0);
    Result<Texture> t = Texture::create(TextureFormat::rgba8, 64, 32, texels.data(), true);
    ASSERT_TRUE(t.ok());
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> d(-0.2f, 0.2f);
    for (int i = 0; i < 2000; ++i) {
        const vec2 dx{d(rng), d(rng)}, dy{d(rng), d(rng)};
        const double want = test::ref_lod(64, 32, dx.x, dx.y, dy.x, dy.y);
        EXPECT_NEAR(lod1(t->view(), dx, dy), want, 1e-5 * std::max(1.0, std::fabs(want)));
    }
}

// Three constant levels, red, green and blue, built by hand (a mip chain built by the library
// would be constant too).
class ConstantLevels : public ::testing::Test {
  protected:
    void SetUp() override {
        red.assign(16, Rgba8{255, 0, 0, 255});
        green.assign(4, Rgba8{0, 255, 0, 255});
        blue.assign(1, Rgba8{0, 0, 255, 255});
        view.format = TextureFormat::rgba8;
        view.level_count = 3;
        view.levels[0] = {4, 4, red.data()};
        view.levels[1] = {2, 2, green.data()};
        view.levels[2] = {1, 1, blue.data()};
    }
    std::vector<Rgba8> red, green, blue;
    TextureView view;
};

TEST_F(ConstantLevels, TrilinearBlendsTheTwoLevels) {
    const Sampler s = make_sampler(Filter::trilinear, Wrap::repeat, Wrap::repeat);
    const float inf = std::numeric_limits<float>::infinity();
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, 0.5f), {0.5f, 0.5f, 0.0f, 1.0f});
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, 1.5f), {0.0f, 0.5f, 0.5f, 1.0f});
    expect_near(sample_lod1(view, s, 0.3f, 0.6f, 1.25f), {0.0f, 0.75f, 0.25f, 1.0f}, 1e-6);
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, 0.0f), {1, 0, 0, 1});
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, -3.0f), {1, 0, 0, 1});  // magnification
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, 1.0f), {0, 1, 0, 1});
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, 2.0f), {0, 0, 1, 1});
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, 7.0f), {0, 0, 1, 1});  // past the last
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, inf), {0, 0, 1, 1});
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, -inf), {1, 0, 0, 1});
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, std::nanf("")), {1, 0, 0, 1});
    // Through the derivatives: |duv_dx * size| = sqrt(2) -> lambda = 0.5.
    expect_near(sample1(view, s, 0.3f, 0.6f, {std::sqrt(2.0f) / 4, 0}, {0, 0}),
                {0.5f, 0.5f, 0.0f, 1.0f}, 1e-6);
    expect_near(sample1(view, s, 0.3f, 0.6f, {0, 0}, {0, 2 * std::sqrt(2.0f) / 4}),
                {0.0f, 0.5f, 0.5f, 1.0f}, 1e-6);
}

TEST_F(ConstantLevels, NearestAndBilinearIgnoreTheLevelOfDetail) {
    for (Filter f : {Filter::nearest, Filter::bilinear}) {
        const Sampler s = make_sampler(f, Wrap::repeat, Wrap::repeat);
        expect_exact(sample_lod1(view, s, 0.3f, 0.6f, 1.5f), {1, 0, 0, 1});
        expect_exact(sample1(view, s, 0.3f, 0.6f, {1, 1}, {1, 1}), {1, 0, 0, 1});
    }
}

TEST_F(ConstantLevels, TrilinearUsesOnlyTheUsableLevels) {
    const Sampler s = make_sampler(Filter::trilinear, Wrap::repeat, Wrap::repeat);
    view.levels[2].texels = nullptr;  // a broken view: level 2 cannot be read
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, 2.0f), {0, 1, 0, 1});
    view.level_count = 1;
    expect_exact(sample_lod1(view, s, 0.3f, 0.6f, 2.0f), {1, 0, 0, 1});
}

TEST(Sampling, TrilinearMagnificationIsBilinearExactly) {
    std::mt19937 rng(11);
    const std::vector<Rgba8> texels = test::random_rgba8(rng, 9 * 6);
    Result<Texture> t = Texture::create(TextureFormat::rgba8, 9, 6, texels.data(), true);
    ASSERT_TRUE(t.ok());
    std::uniform_real_distribution<float> coord(-2.0f, 3.0f), lod(-10.0f, 0.0f);
    for (Wrap w : test::kWraps) {
        const Sampler tri = make_sampler(Filter::trilinear, w, w);
        const Sampler bi = make_sampler(Filter::bilinear, w, w);
        for (int i = 0; i < 200; ++i) {
            const float u = coord(rng), v = coord(rng);
            expect_exact(sample_lod1(t->view(), tri, u, v, lod(rng)), sample1(t->view(), bi, u, v));
        }
    }
}

TEST(Sampling, R32fReadsAsRedWithOpaqueAlpha) {
    Result<DepthImage> depth = DepthImage::create(2, 1);
    ASSERT_TRUE(depth.ok());
    depth->at(0, 0) = 0.25f;
    depth->at(1, 0) = -3.5f;
    const TextureView v = depth->as_texture();
    const Sampler nearest = make_sampler(Filter::nearest, Wrap::clamp_to_edge, Wrap::repeat);
    const Sampler bilinear = make_sampler(Filter::bilinear, Wrap::clamp_to_edge, Wrap::repeat);
    expect_exact(sample1(v, nearest, 0.25f, 0.5f), {0.25f, 0, 0, 1});
    expect_exact(sample1(v, nearest, 0.75f, 0.5f), {-3.5f, 0, 0, 1});
    expect_exact(sample1(v, bilinear, 0.5f, 0.5f), {(0.25f - 3.5f) / 2, 0, 0, 1});
    expect_exact(fetch1(v, 0, 1, 0), {-3.5f, 0, 0, 1});
}

TEST(Sampling, FetchClampsCoordinatesAndLevel) {
    std::mt19937 rng(2);
    const std::vector<Rgba8> texels = test::random_rgba8(rng, 6 * 4);
    Result<Texture> t = Texture::create(TextureFormat::rgba8, 6, 4, texels.data(), true);
    ASSERT_TRUE(t.ok());
    const TextureView v = t->view();
    const auto texel = [&](int x, int y) { return to_vec4(texels[y * 6 + x]); };
    expect_exact(fetch1(v, 0, 3, 2), texel(3, 2));
    expect_exact(fetch1(v, 0, -5, 2), texel(0, 2));
    expect_exact(fetch1(v, 0, 100, -1), texel(5, 0));
    expect_exact(fetch1(v, 0, INT32_MIN, INT32_MAX), texel(0, 3));
    expect_exact(fetch1(v, -3, 1, 1), texel(1, 1));
    Rgba8 last;
    std::memcpy(&last, v.levels[v.level_count - 1].texels, 4);
    expect_exact(fetch1(v, 99, 7, 7), to_vec4(last));
}

TEST(Sampling, EmptyOrBrokenViewsGiveOpaqueBlack) {
    TextureView empty;
    TextureView null_texels;
    null_texels.level_count = 1;
    null_texels.levels[0] = {4, 4, nullptr};
    const uint32_t texel = 0xffffffffu;
    TextureView zero_size;
    zero_size.level_count = 1;
    zero_size.levels[0] = {0, 4, &texel};
    TextureView too_big;
    too_big.level_count = 1;
    too_big.levels[0] = {100000, 100000, &texel};
    TextureView bad_format;
    bad_format.format = static_cast<TextureFormat>(9);
    bad_format.level_count = 1;
    bad_format.levels[0] = {1, 1, &texel};
    for (const TextureView* v : {&empty, &null_texels, &zero_size, &too_big, &bad_format}) {
        for (Filter f : test::kFilters) {
            const Sampler s = make_sampler(f, Wrap::repeat, Wrap::repeat);
            expect_exact(sample1(*v, s, 0.5f, 0.5f, {0.1f, 0}, {0, 0.1f}), {0, 0, 0, 1});
            expect_exact(sample_lod1(*v, s, 0.5f, 0.5f, 1.0f), {0, 0, 0, 1});
        }
        expect_exact(fetch1(*v, 0, 0, 0), {0, 0, 0, 1});
    }
}

TEST(Sampling, ImageViewsSampleLikeTextures) {
    Result<ColorImage> image = ColorImage::create(3, 3);
    ASSERT_TRUE(image.ok());
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x) image->at(x, y) = {uint8_t(x * 100), uint8_t(y * 100), 0, 255};
    Result<Texture> t = Texture::from_image(*image, true);
    ASSERT_TRUE(t.ok());
    const Sampler s = make_sampler(Filter::bilinear, Wrap::repeat, Wrap::clamp_to_edge);
    for (float u : {0.1f, 0.5f, 0.93f})
        for (float v : {0.0f, 0.4f, 1.0f})
            expect_exact(sample1(image->as_texture(), s, u, v), sample1(t->view(), s, u, v));
}

// Every filter and every pair of wrap modes against the double-precision model, on textures
// of awkward sizes, RGBA8 and R32F.
TEST(Sampling, MatchesReferenceModel) {
    std::mt19937 rng(2024);
    const std::pair<int, int> sizes[] = {{1, 1},   {2, 2},  {3, 5}, {7, 4},
                                         {16, 16}, {13, 1}, {1, 9}, {33, 17}};
    std::uniform_real_distribution<float> coord(-3.0f, 3.0f), lod(-2.0f, 7.0f), angle(0, 6.2832f);
    int compared = 0;
    for (auto [w, h] : sizes) {
        for (TextureFormat format : {TextureFormat::rgba8, TextureFormat::r32f}) {
            const std::vector<Rgba8> rgba = test::random_rgba8(rng, w * h);
            const std::vector<float> depth = test::random_r32f(rng, w * h, -4.0f, 4.0f);
            const void* texels = format == TextureFormat::rgba8
                                     ? static_cast<const void*>(rgba.data())
                                     : depth.data();
            Result<Texture> t = Texture::create(format, w, h, texels, true);
            ASSERT_TRUE(t.ok());
            const TextureView view = t->view();
            const test::RefTexture ref = test::reference_of(view);
            const double scale = format == TextureFormat::rgba8 ? 1.0 : 4.0;
            for (Filter f : test::kFilters) {
                for (Wrap wu : test::kWraps) {
                    for (Wrap wv : test::kWraps) {
                        const Sampler s = make_sampler(f, wu, wv);
                        for (int i = 0; i < 60; ++i) {
                            const float u = coord(rng), v = coord(rng);
                            // Derivatives of a wanted length, in a random direction.
                            const float rho = std::exp2(lod(rng)), a = angle(rng);
                            const vec2 dx{rho * std::cos(a) / w, rho * std::sin(a) / h};
                            const vec2 dy{-dx.y * 0.5f * h / w, dx.x * 0.5f * w / h};
                            if (f == Filter::nearest) {
                                const double x = double(u) * w, y = double(v) * h;
                                if (std::fabs(x - std::round(x)) < 1e-4 ||
                                    std::fabs(y - std::round(y)) < 1e-4)
                                    continue;
                            }
                            const double lambda = test::ref_lod(w, h, dx.x, dx.y, dy.x, dy.y);
                            const Colour want = test::ref_sample(ref, s, u, v, lambda);
                            const vec4 got = sample1(view, s, u, v, dx, dy);
                            const std::string what =
                                std::to_string(w) + "x" + std::to_string(h) + " " +
                                test::filter_name(f) + " " + test::wrap_name(wu) + "/" +
                                test::wrap_name(wv) + " uv " + std::to_string(u) + "," +
                                std::to_string(v) + " lambda " + std::to_string(lambda);
                            expect_near(
                                got,
                                {float(want[0]), float(want[1]), float(want[2]), float(want[3])},
                                2e-5 * scale, what);
                            ++compared;
                        }
                    }
                }
            }
        }
    }
    EXPECT_GT(compared, 20000);
}

}  // namespace
}  // namespace tessera
