// RGBA16F and RGBA32F textures: creation and its errors, mip levels against box averages worked
// out here (by hand, and by an area-overlap model), sampling against hand-computed values and the
// double-precision model of texture_test_support.h, every lane width against width 1 bit for
// bit, and hostile inputs against guarded memory. Texels are decoded and halves rounded by the
// tests' own reference (math/half_reference.h), never by the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "math/half_reference.h"
#include "tessera/texture.h"
#include "texture/texture_test_support.h"

namespace tessera {
namespace {

using F1 = simd::Float<1>;
using I1 = simd::Int<1>;
using test::Colour;
using test::operator+;
using test::operator*;
using test::compare_with_width1;
using test::fetch1;
using test::Inputs;
using test::kSpecials;
using test::Lanes;
using test::load_lanes;
using test::random_inputs;
using test::sample1;
using test::sample_lod1;

constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr TextureFormat kWideFormats[] = {TextureFormat::rgba16f, TextureFormat::rgba32f};

const char* format_name(TextureFormat f) {
    return f == TextureFormat::rgba16f ? "rgba16f" : "rgba32f";
}

// The half whose value is exactly `value` (the tests' texels are chosen representable), found
// among every half's value, keyed by the double's bits so that -0 and +0 differ.
uint16_t exact_half(double value) {
    static const std::map<uint64_t, uint16_t> halves = [] {
        std::map<uint64_t, uint16_t> m;
        for (uint32_t h = 0; h <= 0xffffu; ++h) {
            if (!test::half_is_nan(uint16_t(h)))
                m[std::bit_cast<uint64_t>(test::ref_half_value(uint16_t(h)))] = uint16_t(h);
        }
        return m;
    }();
    const auto it = halves.find(std::bit_cast<uint64_t>(value));
    if (it == halves.end()) {
        ADD_FAILURE() << value << " is no half";
        return 0;
    }
    return it->second;
}

double half_value(uint16_t h) {
    return test::half_is_nan(h) ? std::numeric_limits<double>::quiet_NaN()
                                : test::ref_half_value(h);
}

// Texels of one of the wide formats as the words Texture::create takes, with their values.
struct WideTexels {
    TextureFormat format;
    int width, height;
    std::vector<uint32_t> words;

    WideTexels(TextureFormat f, int w, int h)
        : format(f), width(w), height(h), words(size_t(w) * size_t(h) * texel_bytes(f) / 4) {}
    unsigned char* texel(int x, int y) {
        return reinterpret_cast<unsigned char*>(words.data()) +
               (size_t(y) * size_t(width) + size_t(x)) * texel_bytes(format);
    }
    // `c` must be representable in the format.
    void set(int x, int y, const vec4& c) {
        if (format == TextureFormat::rgba32f) {
            std::memcpy(texel(x, y), &c, 16);
        } else {
            const uint16_t h[4] = {exact_half(c.x), exact_half(c.y), exact_half(c.z),
                                   exact_half(c.w)};
            std::memcpy(texel(x, y), h, 8);
        }
    }
};

// A texel of `format` at `texel`, decoded here.
Colour decode(TextureFormat format, const void* texel) {
    if (format == TextureFormat::rgba32f) {
        float f[4];
        std::memcpy(f, texel, 16);
        return {f[0], f[1], f[2], f[3]};
    }
    uint16_t h[4];
    std::memcpy(h, texel, 8);
    return {half_value(h[0]), half_value(h[1]), half_value(h[2]), half_value(h[3])};
}

const unsigned char* level_texel(const TextureView& v, int level, int x, int y) {
    const TextureLevel& l = v.levels[level];
    return static_cast<const unsigned char*>(l.texels) +
           (size_t(y) * size_t(l.width) + size_t(x)) * texel_bytes(v.format);
}

test::RefTexture reference_of(const TextureView& view) {
    test::RefTexture ref;
    for (int l = 0; l < view.level_count; ++l) {
        test::RefLevel r{view.levels[l].width, view.levels[l].height, {}};
        for (int y = 0; y < r.height; ++y)
            for (int x = 0; x < r.width; ++x)
                r.texels.push_back(decode(view.format, level_texel(view, l, x, y)));
        ref.levels.push_back(std::move(r));
    }
    return ref;
}

// Random texels in [-4, 4]: floats on a grid of 2^-16 (so that the box filter's sums in double
// are exact and a model can reproduce them), any half of that range.
WideTexels random_texels(std::mt19937& rng, TextureFormat format, int w, int h) {
    WideTexels t(format, w, h);
    std::uniform_int_distribution<int> grid(-262144, 262144), exponent(0, 16), mantissa(0, 1023),
        sign(0, 1);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            if (format == TextureFormat::rgba32f) {
                float f[4];
                for (float& c : f) c = float(grid(rng)) * 0x1p-16f;
                std::memcpy(t.texel(x, y), f, 16);
            } else {
                uint16_t half[4];
                for (uint16_t& c : half)
                    c = uint16_t((sign(rng) << 15) | (exponent(rng) << 10) | mantissa(rng));
                std::memcpy(t.texel(x, y), half, 8);
            }
        }
    }
    return t;
}

