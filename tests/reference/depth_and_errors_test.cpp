// Depth functions, depth and colour write masks, discard, index types, and bad input.
#include <gtest/gtest.h>

#include <limits>

#include "reference/support.h"

namespace tessera::test {
namespace {

// A full-screen pair of triangles at clip depth z (window depth z * 0.5 + 0.5) in one colour.
std::vector<ClipSpaceVertex> full_screen(float z, vec4 colour) {
    std::array<float, 4> c{colour.x, colour.y, colour.z, colour.w};
    return {{{-1, -1, z, 1}, c}, {{1, -1, z, 1}, c}, {{1, 1, z, 1}, c}, {{-1, 1, z, 1}, c}};
}
const std::vector<uint32_t> kQuad{0, 1, 2, 0, 2, 3};

DrawStats draw(Targets& t, const std::vector<ClipSpaceVertex>& v, const DrawState& state,
               const std::vector<uint32_t>& indices = kQuad) {
    CountingShader shader;
    auto r = reference::draw(shader, std::span<const ClipSpaceVertex>(v),
                             std::span<const uint32_t>(indices), state, t.framebuffer());
    EXPECT_TRUE(r.ok()) << r.status().message();
    return r.ok() ? r.value() : DrawStats{};
}

struct DepthCase {
    DepthFunc func;
    float second_z;      // clip z of the second quad; the first is at 0 (window 0.5)
    bool second_passes;  // expected
};

class DepthFunctions : public ::testing::TestWithParam<DepthCase> {};

TEST_P(DepthFunctions, SecondDrawPassesExactlyWhenTheFunctionSays) {
    const DepthCase c = GetParam();
    Targets t(5, 3);
    DrawState first;
    first.depth_func = DepthFunc::always;
    draw(t, full_screen(0.0f, {1, 0, 0, 1}), first);
    DrawState second;
    second.depth_func = c.func;
    const DrawStats stats = draw(t, full_screen(c.second_z, {0, 1, 0, 1}), second);
    const Rgba8 expected_colour = c.second_passes ? Rgba8{0, 255, 0, 255} : Rgba8{255, 0, 0, 255};
    const float expected_depth = c.second_passes ? c.second_z * 0.5f + 0.5f : 0.5f;
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            EXPECT_EQ(t.color.at(x, y), expected_colour) << x << "," << y;
            EXPECT_EQ(t.depth.at(x, y), expected_depth) << x << "," << y;
        }
    EXPECT_EQ(stats.fragments_shaded, c.second_passes ? 15u : 0u);
}

INSTANTIATE_TEST_SUITE_P(
    AllFunctions, DepthFunctions,
    ::testing::Values(
        DepthCase{DepthFunc::never, -0.5f, false}, DepthCase{DepthFunc::less, -0.5f, true},
        DepthCase{DepthFunc::less, 0.0f, false}, DepthCase{DepthFunc::less, 0.5f, false},
        DepthCase{DepthFunc::lequal, 0.0f, true}, DepthCase{DepthFunc::lequal, 0.5f, false},
        DepthCase{DepthFunc::equal, 0.0f, true}, DepthCase{DepthFunc::equal, -0.5f, false},
        DepthCase{DepthFunc::greater, 0.5f, true}, DepthCase{DepthFunc::greater, 0.0f, false},
        DepthCase{DepthFunc::gequal, 0.0f, true}, DepthCase{DepthFunc::gequal, -0.5f, false},
        DepthCase{DepthFunc::notequal, 0.5f, true}, DepthCase{DepthFunc::notequal, 0.0f, false},
        DepthCase{DepthFunc::always, 0.5f, true}));

TEST(DepthWrite, OffKeepsTheStoredDepthButWritesColour) {
    Targets t(4, 4);
    DrawState state;
    state.depth_write = false;
    draw(t, full_screen(0.0f, {0, 0, 1, 1}), state);
    EXPECT_EQ(t.depth.at(1, 1), 1.0f);
    EXPECT_EQ(t.color.at(1, 1), (Rgba8{0, 0, 255, 255}));
}

TEST(ColorWrite, OffKeepsTheColourButWritesDepth) {
    Targets t(4, 4);
    DrawState state;
    state.color_write = false;
    draw(t, full_screen(0.0f, {0, 0, 1, 1}), state);
    EXPECT_EQ(t.depth.at(1, 1), 0.5f);
    EXPECT_EQ(t.color.at(1, 1), (Rgba8{0, 0, 0, 0}));
}

TEST(DepthOnly, DrawsIntoADepthTargetAlone) {
    auto depth = DepthImage::create(3, 3);
    ASSERT_TRUE(depth.ok());
    depth->clear(1.0f);
    CountingShader shader;
    auto v = full_screen(-0.5f, {1, 1, 1, 1});
    auto r = reference::draw(shader, std::span<const ClipSpaceVertex>(v),
                             std::span<const uint32_t>(kQuad), DrawState{},
                             Framebuffer{nullptr, &depth.value()});
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(depth->at(2, 2), 0.25f);
}

TEST(Interpolation, ColourRoundsToNearestAndClamps) {
    Targets t(2, 2);
    draw(t, full_screen(0.0f, {0.5f, 2.0f, -1.0f, 0.2f}), DrawState{});
    // round(0.5 * 255) = 128 (127.5 rounds to even 128), 2 -> 255, -1 -> 0, round(51) = 51.
    EXPECT_EQ(t.color.at(0, 0), (Rgba8{128, 255, 0, 51}));
}

struct DiscardLeftHalf {
    using Vertex = ClipSpaceVertex;
    static constexpr int varying_count = 0;
    VertexOutput<0> vertex(const Vertex& v) const { return {v.position}; }
    template <int N>
    void fragment(const FragmentInput<N, 0>& in, FragmentOutput<N>& out) const {
        out.discard(in.position.x < Float<N>(2.0f));
        out.color = Vec4<Float<N>>(Float<N>(1.0f));
    }
};

TEST(Discard, DiscardedFragmentsWriteNeitherColourNorDepth) {
    Targets t(4, 2);
    DiscardLeftHalf shader;
    auto v = full_screen(0.0f, {1, 1, 1, 1});
    auto r = reference::draw(shader, std::span<const ClipSpaceVertex>(v),
                             std::span<const uint32_t>(kQuad), DrawState{}, t.framebuffer());
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->fragments_discarded, 4u);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            EXPECT_EQ(t.depth.at(x, y), x < 2 ? 1.0f : 0.5f);
            EXPECT_EQ(t.color.at(x, y).r, x < 2 ? 0 : 255);
        }
}

