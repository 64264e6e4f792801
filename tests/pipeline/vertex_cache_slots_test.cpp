// Triangles whose three indices fall in the same slot of the direct-mapped vertex cache (indices
// 256 apart): each corner's shaded vertex and classification must survive the next corner's
// miss in that slot, so the fast pipeline still draws the reference's picture.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tessera/tessera.h"

namespace tessera {
namespace {

struct ColourShader {
    struct Vertex {
        vec4 position;
        float shade;
    };
    static constexpr int varying_count = 1;
    VertexOutput<1> vertex(const Vertex& v) const { return {v.position, {v.shade}}; }
    template <int N>
    void fragment(const FragmentInput<N, 1>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        out.color = Vec4<F>(in[0], F(1.0f) - in[0], F(0.5f), F(1.0f));
    }
};

TEST(VertexCacheSlots, CornersSharingASlotKeepTheirOwnVertices) {
    constexpr int kTriangles = 200, kSize = 96;
    std::vector<ColourShader::Vertex> vertices(3 * 256);
    std::vector<uint32_t> indices;
    for (int t = 0; t < kTriangles; ++t) {
        const float a = 0.0314f * float(t), r = 0.9f;
        for (int k = 0; k < 3; ++k) {
            const float angle = a + 2.1f * float(k);
            // Every other triangle pokes out of the near plane, so some are clipped.
            const float z = t % 2 == 0 ? 0.2f * float(k) : 1.4f * float(k) - 1.2f;
            vertices[size_t(256 * k + t)] = {
                vec4(r * std::cos(angle), r * std::sin(angle) * 0.8f, z, 1.0f),
                float(k) * 0.4f + 0.001f * float(t)};
            indices.push_back(uint32_t(256 * k + t));
        }
    }
    DrawState state;
    state.cull = CullMode::none;
    auto expected = ColorImage::create(kSize, kSize).value();
    auto fast = ColorImage::create(kSize, kSize).value();
    expected.clear(Rgba8{});
    fast.clear(Rgba8{});
    const std::span<const ColourShader::Vertex> vs(vertices);
    ASSERT_TRUE(reference::draw(ColourShader{}, vs, std::span<const uint32_t>(indices), state,
                                Framebuffer{&expected, nullptr})
                    .ok());
    for (int threads : {1, 2}) {
        auto pipeline = Pipeline::create({threads, 16, 0});
        ASSERT_TRUE(pipeline.ok());
        fast.clear(Rgba8{});
        auto stats = pipeline->draw(ColourShader{}, vs, std::span<const uint32_t>(indices), state,
                                    Framebuffer{&fast, nullptr});
        ASSERT_TRUE(stats.ok());
        EXPECT_GT(stats->triangles_clipped, 0u);
        int differ = 0;
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) differ += !(fast.at(x, y) == expected.at(x, y));
        EXPECT_EQ(differ, 0) << threads << " threads";
    }
}

}  // namespace
}  // namespace tessera