Result<Texture> make_texture(const WideTexels& t, bool mips) {
    return Texture::create(t.format, t.width, t.height, t.words.data(), mips);
}

Sampler make_sampler(Filter f, Wrap u, Wrap v) {
    Sampler s;
    s.filter = f;
    s.wrap_u = u;
    s.wrap_v = v;
    return s;
}

void expect_same_bits(const vec4& got, const vec4& want, const std::string& what = "") {
    for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(std::bit_cast<uint32_t>(got[c]), std::bit_cast<uint32_t>(want[c]))
            << what << " channel " << c << ": " << got[c] << " vs " << want[c];
    }
}

void expect_near(const vec4& got, const Colour& want, double tolerance,
                 const std::string& what = "") {
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[c], want[c], tolerance) << what << " channel " << c;
}

Colour colour(const vec4& c) { return {c.x, c.y, c.z, c.w}; }

// ---------------------------------------------------------------------------------------------
// Creation

TEST(FloatTextureCreate, TexelBytesFollowTheFormat) {
    static_assert(texel_bytes(TextureFormat::rgba8) == 4);
    static_assert(texel_bytes(TextureFormat::r32f) == 4);
    static_assert(texel_bytes(TextureFormat::rgba16f) == 8);
    static_assert(texel_bytes(TextureFormat::rgba32f) == 16);
    static_assert(int(TextureFormat::rgba8) == 0 && int(TextureFormat::r32f) == 1 &&
                  int(TextureFormat::rgba16f) == 2 && int(TextureFormat::rgba32f) == 3);
}

TEST(FloatTextureCreate, CopiesEveryByteOfBothFormats) {
    for (TextureFormat format : kWideFormats) {
        WideTexels t(format, 3, 2);
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x) t.set(x, y, {float(x), -float(y), 0.5f * x, 1.0f + y});
        Result<Texture> texture = make_texture(t, false);
        ASSERT_TRUE(texture.ok()) << texture.status().message();
        EXPECT_EQ(texture->format(), format);
        EXPECT_EQ(texture->level_count(), 1);
        EXPECT_EQ(texture->width(), 3);
        EXPECT_EQ(texture->height(), 2);
        const TextureView v = texture->view();
        EXPECT_EQ(v.format, format);
        EXPECT_NE(v.levels[0].texels, static_cast<const void*>(t.words.data()));  // a copy
        EXPECT_EQ(std::memcmp(v.levels[0].texels, t.words.data(), 6 * texel_bytes(format)), 0)
            << format_name(format);
    }
}

TEST(FloatTextureCreate, RgbaHalvesAreInChannelOrderInLittleEndianWords) {
    // r in the low half of word 0, g in its high half, b and a likewise in word 1.
    const uint32_t words[2] = {0x4000u << 16 | 0x3c00u, 0xbc00u << 16 | 0x3800u};  // 1, 2, .5, -1
    Result<Texture> t = Texture::create(TextureFormat::rgba16f, 1, 1, words, false);
    ASSERT_TRUE(t.ok());
    expect_same_bits(fetch1(t->view(), 0, 0, 0), {1.0f, 2.0f, 0.5f, -1.0f});
}

TEST(FloatTextureCreate, RejectsUnknownFormatsNamingAllFour) {
    const uint32_t texel[4] = {};
    for (int f : {4, 7, -1}) {
        Result<Texture> t = Texture::create(static_cast<TextureFormat>(f), 1, 1, texel, false);
        ASSERT_FALSE(t.ok());
        EXPECT_EQ(t.status().code(), ErrorCode::invalid_argument);
        for (const char* name : {"rgba8", "r32f", "rgba16f", "rgba32f"})
            EXPECT_NE(t.status().message().find(name), std::string::npos) << t.status().message();
    }
}

TEST(FloatTextureCreate, RejectsBadSizesAndNullTexels) {
    const std::vector<uint32_t> texels(64, 0);
    for (TextureFormat format : kWideFormats) {
        for (auto [w, h] : std::vector<std::pair<int, int>>{
                 {0, 1}, {1, 0}, {-1, 4}, {8193, 1}, {1, 8193}, {100000, 100000}}) {
            Result<Texture> t = Texture::create(format, w, h, texels.data(), true);
            ASSERT_FALSE(t.ok()) << w << "x" << h;
            EXPECT_EQ(t.status().code(), ErrorCode::invalid_argument);
        }
        Result<Texture> t = Texture::create(format, 4, 4, nullptr, false);
        ASSERT_FALSE(t.ok());
        EXPECT_EQ(t.status().code(), ErrorCode::invalid_argument);
        EXPECT_NE(t.status().message().find("null"), std::string::npos) << t.status().message();
    }
}

TEST(FloatTextureCreate, LongRowHasTheWholeChain) {
    for (TextureFormat format : kWideFormats) {
        WideTexels t(format, 8192, 1);
        for (int x = 0; x < 8192; ++x) t.set(x, 0, {1.5f, -2.0f, 0.25f, 1.0f});
        Result<Texture> texture = make_texture(t, true);
        ASSERT_TRUE(texture.ok());
        ASSERT_EQ(texture->level_count(), 14);
        const TextureView v = texture->view();
        EXPECT_EQ(v.levels[13].width, 1);
        expect_same_bits(fetch1(v, 13, 0, 0), {1.5f, -2.0f, 0.25f, 1.0f}, format_name(format));
    }
}

