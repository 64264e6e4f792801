// What a new user meets first: a new depth image draws without a clear, value() of a failed
// Result stops with the message instead of reading nothing, indices come from any contiguous
// range, and a DrawState value outside its enumerations is refused by both pipelines.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "reference/support.h"
#include "tessera/pipeline.h"

namespace tessera::test {
namespace {

// A quad over the whole 8x8 target at window depth 0.5.
const std::vector<ClipSpaceVertex> kQuad = {{{-1, -1, 0, 1}, {1, 0, 0, 1}},
                                            {{1, -1, 0, 1}, {1, 0, 0, 1}},
                                            {{1, 1, 0, 1}, {1, 0, 0, 1}},
                                            {{-1, 1, 0, 1}, {1, 0, 0, 1}}};

TEST(ApiBasics, ANewDepthImageIsClearedToTheFarPlaneAndDrawsWithoutAClear) {
    Result<DepthImage> depth = DepthImage::create(8, 8);
    Result<ColorImage> color = ColorImage::create(8, 8);
    ASSERT_TRUE(depth.ok() && color.ok());
    for (float d : depth->depths()) ASSERT_EQ(d, 1.0f);
    for (const Rgba8& c : color->pixels()) ASSERT_EQ(c, (Rgba8{0, 0, 0, 0}));
    const std::vector<uint32_t> indices = {0, 1, 2, 0, 2, 3};
    CountingShader shader;
    const Result<DrawStats> r = reference::draw(shader, std::span<const ClipSpaceVertex>(kQuad),
                                                indices, DrawState{}, {&*color, &*depth});
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(r->fragments_shaded, 64u);
    Result<Pipeline> p = Pipeline::create({2, 8, 0});
    ASSERT_TRUE(p.ok());
    Result<DepthImage> fast_depth = DepthImage::create(8, 8);
    Result<ColorImage> fast_color = ColorImage::create(8, 8);
    const Result<DrawStats> f = p->draw(shader, std::span<const ClipSpaceVertex>(kQuad), indices,
                                        DrawState{}, {&*fast_color, &*fast_depth});
    ASSERT_TRUE(f.ok()) << f.status().message();
    EXPECT_EQ(f->fragments_shaded, 64u);
    for (float d : fast_depth->depths()) ASSERT_EQ(d, 0.5f);
}

TEST(ApiBasicsDeathTest, ValueOfAFailedResultStopsWithItsMessage) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_DEATH(
        {
            Result<ColorImage> image = ColorImage::create(0, 5);
            (void)image.value();
        },
        "value\\(\\) of a failed Result: invalid argument: colour image size 0x5");
    EXPECT_DEATH(
        {
            Result<DepthImage> image = DepthImage::create(9000, 1);
            (void)image->width();
        },
        "value\\(\\) of a failed Result: invalid argument: depth image size 9000x1");
}

TEST(ApiBasics, IndicesComeFromAnyContiguousRangeOfU16OrU32) {
    const std::vector<uint32_t> v32 = {0, 1, 2, 0, 2, 3};
    const std::vector<uint16_t> v16 = {0, 1, 2, 0, 2, 3};
    const std::array<uint16_t, 3> a16 = {3, 2, 0};
    uint32_t c32[3] = {1, 2, 3};
    std::vector<uint32_t> mutable32 = {2, 1, 0};
    const Indices from_v32 = v32, from_v16 = v16, from_a16 = a16, from_c32 = c32;
    const Indices from_span = std::span<uint32_t>(mutable32);
    EXPECT_EQ(from_v32.size(), 6u);
    EXPECT_EQ(from_v32.type(), IndexType::u32);
    EXPECT_EQ(from_v16.type(), IndexType::u16);
    EXPECT_EQ(from_v16[5], 3u);
    EXPECT_EQ(from_a16.size(), 3u);
    EXPECT_EQ(from_a16[0], 3u);
    EXPECT_EQ(from_c32[2], 3u);
    EXPECT_EQ(from_span[0], 2u);
    static_assert(!std::is_constructible_v<Indices, std::vector<int>&>);
    static_assert(!std::is_constructible_v<Indices, std::vector<uint64_t>&>);
    // A temporary lives until the draw returns.
    Targets t(8, 8);
    CountingShader shader;
    const Result<DrawStats> r =
        reference::draw(shader, std::span<const ClipSpaceVertex>(kQuad),
                        std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, DrawState{}, t.framebuffer());
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->fragments_shaded, 64u);
}

TEST(ApiBasics, AStateOutsideItsEnumerationsIsRefusedByBothPipelines) {
    Targets t(8, 8);
    const std::vector<uint32_t> indices = {0, 1, 2};
    CountingShader shader;
    Result<Pipeline> p = Pipeline::create({2, 8, 0});
    ASSERT_TRUE(p.ok());
    DrawState bad_cull;
    bad_cull.cull = CullMode(7);
    DrawState bad_depth;
    bad_depth.depth_func = DepthFunc(-1);
    for (const auto& [state, field] : {std::pair{bad_cull, "DrawState::cull is 7"},
                                       std::pair{bad_depth, "DrawState::depth_func is -1"}}) {
        const Result<DrawStats> r = reference::draw(shader, std::span<const ClipSpaceVertex>(kQuad),
                                                    indices, state, t.framebuffer());
        EXPECT_EQ(r.status().code(), ErrorCode::invalid_argument);
        EXPECT_NE(r.status().message().find(field), std::string::npos) << r.status().message();
        const Result<DrawStats> f = p->draw(shader, std::span<const ClipSpaceVertex>(kQuad),
                                            indices, state, t.framebuffer());
        EXPECT_EQ(f.status().code(), ErrorCode::invalid_argument);
        EXPECT_EQ(f.status().message(), r.status().message());
        EXPECT_EQ(p->submit(shader, std::span<const ClipSpaceVertex>(kQuad), indices, state,
                            t.framebuffer())
                      .code(),
                  ErrorCode::invalid_argument);
    }
    for (const Rgba8& c : t.color.pixels()) ASSERT_EQ(c, (Rgba8{0, 0, 0, 0}));
}

}  // namespace
}  // namespace tessera::test