TEST(Indices, U16AndU32GiveTheSamePicture) {
    Targets a(16, 16), b(16, 16);
    std::vector<ClipSpaceVertex> v{{{-0.9f, -0.8f, 0, 1}, {1, 0, 0, 1}},
                                   {{0.7f, -0.6f, 0, 1}, {0, 1, 0, 1}},
                                   {{0.1f, 0.9f, 0, 1}, {0, 0, 1, 1}}};
    const std::vector<uint16_t> i16{0, 1, 2};
    const std::vector<uint32_t> i32{0, 1, 2};
    CountingShader shader;
    ASSERT_TRUE(reference::draw(shader, std::span<const ClipSpaceVertex>(v),
                                std::span<const uint16_t>(i16), DrawState{}, a.framebuffer())
                    .ok());
    ASSERT_TRUE(reference::draw(shader, std::span<const ClipSpaceVertex>(v),
                                std::span<const uint32_t>(i32), DrawState{}, b.framebuffer())
                    .ok());
    EXPECT_TRUE(
        std::equal(a.color.pixels().begin(), a.color.pixels().end(), b.color.pixels().begin()));
    EXPECT_NE(a.color.at(8, 8), (Rgba8{0, 0, 0, 0}));
}

TEST(BadInput, NonFiniteVertexDropsOnlyItsTriangle) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (vec4 bad :
         {vec4(nan, 0, 0, 1), vec4(0, inf, 0, 1), vec4(0, 0, 0, nan), vec4(0, 0, -inf, 1)}) {
        Targets t(8, 8);
        auto v = full_screen(0.0f, {1, 1, 1, 1});
        v.push_back({bad, {}});
        // Triangle 0 uses the bad vertex; triangles 1 and 2 are the full-screen quad.
        const DrawStats stats = draw(t, v, DrawState{}, {4, 0, 1, 0, 1, 2, 0, 2, 3});
        EXPECT_EQ(stats.triangles_invalid, 1u);
        EXPECT_EQ(stats.triangles_rasterized, 2u);
        EXPECT_EQ(t.color.at(4, 4), (Rgba8{255, 255, 255, 255}));
    }
}