// ---------------------------------------------------------------------------------------------
// Mip levels

TEST(FloatTextureMips, EvenSizesAverageEachChannel) {
    // 4x2 -> 2x1 -> 1x1, texel (x, y) = (x + 4y, -2x, y / 4, 1): every average is exact.
    for (TextureFormat format : kWideFormats) {
        WideTexels t(format, 4, 2);
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 4; ++x) t.set(x, y, {float(x + 4 * y), -2.0f * x, 0.25f * y, 1});
        Result<Texture> texture = make_texture(t, true);
        ASSERT_TRUE(texture.ok());
        ASSERT_EQ(texture->level_count(), 3);
        const TextureView v = texture->view();
        const std::string name = format_name(format);
        // (0 + 1 + 4 + 5) / 4, (0 - 2 + 0 - 2) / 4, (0 + 0 + .25 + .25) / 4
        expect_same_bits(fetch1(v, 1, 0, 0), {2.5f, -1.0f, 0.125f, 1.0f}, name);
        // (2 + 3 + 6 + 7) / 4, (-4 - 6 - 4 - 6) / 4
        expect_same_bits(fetch1(v, 1, 1, 0), {4.5f, -5.0f, 0.125f, 1.0f}, name);
        expect_same_bits(fetch1(v, 2, 0, 0), {3.5f, -3.0f, 0.125f, 1.0f}, name);
    }
}

TEST(FloatTextureMips, ThreeByThreeIsTheMeanOfNine) {
    // 3 -> 1 weighs the three texels of an axis 1/3 each, so 3x3 -> 1x1 is the plain mean.
    for (TextureFormat format : kWideFormats) {
        WideTexels t(format, 3, 3);
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 3; ++x) {
                const int k = 3 * y + x;  // 0 .. 8
                t.set(x, y, {float(k + 1), float(k * k), -0.5f * k, 2.0f});
            }
        Result<Texture> texture = make_texture(t, true);
        ASSERT_TRUE(texture.ok());
        ASSERT_EQ(texture->level_count(), 2);
        // 45 / 9, (0 + 1 + ... + 64) / 9 = 204 / 9, -0.5 * 36 / 9, 2
        const double g = 204.0 / 9.0;
        const float want_g = format == TextureFormat::rgba32f
                                 ? float(g)
                                 : float(test::ref_half_value(test::ref_half_from_float(float(g))));
        expect_same_bits(fetch1(texture->view(), 1, 0, 0), {5.0f, want_g, -2.0f, 2.0f},
                         format_name(format));
    }
}

TEST(FloatTextureMips, FiveByThreeWeighsTheMiddleColumnIntoBoth) {
    // 5 -> 2: weights (2, 2, 1) / 5 over columns 0..2 and (1, 2, 2) / 5 over columns 2..4; 3 -> 1:
    // (1, 1, 1) / 3. Texel (x, y) = (column value, row value, 1, 0).
    const float column[5] = {5.0f, 10.0f, 20.0f, -5.0f, 0.0f};
    const float row[3] = {3.0f, 6.0f, -3.0f};
    for (TextureFormat format : kWideFormats) {
        WideTexels t(format, 5, 3);
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 5; ++x) t.set(x, y, {column[x], row[y], 1.0f, 0.0f});
        Result<Texture> texture = make_texture(t, true);
        ASSERT_TRUE(texture.ok());
        ASSERT_EQ(texture->level_count(), 3);  // 5x3, 2x1, 1x1
        const TextureView v = texture->view();
        const std::string name = format_name(format);
        // (2*5 + 2*10 + 20) / 5 = 10, (20 - 2*5 + 0) / 5 = 2; rows (3 + 6 - 3) / 3 = 2.
        expect_same_bits(fetch1(v, 1, 0, 0), {10.0f, 2.0f, 1.0f, 0.0f}, name);
        expect_same_bits(fetch1(v, 1, 1, 0), {2.0f, 2.0f, 1.0f, 0.0f}, name);
        expect_same_bits(fetch1(v, 2, 0, 0), {6.0f, 2.0f, 1.0f, 0.0f}, name);
    }
}

TEST(FloatTextureMips, Rgba32fAveragesInDouble) {
    // 2^24 + 1 + 1 + 1 = 16777219, / 4 = 4194304.75: a tie between the floats 4194304.5 and
    // 4194305, to the even 4194305. Summing in float would lose each 1 (2^24 + 1 = 2^24).
    WideTexels t(TextureFormat::rgba32f, 2, 2);
    t.set(0, 0, {16777216.0f, 0.1f, 1.0f, 0.0f});
    t.set(1, 0, {1.0f, 0.2f, 1.0f, 0.0f});
    t.set(0, 1, {1.0f, 0.3f, 1.0f, 0.0f});
    t.set(1, 1, {1.0f, 0.4f, 1.0f, 1.0f});
    Result<Texture> texture = make_texture(t, true);
    ASSERT_TRUE(texture.ok());
    const float g = float((double(0.1f) + double(0.2f) + double(0.3f) + double(0.4f)) / 4.0);
    expect_same_bits(fetch1(texture->view(), 1, 0, 0), {4194305.0f, g, 1.0f, 0.25f});
}

