// Pipeline::clear: every pixel of whichever images the target has, at every thread count and for
// heights that do not divide into the workers' strips; the colour converted as a single pixel's
// to_rgba8 is; bad targets refused with nothing written.
#include <gtest/gtest.h>

#include "pipeline/compare.h"

namespace tessera::test {
namespace {

TEST(PipelineClear, FillsEveryPixelOfEachImageAtEveryThreadCount) {
    const vec4 colour(0.3f, 0.5f, 1.0f, 0.25f);
    const Rgba8 expected = to_rgba8(colour);
    for (int threads : {1, 2, 3, 8}) {
        std::optional<Pipeline> p = make_pipeline({threads, 64, 0});
        ASSERT_TRUE(p);
        for (const auto& [w, h] : {std::pair{1, 1}, std::pair{37, 15}, std::pair{200, 161}}) {
            SCOPED_TRACE(std::to_string(threads) + " threads, " + std::to_string(w) + "x" +
                         std::to_string(h));
            ColorImage color = ColorImage::create(w, h).value();
            DepthImage depth = DepthImage::create(w, h).value();
            ASSERT_TRUE(p->clear(Framebuffer{&color, &depth}, colour, 0.75f).ok());
            for (const Rgba8& c : color.pixels())
                ASSERT_TRUE(c.r == expected.r && c.g == expected.g && c.b == expected.b &&
                            c.a == expected.a);
            for (float d : depth.depths()) ASSERT_EQ(d, 0.75f);
            // One image alone; the other keeps what it holds.
            ASSERT_TRUE(p->clear(Framebuffer{nullptr, &depth}, colour, 0.125f).ok());
            for (float d : depth.depths()) ASSERT_EQ(d, 0.125f);
            ASSERT_TRUE(p->clear(Framebuffer{&color, nullptr}, vec4(0, 0, 0, 1)).ok());
            for (const Rgba8& c : color.pixels()) ASSERT_TRUE(c.r == 0 && c.b == 0 && c.a == 255);
            for (float d : depth.depths()) ASSERT_EQ(d, 0.125f);
        }
    }
}

TEST(PipelineClear, RefusesBadTargetsAndWritesNothing) {
    std::optional<Pipeline> p = make_pipeline({2, 64, 0});
    ASSERT_TRUE(p);
    ColorImage color = ColorImage::create(16, 8).value();
    DepthImage other = DepthImage::create(16, 9).value();
    color.clear(Rgba8{1, 2, 3, 4});
    other.clear(0.5f);
    const Status none = p->clear(Framebuffer{}, vec4(1, 1, 1, 1));
    EXPECT_EQ(none.code(), ErrorCode::invalid_argument);
    const Status sizes = p->clear(Framebuffer{&color, &other}, vec4(1, 1, 1, 1));
    EXPECT_EQ(sizes.code(), ErrorCode::mismatch);
    EXPECT_NE(sizes.message().find("16x8 but depth target is 16x9"), std::string::npos)
        << sizes.message();
    ColorImage empty;
    EXPECT_EQ(p->clear(Framebuffer{&empty, nullptr}, vec4(1, 1, 1, 1)).code(),
              ErrorCode::invalid_argument);
    for (const Rgba8& c : color.pixels()) ASSERT_TRUE(c.r == 1 && c.g == 2 && c.b == 3 && c.a == 4);
    for (float d : other.depths()) ASSERT_EQ(d, 0.5f);
}

}  // namespace
}  // namespace tessera::test
