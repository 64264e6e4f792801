// A target written by one draw is sampled by a later one: depth (as shadow maps are) and colour.
#include <gtest/gtest.h>

#include "reference/support.h"
#include "tessera/texture.h"

namespace tessera::test {
namespace {

// Full-screen pass that copies texel (x, y) of a texture into pixel (x, y).
struct CopyShader {
    using Vertex = ClipSpaceVertex;
    static constexpr int varying_count = 0;
    TextureView source;
    VertexOutput<0> vertex(const Vertex& v) const { return {v.position}; }
    template <int N>
    void fragment(const FragmentInput<N, 0>& in, FragmentOutput<N>& out) const {
        const Int<N> x = truncate_to_int(in.position.x), y = truncate_to_int(in.position.y);
        out.color = fetch<N>(source, 0, x, y);
    }
};

const std::vector<uint32_t> kQuad{0, 1, 2, 0, 2, 3};

std::vector<ClipSpaceVertex> screen_quad(vec4 lo_z_hi_z, std::array<float, 4> colour) {
    // Depth varies from left (z = lo) to right (z = hi) in clip space.
    const float lo = lo_z_hi_z.x, hi = lo_z_hi_z.y;
    return {{{-1, -1, lo, 1}, colour},
            {{1, -1, hi, 1}, colour},
            {{1, 1, hi, 1}, colour},
            {{-1, 1, lo, 1}, colour}};
}

TEST(RenderToTexture, DepthWrittenByOneDrawIsSampledByTheNext) {
    const int size = 16;
    auto depth = DepthImage::create(size, size);
    ASSERT_TRUE(depth.ok());
    depth->clear(1.0f);
    CountingShader depth_pass;
    auto quad = screen_quad({-1, 1, 0, 0}, {});
    ASSERT_TRUE(reference::draw(depth_pass, std::span<const ClipSpaceVertex>(quad),
                                std::span<const uint32_t>(kQuad), DrawState{},
                                Framebuffer{nullptr, &depth.value()})
                    .ok());

    Targets out(size, size);
    CopyShader copy;
    copy.source = depth->as_texture();
    auto full = screen_quad({0, 0, 0, 0}, {});
    DrawState state;
    state.depth_func = DepthFunc::always;
    ASSERT_TRUE(reference::draw(copy, std::span<const ClipSpaceVertex>(full),
                                std::span<const uint32_t>(kQuad), state, out.framebuffer())
                    .ok());
    for (int x = 0; x < size; ++x) {
        // Window depth at the centre of column x: (x + 0.5) / size, stored and read back.
        const float stored = depth->at(x, 3);
        EXPECT_NEAR(stored, (x + 0.5f) / size, 1e-6f);
        EXPECT_EQ(out.color.at(x, 3).r, to_rgba8(vec4(stored, 0, 0, 1)).r) << x;
        EXPECT_EQ(out.color.at(x, 3).a, 255);
    }
}

TEST(RenderToTexture, ColourWrittenByOneDrawIsSampledByTheNext) {
    const int size = 8;
    Targets first(size, size);
    CountingShader colour_pass;
    auto left = screen_quad({0, 0, 0, 0}, {1, 0.5f, 0, 1});
    ASSERT_TRUE(reference::draw(colour_pass, std::span<const ClipSpaceVertex>(left),
                                std::span<const uint32_t>(kQuad), DrawState{}, first.framebuffer())
                    .ok());
    Targets second(size, size);
    CopyShader copy;
    copy.source = first.color.as_texture();
    ASSERT_TRUE(reference::draw(copy, std::span<const ClipSpaceVertex>(left),
                                std::span<const uint32_t>(kQuad), DrawState{}, second.framebuffer())
                    .ok());
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) EXPECT_EQ(second.color.at(x, y), first.color.at(x, y));
    EXPECT_EQ(second.color.at(2, 2), (Rgba8{255, 128, 0, 255}));
}

}  // namespace
}  // namespace tessera::test