TEST(FloatTextureMips, Rgba16fRoundsTheAverageToTheEvenHalf) {
    const float ulp = 0x1p-10f;  // of the halves in [1, 2)
    WideTexels t(TextureFormat::rgba16f, 2, 1);
    t.set(0, 0, {1.0f, 1.0f + ulp, 65504.0f, 0x1p-24f});
    t.set(1, 0, {1.0f + ulp, 1.0f + 2 * ulp, 65504.0f, 0.0f});
    Result<Texture> texture = make_texture(t, true);
    ASSERT_TRUE(texture.ok());
    uint16_t h[4];
    std::memcpy(h, texture->view().levels[1].texels, 8);
    EXPECT_EQ(h[0], 0x3c00u);  // 1 + ulp/2: a tie, down to the even 1
    EXPECT_EQ(h[1], 0x3c02u);  // 1 + 3 ulp/2: a tie, up to the even 1 + 2 ulp
    EXPECT_EQ(h[2], 0x7bffu);  // the largest half stays itself
    EXPECT_EQ(h[3], 0x0000u);  // 2^-25: a tie, down to 0
}

// The box filter as areas: destination texel i of an axis covers source texels [i * src / dst,
// (i + 1) * src / dst), which in units of 1 / dst is [i * src, (i + 1) * src); its weights are
// its overlaps with each source texel [j * dst, (j + 1) * dst), of total src.
std::vector<std::vector<double>> area_weights(int src, int dst) {
    std::vector<std::vector<double>> w(size_t(dst), std::vector<double>(size_t(src), 0.0));
    for (int i = 0; i < dst; ++i) {
        for (int j = 0; j < src; ++j) {
            const long long lo = std::max<long long>(1LL * i * src, 1LL * j * dst);
            const long long hi = std::min<long long>(1LL * (i + 1) * src, 1LL * (j + 1) * dst);
            w[size_t(i)][size_t(j)] = double(std::max(0LL, hi - lo));
        }
    }
    return w;
}

// The next level as the format stores it: each channel's area-weighted sum in double (exact for
// these texels), divided once, rounded to float, and for RGBA16F to a half.
std::vector<uint32_t> model_next_level(TextureFormat format, int w, int h,
                                       const std::vector<Colour>& texels, int dw, int dh) {
    const auto wx = area_weights(w, dw), wy = area_weights(h, dh);
    std::vector<uint32_t> words(size_t(dw) * size_t(dh) * texel_bytes(format) / 4);
    auto* bytes = reinterpret_cast<unsigned char*>(words.data());
    for (int y = 0; y < dh; ++y) {
        for (int x = 0; x < dw; ++x) {
            float avg[4];
            for (int c = 0; c < 4; ++c) {
                double sum = 0.0;
                for (int j = 0; j < h; ++j)
                    for (int i = 0; i < w; ++i)
                        sum += wy[size_t(y)][size_t(j)] * wx[size_t(x)][size_t(i)] *
                               texels[size_t(j) * size_t(w) + size_t(i)][c];
                avg[c] = float(sum / (double(w) * double(h)));  // the weights' total
            }
            unsigned char* out = bytes + (size_t(y) * size_t(dw) + size_t(x)) * texel_bytes(format);
            if (format == TextureFormat::rgba32f) {
                std::memcpy(out, avg, 16);
            } else {
                const uint16_t half[4] = {
                    test::ref_half_from_float(avg[0]), test::ref_half_from_float(avg[1]),
                    test::ref_half_from_float(avg[2]), test::ref_half_from_float(avg[3])};
                std::memcpy(out, half, 8);
            }
        }
    }
    return words;
}

TEST(FloatTextureMips, EveryLevelMatchesTheAreaModel) {
    std::mt19937 rng(5);
    int compared = 0;
    const std::pair<int, int> sizes[] = {{2, 2}, {3, 3}, {5, 3},  {7, 1},   {1, 9},
                                         {6, 5}, {9, 7}, {16, 4}, {13, 11}, {31, 2}};
    for (TextureFormat format : kWideFormats) {
        for (auto [w, h] : sizes) {
            const WideTexels t = random_texels(rng, format, w, h);
            Result<Texture> texture = make_texture(t, true);
            ASSERT_TRUE(texture.ok());
            const TextureView v = texture->view();
            for (int l = 1; l < v.level_count; ++l) {
                const test::RefLevel src = reference_of(v).levels[size_t(l - 1)];
                const std::vector<uint32_t> want =
                    model_next_level(format, src.width, src.height, src.texels, v.levels[l].width,
                                     v.levels[l].height);
                EXPECT_EQ(std::memcmp(v.levels[l].texels, want.data(), want.size() * 4), 0)
                    << format_name(format) << " " << w << "x" << h << " level " << l;
                ++compared;
            }
        }
    }
    EXPECT_EQ(compared, 2 * 25);  // every level past 0 of the ten sizes, in both formats
}

