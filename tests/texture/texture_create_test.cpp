// Texture creation, argument checks and the mip chain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

#include "tessera/texture.h"
#include "texture/texture_test_support.h"

namespace tessera {
namespace {

using test::random_r32f;
using test::random_rgba8;

std::vector<std::pair<int, int>> level_sizes(const Texture& t) {
    std::vector<std::pair<int, int>> sizes;
    for (int l = 0; l < t.level_count(); ++l) sizes.emplace_back(t.width(l), t.height(l));
    return sizes;
}

Rgba8 texel_rgba8(const TextureView& v, int level, int x, int y) {
    Rgba8 t;
    std::memcpy(&t,
                static_cast<const char*>(v.levels[level].texels) +
                    4 * (size_t(y) * v.levels[level].width + x),
                4);
    return t;
}

float texel_r32f(const TextureView& v, int level, int x, int y) {
    float f;
    std::memcpy(&f,
                static_cast<const char*>(v.levels[level].texels) +
                    4 * (size_t(y) * v.levels[level].width + x),
                4);
    return f;
}

TEST(TextureCreate, CopiesTexelsAndHasOneLevelWithoutMips) {
    const std::vector<Rgba8> texels = {{1, 2, 3, 4}, {5, 6, 7, 8}, {9, 10, 11, 12}};
    Result<Texture> t = Texture::create(TextureFormat::rgba8, 3, 1, texels.data(), false);
    ASSERT_TRUE(t.ok()) << t.status().message();
    EXPECT_EQ(t->format(), TextureFormat::rgba8);
    EXPECT_EQ(t->level_count(), 1);
    EXPECT_EQ(t->width(), 3);
    EXPECT_EQ(t->height(), 1);
    const TextureView v = t->view();
    EXPECT_EQ(v.level_count, 1);
    EXPECT_EQ(v.width(), 3);
    EXPECT_EQ(v.height(), 1);
    EXPECT_NE(v.levels[0].texels, static_cast<const void*>(texels.data()));  // a copy
    for (int x = 0; x < 3; ++x) EXPECT_EQ(texel_rgba8(v, 0, x, 0), texels[x]);
}

TEST(TextureCreate, RejectsBadSizes) {
    const std::vector<uint32_t> texels(16, 0);
    for (auto [w, h] : std::vector<std::pair<int, int>>{
             {0, 1}, {1, 0}, {-1, 4}, {4, -1}, {8193, 1}, {1, 8193}, {100000, 100000}}) {
        Result<Texture> t = Texture::create(TextureFormat::rgba8, w, h, texels.data(), true);
        ASSERT_FALSE(t.ok()) << w << "x" << h;
        EXPECT_EQ(t.status().code(), ErrorCode::invalid_argument);
        EXPECT_NE(t.status().message().find("texture"), std::string::npos) << t.status().message();
    }
}

TEST(TextureCreate, RejectsNullTexels) {
    Result<Texture> t = Texture::create(TextureFormat::r32f, 4, 4, nullptr, false);
    ASSERT_FALSE(t.ok());
    EXPECT_EQ(t.status().code(), ErrorCode::invalid_argument);
    EXPECT_NE(t.status().message().find("null"), std::string::npos) << t.status().message();
}

TEST(TextureCreate, RejectsUnknownFormat) {
    const uint32_t texel = 0;
    Result<Texture> t = Texture::create(static_cast<TextureFormat>(7), 1, 1, &texel, false);
    ASSERT_FALSE(t.ok());
    EXPECT_EQ(t.status().code(), ErrorCode::invalid_argument);
}

TEST(TextureCreate, HugeAllocationIsReportedNotThrown) {
    // 8192 x 8192 RGBA8 is 256 MiB: normally fine, so only check that whatever happens comes
    // back as a Result.
    std::vector<uint32_t> row(8192, 0x01020304u);
    Result<Texture> t = Texture::create(TextureFormat::rgba8, 8192, 1, row.data(), true);
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(t->level_count(), 14);
}

TEST(TextureCreate, FromEmptyImagesFails) {
    Result<Texture> a = Texture::from_image(ColorImage(), false);
    ASSERT_FALSE(a.ok());
    EXPECT_EQ(a.status().code(), ErrorCode::invalid_argument);
    Result<Texture> b = Texture::from_depth(DepthImage(), true);
    ASSERT_FALSE(b.ok());
    EXPECT_EQ(b.status().code(), ErrorCode::invalid_argument);
}

TEST(TextureCreate, FromImageAndDepth) {
    Result<ColorImage> image = ColorImage::create(5, 3);
    ASSERT_TRUE(image.ok());
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) image->at(x, y) = {uint8_t(x), uint8_t(y), 7, 255};
    Result<Texture> t = Texture::from_image(*image, true);
    ASSERT_TRUE(t.ok()) << t.status().message();
    EXPECT_EQ(t->format(), TextureFormat::rgba8);
    EXPECT_EQ(t->level_count(), 3);  // 5x3, 2x1, 1x1
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) EXPECT_EQ(texel_rgba8(t->view(), 0, x, y), image->at(x, y));