TEST(BadInput, ErrorsNameTheProblemAndDrawNothing) {
    Targets t(4, 4);
    CountingShader shader;
    auto v = full_screen(0.0f, {1, 1, 1, 1});
    auto run = [&](std::vector<uint32_t> indices, Framebuffer fb) {
        return reference::draw(shader, std::span<const ClipSpaceVertex>(v),
                               std::span<const uint32_t>(indices), DrawState{}, fb)
            .status();
    };
    Status s = run({0, 1, 4}, t.framebuffer());
    EXPECT_EQ(s.code(), ErrorCode::out_of_range);
    EXPECT_NE(s.message().find("index 2 is 4"), std::string::npos) << s.message();
    EXPECT_EQ(t.color.at(0, 0), (Rgba8{0, 0, 0, 0}));

    s = run({0, 1, 2, 0}, t.framebuffer());
    EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
    EXPECT_NE(s.message().find("multiple of 3"), std::string::npos) << s.message();

    s = run({0, 1, 2}, Framebuffer{});
    EXPECT_EQ(s.code(), ErrorCode::invalid_argument);

    Targets other(5, 4);
    s = run({0, 1, 2}, Framebuffer{&t.color, &other.depth});
    EXPECT_EQ(s.code(), ErrorCode::mismatch);
    EXPECT_NE(s.message().find("4x4"), std::string::npos) << s.message();

    ColorImage empty;
    s = run({0, 1, 2}, Framebuffer{&empty, nullptr});
    EXPECT_EQ(s.code(), ErrorCode::invalid_argument);

    // No indices: nothing to do, not an error.
    EXPECT_TRUE(run({}, t.framebuffer()).ok());
}

TEST(BadInput, ImageSizesOutsideTheLimitsAreErrors) {
    for (auto [w, h] : {std::pair{0, 1}, std::pair{1, 0}, std::pair{-5, 5},
                        std::pair{kMaxImageSize + 1, 1}, std::pair{1, 1 << 30}}) {
        auto c = ColorImage::create(w, h);
        EXPECT_FALSE(c.ok());
        EXPECT_EQ(c.status().code(), ErrorCode::invalid_argument);
        EXPECT_NE(c.status().message().find(std::to_string(w)), std::string::npos);
        EXPECT_FALSE(DepthImage::create(w, h).ok());
    }
    EXPECT_TRUE(ColorImage::create(1, 1).ok());
    EXPECT_TRUE(DepthImage::create(kMaxImageSize, 1).ok());
}

TEST(BadInput, HugeCoordinatesDoNotBreakTheRasterizer) {
    // Finite but absurd positions: clipped or rejected, never an overflow or a hang.
    Targets t(16, 16);
    for (float big : {1e30f, -1e30f, 3e38f}) {
        std::vector<ClipSpaceVertex> v{{{big, 0, 0, 1}, {}},
                                       {{0, big, 0, 1}, {}},
                                       {{-big, -big, 0, 1}, {}},
                                       {{big, big, 0, 1e-30f}, {}}};
        DrawState state;
        state.cull = CullMode::none;
        draw(t, v, state, {0, 1, 2, 1, 2, 3, 0, 3, 2});
    }
}

}  // namespace
}  // namespace tessera::test