// ---------------------------------------------------------------------------------------------
// Sampling

// 2x2: A B / C D, every value exact in both formats.
const vec4 A{1.0f, 2.0f, -4.0f, 0.5f}, B{3.0f, -2.0f, 8.0f, 1.0f}, C{0.25f, 0.0f, 16.0f, 0.0f},
    D{-1.0f, 6.0f, 0.0f, 0.75f};

Result<Texture> two_by_two(TextureFormat format, bool mips) {
    WideTexels t(format, 2, 2);
    t.set(0, 0, A);
    t.set(1, 0, B);
    t.set(0, 1, C);
    t.set(1, 1, D);
    return make_texture(t, mips);
}

Colour weighted(double a, const vec4& p, double b, const vec4& q, double c = 0, const vec4& r = {},
                double d = 0, const vec4& s = {}) {
    return a * colour(p) + b * colour(q) + c * colour(r) + d * colour(s);
}

TEST(FloatTextureSampling, TexelCentresGiveTheTexelExactly) {
    for (TextureFormat format : kWideFormats) {
        Result<Texture> t = two_by_two(format, true);
        ASSERT_TRUE(t.ok());
        for (Filter f : test::kFilters) {
            for (Wrap w : test::kWraps) {
                const Sampler s = make_sampler(f, w, w);
                const std::string what = std::string(format_name(format)) + " " +
                                         test::filter_name(f) + " " + test::wrap_name(w);
                expect_same_bits(sample1(t->view(), s, 0.25f, 0.25f), A, what);
                expect_same_bits(sample1(t->view(), s, 0.75f, 0.25f), B, what);
                expect_same_bits(sample1(t->view(), s, 0.25f, 0.75f), C, what);
                expect_same_bits(sample1(t->view(), s, 0.75f, 0.75f), D, what);
            }
        }
    }
}

TEST(FloatTextureSampling, NearestPicksTheTexelUnderTheCoordinate) {
    for (TextureFormat format : kWideFormats) {
        Result<Texture> t = two_by_two(format, false);
        ASSERT_TRUE(t.ok());
        const Sampler s = make_sampler(Filter::nearest, Wrap::repeat, Wrap::repeat);
        expect_same_bits(sample1(t->view(), s, 0.49f, 0.01f), A);
        expect_same_bits(sample1(t->view(), s, 0.5f, 0.01f), B);
        expect_same_bits(sample1(t->view(), s, 0.01f, 0.99f), C);
        expect_same_bits(sample1(t->view(), s, 0.51f, 0.5f), D);
    }
}

TEST(FloatTextureSampling, BilinearWeighsAllFourChannels) {
    for (TextureFormat format : kWideFormats) {
        Result<Texture> t = two_by_two(format, false);
        ASSERT_TRUE(t.ok());
        const TextureView v = t->view();
        for (Wrap w : test::kWraps) {
            const Sampler s = make_sampler(Filter::bilinear, w, w);
            const std::string what = std::string(format_name(format)) + " " + test::wrap_name(w);
            expect_near(sample1(v, s, 0.5f, 0.5f), weighted(0.25, A, 0.25, B, 0.25, C, 0.25, D),
                        1e-6, what);
            expect_near(sample1(v, s, 0.5f, 0.25f), weighted(0.5, A, 0.5, B), 1e-6, what);
            expect_near(sample1(v, s, 0.25f, 0.5f), weighted(0.5, A, 0.5, C), 1e-6, what);
            // A quarter of the way from A's centre to B's, and from there a quarter down.
            expect_near(sample1(v, s, 0.375f, 0.25f), weighted(0.75, A, 0.25, B), 1e-6, what);
            expect_near(sample1(v, s, 0.375f, 0.375f),
                        weighted(0.5625, A, 0.1875, B, 0.1875, C, 0.0625, D), 1e-6, what);
        }
    }
}

TEST(FloatTextureSampling, WrapModesOnAFourTexelRow) {
    for (TextureFormat format : kWideFormats) {
        WideTexels t(format, 4, 1);
        for (int x = 0; x < 4; ++x) t.set(x, 0, {float(x), 10.0f * x, float(-x), 1.0f});
        Result<Texture> texture = make_texture(t, false);
        ASSERT_TRUE(texture.ok());
        const TextureView v = texture->view();
        const auto texel = [](int x) { return vec4(float(x), 10.0f * x, float(-x), 1.0f); };
        struct Case {
            float u;
            int repeat, clamp, mirror;
        };
        // u * 4 floored: -1 (repeat 3, mirror 0), 4 (repeat 0, mirror 3), -2 (repeat 2, mirror
        // 1), 6 (repeat 2, mirror 1), -5 (repeat 3, mirror 3).
        for (const Case& c : {Case{-0.1f, 3, 0, 0}, Case{1.1f, 0, 3, 3}, Case{-0.3f, 2, 0, 1},
                              Case{1.6f, 2, 3, 1}, Case{-1.2f, 3, 0, 3}}) {
            const std::string what = std::string(format_name(format)) + " u " + std::to_string(c.u);
            const auto at = [&](Wrap w) {
                return sample1(v, make_sampler(Filter::nearest, w, Wrap::repeat), c.u, 0.5f);
            };
            expect_same_bits(at(Wrap::repeat), texel(c.repeat), what + " repeat");
            expect_same_bits(at(Wrap::clamp_to_edge), texel(c.clamp), what + " clamp");
            expect_same_bits(at(Wrap::mirrored_repeat), texel(c.mirror), what + " mirrored");
        }
        // Bilinear at u = 0, halfway between texel -1 and texel 0.
        const auto at0 = [&](Wrap w) {
            return sample1(v, make_sampler(Filter::bilinear, w, Wrap::clamp_to_edge), 0.0f, 0.5f);
        };
        expect_same_bits(at0(Wrap::repeat), {1.5f, 15.0f, -1.5f, 1.0f}, format_name(format));
        expect_same_bits(at0(Wrap::clamp_to_edge), texel(0), format_name(format));
        expect_same_bits(at0(Wrap::mirrored_repeat), texel(0), format_name(format));
    }
}