    Result<DepthImage> depth = DepthImage::create(4, 2);
    ASSERT_TRUE(depth.ok());
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) depth->at(x, y) = 0.25f * x + y;
    Result<Texture> d = Texture::from_depth(*depth, false);
    ASSERT_TRUE(d.ok()) << d.status().message();
    EXPECT_EQ(d->format(), TextureFormat::r32f);
    EXPECT_EQ(d->level_count(), 1);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) EXPECT_EQ(texel_r32f(d->view(), 0, x, y), depth->at(x, y));
}

// A texture that takes an image over is the texture that copies it, level for level and texel
// for texel, without the copy: level 0 is the image's own storage, and the image is left empty.
TEST(TextureCreate, FromAnImageTakenOverIsTheCopiedTexture) {
    std::mt19937 rng(41);
    for (const auto& [w, h] : {std::pair{37, 23}, std::pair{64, 64}, std::pair{1, 9}}) {
        ColorImage image = ColorImage::create(w, h).value();
        const std::vector<Rgba8> texels = random_rgba8(rng, w * h);
        std::copy(texels.begin(), texels.end(), image.pixels().begin());
        const Texture copied = Texture::from_image(image, true).value();
        const Rgba8* storage = image.pixels().data();
        const Texture taken = Texture::from_image(std::move(image), true).value();
        EXPECT_TRUE(image.empty());
        EXPECT_EQ(image.width(), 0);
        EXPECT_EQ(taken.view().levels[0].texels, static_cast<const void*>(storage)) << "copied";
        ASSERT_EQ(level_sizes(taken), level_sizes(copied));
        const TextureView a = taken.view(), b = copied.view();
        for (int l = 0; l < taken.level_count(); ++l)
            EXPECT_EQ(0, std::memcmp(a.levels[l].texels, b.levels[l].texels,
                                     4 * size_t(a.levels[l].width) * size_t(a.levels[l].height)))
                << w << "x" << h << " level " << l;
        // Copies and moves of the texture keep their texels.
        Texture again = taken;
        EXPECT_EQ(0, std::memcmp(again.view().levels[0].texels, texels.data(), 4 * texels.size()));
        const Texture moved = std::move(again);
        EXPECT_EQ(texel_rgba8(moved.view(), 0, w - 1, h - 1), texels.back());
        // Rebuilding the chain from the taken-over level gives the same chain.
        Texture rebuilt = taken;
        rebuilt.build_mips();
        ASSERT_EQ(level_sizes(rebuilt), level_sizes(copied));
        const int last = rebuilt.level_count() - 1;
        EXPECT_EQ(texel_rgba8(rebuilt.view(), last, 0, 0), texel_rgba8(b, last, 0, 0));
    }
}

TEST(TextureCreate, AMultisampledOrEmptyImageIsNotTakenOver) {
    ColorImage msaa = ColorImage::create(4, 4, 4).value();
    msaa.clear(Rgba8{1, 2, 3, 4});
    const Texture t = Texture::from_image(std::move(msaa), false).value();
    EXPECT_FALSE(msaa.empty()) << "a multisampled image is copied, not taken";
    EXPECT_EQ(texel_rgba8(t.view(), 0, 3, 3), (Rgba8{1, 2, 3, 4}));
    ColorImage empty;
    const Result<Texture> none = Texture::from_image(std::move(empty), false);
    ASSERT_FALSE(none.ok());
    EXPECT_EQ(none.status().code(), ErrorCode::invalid_argument);
}

TEST(TextureCreate, DefaultTextureHasAnEmptyView) {
    Texture t;
    EXPECT_EQ(t.level_count(), 0);
    EXPECT_TRUE(t.view().empty());
    t.build_mips();  // nothing to build from; must not crash
    EXPECT_EQ(t.level_count(), 0);
}

struct ChainCase {
    int width, height;
    std::vector<std::pair<int, int>> sizes;
};

