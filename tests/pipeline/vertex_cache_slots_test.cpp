// Indices that fall in the same slot of the direct-mapped vertex cache (kVertexCacheSize apart):
// within one triangle, each corner's shaded vertex and classification must survive the next
// corner's miss in that slot; across triangles, a triangle waiting for setup in lanes must be set
// up before a later triangle's miss takes one of its slots. Either way the fast pipeline still
// draws the reference's picture.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tessera/kernel/stage_io.h"
#include "tessera/tessera.h"

namespace tessera {
namespace {

constexpr uint32_t kSlots = detail::kVertexCacheSize;  // indices this far apart share a slot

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

// The draw through the fast pipeline with `threads` workers onto a cleared size x size target:
// the number of pixels that differ from `expected`, and the draw's counters.
struct FastDraw {
    int differing_pixels = -1;
    DrawStats stats;
};
FastDraw draw_fast(int threads, const std::vector<ColourShader::Vertex>& vertices,
                   const std::vector<uint32_t>& indices, const DrawState& state,
                   const ColorImage& expected) {
    FastDraw out;
    auto pipeline = Pipeline::create({threads, 16, 0});
    auto fast = ColorImage::create(expected.width(), expected.height());
    if (!pipeline.ok() || !fast.ok()) {
        ADD_FAILURE() << "cannot create the pipeline or its target";
        return out;
    }
    fast->clear(Rgba8{});
    auto stats =
        pipeline->draw(ColourShader{}, std::span<const ColourShader::Vertex>(vertices),
                       std::span<const uint32_t>(indices), state, Framebuffer{&*fast, nullptr});
    if (!stats.ok()) {
        ADD_FAILURE() << stats.status().message();
        return out;
    }
    out.stats = *stats;
    out.differing_pixels = 0;
    for (int y = 0; y < expected.height(); ++y)
        for (int x = 0; x < expected.width(); ++x)
            out.differing_pixels += !(fast->at(x, y) == expected.at(x, y));
    return out;
}

TEST(VertexCacheSlots, CornersSharingASlotKeepTheirOwnVertices) {
    constexpr int kTriangles = 200, kSize = 96;
    std::vector<ColourShader::Vertex> vertices(3 * kSlots);
    std::vector<uint32_t> indices;
    for (int t = 0; t < kTriangles; ++t) {
        const float a = 0.0314f * float(t), r = 0.9f;
        for (int k = 0; k < 3; ++k) {
            const float angle = a + 2.1f * float(k);
            // Every other triangle pokes out of the near plane, so some are clipped.
            const float z = t % 2 == 0 ? 0.2f * float(k) : 1.4f * float(k) - 1.2f;
            vertices[size_t(kSlots * k + t)] = {
                vec4(r * std::cos(angle), r * std::sin(angle) * 0.8f, z, 1.0f),
                float(k) * 0.4f + 0.001f * float(t)};
            indices.push_back(uint32_t(kSlots * k + t));
        }
    }
    DrawState state;
    state.cull = CullMode::none;
    auto expected = ColorImage::create(kSize, kSize).value();
    expected.clear(Rgba8{});
    ASSERT_TRUE(reference::draw(ColourShader{}, std::span<const ColourShader::Vertex>(vertices),
                                std::span<const uint32_t>(indices), state,
                                Framebuffer{&expected, nullptr})
                    .ok());
    for (int threads : {1, 2}) {
        const FastDraw fast = draw_fast(threads, vertices, indices, state, expected);
        EXPECT_GT(fast.stats.triangles_clipped, 0u);
        EXPECT_EQ(fast.differing_pixels, 0) << threads << " threads";
    }
}

TEST(VertexCacheSlots, WaitingTrianglesAreSetUpBeforeALaterMissTakesTheirSlots) {
    // Triangle t has corners 3u + k + kSlots (t % 2), u = t / 2: consecutive triangles take the
    // same three slots with other vertices, while the first still waits for its setup.
    constexpr int kTriangles = 300, kSize = 96;
    std::vector<ColourShader::Vertex> vertices(2 * kSlots + 3 * kTriangles);
    std::vector<uint32_t> indices;
    for (int t = 0; t < kTriangles; ++t) {
        const uint32_t base = uint32_t(3 * (t / 2)) + kSlots * uint32_t(t % 2);
        const float cx = -0.8f + 1.6f * float((t * 37) % 29) / 28.0f;
        const float cy = -0.8f + 1.6f * float((t * 11) % 23) / 22.0f;
        const float flip = t % 5 == 0 ? -1.0f : 1.0f;  // some back faces, culled
        for (int k = 0; k < 3; ++k) {
            const float angle = 0.7f * float(t) + flip * 2.1f * float(k);
            const float r = 0.05f + 0.02f * float(t % 7);
            // One shade per triangle, in the middle of an 8-bit step: a pixel's colour names the
            // triangle that drew it (exactly, where varyings in general match within 1/255).
            vertices[base + uint32_t(k)] = {
                vec4(cx + r * std::cos(angle), cy + r * std::sin(angle), 0.3f, 1.0f),
                (float(t % 250) + 0.5f) / 255.0f};
            indices.push_back(base + uint32_t(k));
        }
    }
    DrawState state;
    state.cull = CullMode::back;
    auto expected = ColorImage::create(kSize, kSize).value();
    expected.clear(Rgba8{});
    auto reference_stats =
        reference::draw(ColourShader{}, std::span<const ColourShader::Vertex>(vertices),
                        std::span<const uint32_t>(indices), state, Framebuffer{&expected, nullptr});
    ASSERT_TRUE(reference_stats.ok());
    EXPECT_GT(reference_stats->triangles_culled, 0u);
    for (int threads : {1, 2}) {
        const FastDraw fast = draw_fast(threads, vertices, indices, state, expected);
        EXPECT_EQ(fast.stats.triangles_culled, reference_stats->triangles_culled);
        EXPECT_EQ(fast.stats.triangles_rasterized, reference_stats->triangles_rasterized);
        EXPECT_EQ(fast.differing_pixels, 0) << threads << " threads";
    }
}

}  // namespace
}  // namespace tessera