TEST(FloatTextureSampling, TrilinearBlendsTheTwoLevels) {
    for (TextureFormat format : kWideFormats) {
        Result<Texture> t = two_by_two(format, true);
        ASSERT_TRUE(t.ok());
        const TextureView v = t->view();
        ASSERT_EQ(v.level_count, 2);
        const Sampler s = make_sampler(Filter::trilinear, Wrap::repeat, Wrap::repeat);
        const Colour mean = weighted(0.25, A, 0.25, B, 0.25, C, 0.25, D);  // level 1, exact
        const vec4 level1{float(mean[0]), float(mean[1]), float(mean[2]), float(mean[3])};
        const std::string name = format_name(format);
        // At A's centre, level 0 gives A.
        expect_same_bits(sample_lod1(v, s, 0.25f, 0.25f, 0.0f), A, name);
        expect_same_bits(sample_lod1(v, s, 0.25f, 0.25f, -3.0f), A, name);
        expect_same_bits(sample_lod1(v, s, 0.25f, 0.25f, kNaN), A, name);
        expect_same_bits(sample_lod1(v, s, 0.25f, 0.25f, 1.0f), level1, name);
        expect_same_bits(sample_lod1(v, s, 0.25f, 0.25f, 7.0f), level1, name);
        expect_same_bits(sample_lod1(v, s, 0.25f, 0.25f, kInf), level1, name);
        expect_near(sample_lod1(v, s, 0.25f, 0.25f, 0.25f), 0.75 * colour(A) + 0.25 * mean, 1e-6,
                    name);
        expect_near(sample_lod1(v, s, 0.25f, 0.25f, 0.5f), 0.5 * colour(A) + 0.5 * mean, 1e-6,
                    name);
        // Derivatives of two texels a pixel: lambda 1.
        expect_same_bits(sample1(v, s, 0.25f, 0.25f, {1.0f, 0.0f}, {0.0f, 1.0f}), level1, name);
        // Only the usable levels: a broken level 1 leaves level 0 alone.
        TextureView broken = v;
        broken.levels[1].texels = nullptr;
        expect_same_bits(sample_lod1(broken, s, 0.25f, 0.25f, 1.0f), A, name);
    }
}

TEST(FloatTextureSampling, FetchReadsTexelsClampingCoordinatesAndLevel) {
    for (TextureFormat format : kWideFormats) {
        WideTexels t(format, 3, 2);
        const auto texel = [](int x, int y) { return vec4(float(x), float(y), 0.5f, -0.25f * x); };
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x) t.set(x, y, texel(x, y));
        Result<Texture> texture = make_texture(t, true);
        ASSERT_TRUE(texture.ok());
        const TextureView v = texture->view();
        const std::string name = format_name(format);
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x) expect_same_bits(fetch1(v, 0, x, y), texel(x, y), name);
        expect_same_bits(fetch1(v, 0, -5, 1), texel(0, 1), name);
        expect_same_bits(fetch1(v, 0, 100, -1), texel(2, 0), name);
        expect_same_bits(fetch1(v, 0, INT32_MIN, INT32_MAX), texel(0, 1), name);
        expect_same_bits(fetch1(v, -3, 1, 1), texel(1, 1), name);
        // The last level, 3x2 -> 1x1: the mean of the six, (0 + 1 + 2 + 0 + 1 + 2) / 6 and so on.
        const vec4 last{1.0f, 0.5f, 0.5f, -0.25f};
        expect_same_bits(fetch1(v, 99, 7, 7), last, name);
        expect_same_bits(fetch1(v, 1, 0, 0), last, name);
    }
}

TEST(FloatTextureSampling, Rgba16fSpecialValuesReadExactly) {
    const uint16_t halves[8] = {0x7c00, 0xfc00, 0x8000, 0x0001,   // inf, -inf, -0, 2^-24
                                0x03ff, 0x7bff, 0x7e00, 0x3555};  // subnormal, 65504, NaN, ~1/3
    Result<Texture> t = Texture::create(TextureFormat::rgba16f, 2, 1, halves, false);
    ASSERT_TRUE(t.ok());
    expect_same_bits(fetch1(t->view(), 0, 0, 0), {kInf, -kInf, -0.0f, 0x1p-24f});
    const vec4 second = fetch1(t->view(), 0, 1, 0);
    EXPECT_EQ(second.x, 1023.0f * 0x1p-24f);
    EXPECT_EQ(second.y, 65504.0f);
    EXPECT_TRUE(std::isnan(second.z));
    EXPECT_EQ(double(second.w), test::ref_half_value(0x3555));
}