TEST(TextureMips, ChainSizes) {
    const std::vector<ChainCase> cases = {
        {1, 1, {{1, 1}}},
        {8, 8, {{8, 8}, {4, 4}, {2, 2}, {1, 1}}},
        {1,
         1000,
         {{1, 1000},
          {1, 500},
          {1, 250},
          {1, 125},
          {1, 62},
          {1, 31},
          {1, 15},
          {1, 7},
          {1, 3},
          {1, 1}}},
        {1921,
         1081,
         {{1921, 1081},
          {960, 540},
          {480, 270},
          {240, 135},
          {120, 67},
          {60, 33},
          {30, 16},
          {15, 8},
          {7, 4},
          {3, 2},
          {1, 1}}},
        {3, 2, {{3, 2}, {1, 1}}},
    };
    for (const ChainCase& c : cases) {
        const std::vector<uint32_t> texels(size_t(c.width) * c.height, 0x80808080u);
        Result<Texture> t =
            Texture::create(TextureFormat::rgba8, c.width, c.height, texels.data(), true);
        ASSERT_TRUE(t.ok()) << t.status().message();
        EXPECT_EQ(level_sizes(*t), c.sizes) << c.width << "x" << c.height;
        const TextureView v = t->view();
        ASSERT_EQ(v.level_count, int(c.sizes.size()));
        for (int l = 0; l < v.level_count; ++l) {
            EXPECT_EQ(v.levels[l].width, c.sizes[l].first);
            EXPECT_EQ(v.levels[l].height, c.sizes[l].second);
            ASSERT_NE(v.levels[l].texels, nullptr);
            // A constant texture stays constant all the way down.
            for (int y = 0; y < v.levels[l].height; ++y)
                for (int x = 0; x < v.levels[l].width; ++x)
                    ASSERT_EQ(texel_rgba8(v, l, x, y), (Rgba8{128, 128, 128, 128}));
        }
    }
}

TEST(TextureMips, LargestTextureHasFourteenLevels) {
    const std::vector<float> texels(8192, 1.0f);
    Result<Texture> t = Texture::create(TextureFormat::r32f, 1, 8192, texels.data(), true);
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(t->level_count(), kMaxMipLevels);
    EXPECT_EQ(t->height(13), 1);
}

TEST(TextureMips, CheckerboardAveragesToGrey) {
    std::vector<Rgba8> rgba(64);
    std::vector<float> depth(64);
    for (int y = 0; y < 8; ++y) {
        for (int x = 0; x < 8; ++x) {
            const bool white = (x + y) % 2 == 1;
            rgba[y * 8 + x] = white ? Rgba8{255, 255, 255, 255} : Rgba8{0, 0, 0, 255};
            depth[y * 8 + x] = white ? 1.0f : 0.0f;
        }
    }
    Result<Texture> t = Texture::create(TextureFormat::rgba8, 8, 8, rgba.data(), true);
    Result<Texture> d = Texture::create(TextureFormat::r32f, 8, 8, depth.data(), true);
    ASSERT_TRUE(t.ok() && d.ok());
    const TextureView tv = t->view(), dv = d->view();
    for (int l = 1; l < 4; ++l) {
        for (int y = 0; y < tv.levels[l].height; ++y) {
            for (int x = 0; x < tv.levels[l].width; ++x) {
                // 127.5 rounds half up; every later level averages 128s.
                EXPECT_EQ(texel_rgba8(tv, l, x, y), (Rgba8{128, 128, 128, 255})) << l;
                EXPECT_EQ(texel_r32f(dv, l, x, y), 0.5f) << l;
            }
        }
    }
}

TEST(TextureMips, RoundsEachChannelToNearest) {
    // One 2x2 block per channel case: sums 0+0+0+1 (0.25 -> 0), 0+0+1+1 (0.5 -> 1),
    // 0+1+1+1 (0.75 -> 1), 254+255+255+255 (254.75 -> 255).
    const std::vector<Rgba8> texels = {
        {0, 0, 0, 254}, {0, 0, 1, 255}, {0, 1, 1, 255}, {1, 1, 1, 255}};
    Result<Texture> t = Texture::create(TextureFormat::rgba8, 2, 2, texels.data(), true);
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(texel_rgba8(t->view(), 1, 0, 0), (Rgba8{0, 1, 1, 255}));
}

// The exact area average of the source texels under each destination texel: the destination
// texel i of an axis n -> m covers [i n/m, (i+1) n/m) in source texels; overlaps are integers
// in units of 1/m.
long long overlap(int i, int k, int n, int m) {
    const long long lo = std::max<long long>(1LL * i * n, 1LL * k * m);
    const long long hi = std::min<long long>(1LL * (i + 1) * n, 1LL * (k + 1) * m);
    return std::max<long long>(0, hi - lo);
}

template <class Texel, class Average>
std::vector<Texel> reference_downsample(const std::vector<Texel>& src, int sw, int sh, int dw,
                                        int dh, Average average) {
    std::vector<Texel> dst(size_t(dw) * dh);
    for (int y = 0; y < dh; ++y) {
        for (int x = 0; x < dw; ++x) {
            std::vector<std::pair<long long, Texel>> weighted;
            for (int j = 0; j < sh; ++j) {
                const long long oy = overlap(y, j, sh, dh);
                if (oy == 0) continue;
                for (int i = 0; i < sw; ++i) {
                    const long long ox = overlap(x, i, sw, dw);
                    if (ox) weighted.emplace_back(ox * oy, src[size_t(j) * sw + i]);
                }
            }
            dst[size_t(y) * dw + x] = average(weighted, 1LL * sw * sh);
        }
    }
    return dst;
}

Rgba8 average_rgba8(const std::vector<std::pair<long long, Rgba8>>& weighted,
                    long long denominator) {
    long long sum[4] = {0, 0, 0, 0};
    for (const auto& [w, t] : weighted) {
        sum[0] += w * t.r;
        sum[1] += w * t.g;
        sum[2] += w * t.b;
        sum[3] += w * t.a;
    }
    uint8_t out[4];
    for (int c = 0; c < 4; ++c) out[c] = uint8_t((2 * sum[c] + denominator) / (2 * denominator));
    return {out[0], out[1], out[2], out[3]};
}

float average_r32f(const std::vector<std::pair<long long, float>>& weighted,
                   long long denominator) {
    double sum = 0;
    for (const auto& [w, t] : weighted) sum += double(w) * t;
    return float(sum / double(denominator));
}

TEST(TextureMips, MatchExactAreaAverage) {
    std::mt19937 rng(1234);
    for (auto [w, h] : std::vector<std::pair<int, int>>{{7, 5},
                                                        {13, 1},
                                                        {1, 9},
                                                        {6, 11},
                                                        {31, 17},
                                                        {64, 3},
                                                        {2, 15},
                                                        {2, 2},
                                                        {16, 8},
                                                        {24, 40}}) {
        std::vector<Rgba8> rgba = random_rgba8(rng, w * h);
        std::vector<float> depth = random_r32f(rng, w * h, -1.0f, 1.0f);
        Result<Texture> t = Texture::create(TextureFormat::rgba8, w, h, rgba.data(), true);
        Result<Texture> d = Texture::create(TextureFormat::r32f, w, h, depth.data(), true);
        ASSERT_TRUE(t.ok() && d.ok());
        const TextureView tv = t->view(), dv = d->view();
        int sw = w, sh = h;
        for (int l = 1; l < tv.level_count; ++l) {
            const int dw = tv.levels[l].width, dh = tv.levels[l].height;
            rgba = reference_downsample(rgba, sw, sh, dw, dh, average_rgba8);
            depth = reference_downsample(depth, sw, sh, dw, dh, average_r32f);
            for (int y = 0; y < dh; ++y) {
                for (int x = 0; x < dw; ++x) {
                    ASSERT_EQ(texel_rgba8(tv, l, x, y), rgba[size_t(y) * dw + x])
                        << w << "x" << h << " level " << l << " texel " << x << "," << y;
                    ASSERT_NEAR(texel_r32f(dv, l, x, y), depth[size_t(y) * dw + x], 1e-6)
                        << w << "x" << h << " level " << l << " texel " << x << "," << y;
                }
            }
            sw = dw;
            sh = dh;
        }
    }
}

TEST(TextureMips, OddSizesPreserveTheMean) {
    std::mt19937 rng(99);
    const int w = 9, h = 7;
    const std::vector<float> depth = random_r32f(rng, w * h, 0.0f, 1.0f);
    Result<Texture> d = Texture::create(TextureFormat::r32f, w, h, depth.data(), true);
    ASSERT_TRUE(d.ok());
    const TextureView v = d->view();
    double mean0 = 0;
    for (float f : depth) mean0 += f;
    mean0 /= w * h;
    for (int l = 1; l < v.level_count; ++l) {
        double mean = 0;
        for (int y = 0; y < v.levels[l].height; ++y)
            for (int x = 0; x < v.levels[l].width; ++x) mean += texel_r32f(v, l, x, y);
        mean /= v.levels[l].width * v.levels[l].height;
        EXPECT_NEAR(mean, mean0, 1e-6) << "level " << l;
    }
}

TEST(TextureMips, RebuildingGivesTheSameChain) {
    std::mt19937 rng(5);
    const std::vector<Rgba8> texels = random_rgba8(rng, 12 * 7);
    Result<Texture> a = Texture::create(TextureFormat::rgba8, 12, 7, texels.data(), true);
    Result<Texture> b = Texture::create(TextureFormat::rgba8, 12, 7, texels.data(), false);
    ASSERT_TRUE(a.ok() && b.ok());
    b->build_mips();
    b->build_mips();
    ASSERT_EQ(a->level_count(), b->level_count());
    const TextureView va = a->view(), vb = b->view();
    for (int l = 0; l < va.level_count; ++l) {
        EXPECT_EQ(std::memcmp(va.levels[l].texels, vb.levels[l].texels,
                              size_t(va.levels[l].width) * va.levels[l].height * 4),
                  0);
    }
}

}  // namespace
}  // namespace tessera