TEST(FloatTextureSampling, EmptyOrBrokenViewsGiveOpaqueBlack) {
    const uint32_t texels[64] = {};
    for (TextureFormat format : kWideFormats) {
        TextureView empty;
        empty.format = format;
        TextureView null_texels = empty;
        null_texels.level_count = 1;
        null_texels.levels[0] = {4, 4, nullptr};
        TextureView zero_size = empty;
        zero_size.level_count = 1;
        zero_size.levels[0] = {0, 4, texels};
        TextureView too_big = empty;
        too_big.level_count = 1;
        too_big.levels[0] = {100000, 100000, texels};
        for (const TextureView* v : {&empty, &null_texels, &zero_size, &too_big}) {
            for (Filter f : test::kFilters) {
                const Sampler s = make_sampler(f, Wrap::repeat, Wrap::repeat);
                expect_same_bits(sample1(*v, s, 0.5f, 0.5f, {0.1f, 0}, {0, 0.1f}), {0, 0, 0, 1});
                expect_same_bits(sample_lod1(*v, s, 0.5f, 0.5f, 1.0f), {0, 0, 0, 1});
                using FN = simd::Float<simd::kWidth>;
                const Vec4<FN> wide = sample_lod(*v, s, Vec2<FN>(FN(0.5f), FN(0.5f)), FN(1.0f));
                for (int c = 0; c < 4; ++c)
                    for (int l = 0; l < simd::kWidth; ++l)
                        EXPECT_EQ(wide[c].lane(l), c == 3 ? 1.0f : 0.0f);
            }
            expect_same_bits(fetch1(*v, 0, 0, 0), {0, 0, 0, 1});
        }
    }
}

// Every filter and pair of wrap modes against the double-precision model, on awkward sizes.
TEST(FloatTextureSampling, MatchesReferenceModel) {
    std::mt19937 rng(2025);
    const std::pair<int, int> sizes[] = {{1, 1}, {2, 2}, {3, 5}, {7, 4}, {16, 16}, {13, 1}, {1, 9}};
    std::uniform_real_distribution<float> coord(-3.0f, 3.0f), lod(-2.0f, 7.0f), angle(0, 6.2832f);
    int compared = 0;
    for (TextureFormat format : kWideFormats) {
        for (auto [w, h] : sizes) {
            Result<Texture> t = make_texture(random_texels(rng, format, w, h), true);
            ASSERT_TRUE(t.ok());
            const TextureView view = t->view();
            const test::RefTexture ref = reference_of(view);
            for (Filter f : test::kFilters) {
                for (Wrap wu : test::kWraps) {
                    for (Wrap wv : test::kWraps) {
                        const Sampler s = make_sampler(f, wu, wv);
                        for (int i = 0; i < 40; ++i) {
                            const float u = coord(rng), v = coord(rng);
                            const float rho = std::exp2(lod(rng)), a = angle(rng);
                            const vec2 dx{rho * std::cos(a) / w, rho * std::sin(a) / h};
                            const vec2 dy{-dx.y * 0.5f * h / w, dx.x * 0.5f * w / h};
                            if (f == Filter::nearest) {  // not on a texel edge
                                const double x = double(u) * w, y = double(v) * h;
                                if (std::fabs(x - std::round(x)) < 1e-4 ||
                                    std::fabs(y - std::round(y)) < 1e-4)
                                    continue;
                            }
                            const double lambda = test::ref_lod(w, h, dx.x, dx.y, dy.x, dy.y);
                            const std::string what =
                                std::string(format_name(format)) + " " + std::to_string(w) + "x" +
                                std::to_string(h) + " " + test::filter_name(f) + " " +
                                test::wrap_name(wu) + "/" + test::wrap_name(wv) + " uv " +
                                std::to_string(u) + "," + std::to_string(v);
                            expect_near(sample1(view, s, u, v, dx, dy),
                                        test::ref_sample(ref, s, u, v, lambda), 1e-4, what);
                            ++compared;
                        }
                    }
                }
            }
        }
    }
    EXPECT_GT(compared, 4000);
}

// ---------------------------------------------------------------------------------------------
// Lanes: every width against width 1, and hostile inputs against guarded memory

template <int N>
void check_width() {
    if constexpr (!simd::kWidthAvailable<N>) {
        GTEST_SKIP() << "width " << N << " is not available in this build (TESSERA_SIMD_WIDTH "
                     << simd::kWidth << ")";
    } else {
        std::mt19937 rng(100 + N);
        const std::pair<int, int> sizes[] = {{1, 1}, {5, 3}, {16, 16}, {37, 1}, {1, 64}, {61, 29}};
        for (auto [w, h] : sizes) {
            for (TextureFormat format : kWideFormats) {
                Result<Texture> t = make_texture(random_texels(rng, format, w, h), true);
                ASSERT_TRUE(t.ok());
                const std::string name =
                    std::to_string(w) + "x" + std::to_string(h) + " " + format_name(format);
                compare_with_width1<N>(t->view(), random_inputs(rng, 16 * 12, w, h), name);
                if (::testing::Test::HasFatalFailure()) return;
            }
        }
        for (TextureFormat format : kWideFormats) {
            TextureView empty;
            empty.format = format;
            compare_with_width1<N>(empty, random_inputs(rng, 32, 1, 1), "empty");
        }
    }
}

TEST(FloatTextureLanes, Width4MatchesWidth1) { check_width<4>(); }
TEST(FloatTextureLanes, Width8MatchesWidth1) { check_width<8>(); }
TEST(FloatTextureLanes, Width16MatchesWidth1) { check_width<16>(); }

// A copy of a texture's levels, each in memory that ends (or starts) at an inaccessible page.
class GuardedWideTexture {
  public:
    GuardedWideTexture(const TextureView& source, bool at_end) : view_(source) {
        for (int l = 0; l < source.level_count; ++l) {
            const TextureLevel& level = source.levels[l];
            const size_t bytes =
                size_t(level.width) * size_t(level.height) * texel_bytes(source.format);
            buffers_.push_back(std::make_unique<test::GuardedBuffer>(bytes, at_end));
            std::memcpy(buffers_.back()->data(), level.texels, bytes);
            view_.levels[l].texels = buffers_.back()->data();
        }
    }
    const TextureView& view() const { return view_; }

  private:
    TextureView view_;
    std::vector<std::unique_ptr<test::GuardedBuffer>> buffers_;
};

template <int N>
void hostile_inputs_all_textures() {
    std::mt19937 rng(78);
    const std::pair<int, int> sizes[] = {{1, 1}, {3, 1}, {1, 5}, {7, 5}, {8192, 1}, {1, 8192}};
    for (TextureFormat format : kWideFormats) {
        for (auto [w, h] : sizes) {
            Result<Texture> t = make_texture(random_texels(rng, format, w, h), true);
            ASSERT_TRUE(t.ok());
            for (bool at_end : {true, false}) {
                const GuardedWideTexture guarded(t->view(), at_end);
                test::expect_hostile_inputs_bounded<N>(
                    guarded.view(), vec4(-4.0f), vec4(4.0f),
                    std::string(format_name(format)) + " " + std::to_string(w) + "x" +
                        std::to_string(h) + (at_end ? " guard after" : " guard before"));
                if (::testing::Test::HasFatalFailure()) return;
            }
        }
    }
}

TEST(FloatTextureRobustness, HostileInputsStayInsideTheTextureAtWidth1) {
    hostile_inputs_all_textures<1>();
}

TEST(FloatTextureRobustness, HostileInputsStayInsideTheTextureAtTheBuildWidth) {
    if (simd::kWidth == 1) GTEST_SKIP() << "the build width is 1";
    hostile_inputs_all_textures<simd::kWidth>();
}

// The out-of-line entry points called directly, as sample_lod and fetch call them: any lane
// count, channel-major output, and a level count beyond the view's usable levels is not read.
TEST(FloatTextureRobustness, WideEntryPointsCapTheirArguments) {
    std::mt19937 rng(3);
    Result<Texture> t = make_texture(random_texels(rng, TextureFormat::rgba32f, 3, 2), false);
    ASSERT_TRUE(t.ok());
    const GuardedWideTexture guarded(t->view(), true);
    const TextureView& v = guarded.view();
    const Sampler s = make_sampler(Filter::trilinear, Wrap::repeat, Wrap::repeat);
    const float u[3] = {0.1f, 0.5f, 0.9f}, vv[3] = {0.2f, 0.7f, 0.4f}, lod[3] = {0.0f, 3.0f, 20.0f};
    float out[12];
    texture_detail::sample_wide_texels(v, s, kMaxMipLevels, 3, u, vv, lod, out);
    for (int l = 0; l < 3; ++l) {
        const vec4 want = sample_lod1(v, s, u[l], vv[l], lod[l]);
        for (int c = 0; c < 4; ++c) EXPECT_EQ(out[c * 3 + l], want[c]) << l << " " << c;
    }
    const int32_t x[3] = {0, 2, -7}, y[3] = {1, 0, 99};
    texture_detail::fetch_wide_texels(v, 5, 3, x, y, out);
    for (int l = 0; l < 3; ++l) {
        const vec4 want = fetch1(v, 0, x[l], y[l]);
        for (int c = 0; c < 4; ++c) EXPECT_EQ(out[c * 3 + l], want[c]) << l << " " << c;
    }
    // A view of another format reads nothing.
    TextureView rgba8 = v;
    rgba8.format = TextureFormat::rgba8;
    texture_detail::sample_wide_texels(rgba8, s, 1, 3, u, vv, lod, out);
    for (int l = 0; l < 3; ++l)
        for (int c = 0; c < 4; ++c) EXPECT_EQ(out[c * 3 + l], c == 3 ? 1.0f : 0.0f);
}

}  // namespace
}  // namespace tessera
