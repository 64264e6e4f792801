// Instanced draws (Instances, draw.h): every triangle once per instance, instance after
// instance, the vertex shader given the instance's index. The expectation is computed
// independently: one reference draw per instance with the index as a uniform. Both pipelines'
// instanced draws must give that picture, for every thread count, tile and batch size, under a
// memory budget too, and the stats must count every instance.
#include <gtest/gtest.h>

#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

constexpr int kW = 97, kH = 61;

// Moves instance i right by i / 8 of the clip-space w and up by i / 16, and gives its
// triangles ids of their own, so overlapping instances show which was drawn last.
VertexOutput<6> place(const SceneShader& inner, const SceneVertex& v, uint32_t instance) {
    VertexOutput<6> out = inner.vertex(v);
    out.position.x += float(instance) * 0.125f * out.position.w;
    out.position.y += float(instance) * 0.0625f * out.position.w;
    out.varyings[0] += float(instance) * 1000.0f;
    return out;
}

struct InstancedShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 6;
    SceneShader inner;
    VertexOutput<6> vertex(const Vertex& v, uint32_t instance) const {
        return place(inner, v, instance);
    }
    template <int N>
    void fragment(const FragmentInput<N, 6>& in, FragmentOutput<N>& out) const {
        inner.fragment(in, out);
    }
};

// The same instance as a uniform: what one draw per instance gives.
struct OneInstanceShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 6;
    SceneShader inner;
    uint32_t instance = 0;
    VertexOutput<6> vertex(const Vertex& v) const { return place(inner, v, instance); }
    template <int N>
    void fragment(const FragmentInput<N, 6>& in, FragmentOutput<N>& out) const {
        inner.fragment(in, out);
    }
};

struct Expected {
    Targets targets{kW, kH};
    DrawStats stats;
};

constexpr Tolerance kIdsPromised{0, 1e-6f};

// One draw per instance, with the reference pipeline or `fast`.
Expected one_draw_per_instance(const Mesh& mesh, Instances instances, const DrawState& state,
                               Pipeline* fast = nullptr) {
    Expected e;
    OneInstanceShader shader;
    shader.inner.paint = Paint::id;
    const std::span<const SceneVertex> v(mesh.vertices);
    const std::span<const uint32_t> i(mesh.indices);
    for (uint32_t n = 0; n < instances.count; ++n) {
        shader.instance = instances.first + n;
        const Result<DrawStats> r =
            fast ? fast->draw(shader, v, i, state, e.targets.framebuffer())
                 : reference::draw(shader, v, i, state, e.targets.framebuffer());
        EXPECT_TRUE(r.ok()) << r.status().message();
        if (r.ok()) e.stats += *r;
    }
    return e;
}

TEST(Instancing, BothPipelinesDrawEveryInstanceInOrder) {
    const Mesh mesh = soup_2d(51, kW, kH, 120);
    InstancedShader shader;
    shader.inner.paint = Paint::id;
    for (const DrawState& state : {DrawState{}, last_face_wins()}) {
        for (const Instances instances : {Instances{5, 0}, Instances{3, 7}, Instances{1, 2}}) {
            const Expected expected = one_draw_per_instance(mesh, instances, state);
            Targets ref(kW, kH);
            const Result<DrawStats> r = reference::draw(
                shader, std::span<const SceneVertex>(mesh.vertices),
                std::span<const uint32_t>(mesh.indices), instances, state, ref.framebuffer());
            ASSERT_TRUE(r.ok()) << r.status().message();
            EXPECT_TRUE(images_match(expected.targets, ref, kExact, "one draw each", "reference"));
            EXPECT_TRUE(stats_match(expected.stats, *r));
            EXPECT_EQ(r->triangles_in, mesh.triangles() * instances.count);
            for (PipelineConfig config : {PipelineConfig{1, 64, 0}, PipelineConfig{2, 16, 0},
                                          PipelineConfig{3, 8, 13}, PipelineConfig{2, 32, 0}}) {
                if (config.tile_size == 32) config.memory_budget_bytes = 64 << 20;  // phases
                SCOPED_TRACE(describe(config) + " instances " + std::to_string(instances.count) +
                             " from " + std::to_string(instances.first));
                std::optional<Pipeline> p = make_pipeline(config);
                ASSERT_TRUE(p);
                Targets fast(kW, kH);
                const Result<DrawStats> f = p->draw(
                    shader, std::span<const SceneVertex>(mesh.vertices),
                    std::span<const uint32_t>(mesh.indices), instances, state, fast.framebuffer());
                ASSERT_TRUE(f.ok()) << f.status().message();
                // The promise against the reference (ids are exact colours; depth within
                // 1e-6), and the same bits as one fast draw per instance.
                EXPECT_TRUE(
                    images_match(expected.targets, fast, kIdsPromised, "reference", "fast"));
                EXPECT_TRUE(stats_match(expected.stats, *f));
                const Expected one_by_one = one_draw_per_instance(mesh, instances, state, &*p);
                EXPECT_TRUE(
                    images_match(one_by_one.targets, fast, kExact, "one fast draw each", "fast"));
            }
        }
    }
}

TEST(Instancing, SubmittedInstancedDrawsGiveOneStatsEntryEach) {
    const Mesh mesh = soup_2d(52, kW, kH, 80);
    InstancedShader shader;
    shader.inner.paint = Paint::id;
    std::optional<Pipeline> p = make_pipeline({2, 16, 0});
    ASSERT_TRUE(p);
    Targets got(kW, kH);
    const std::span<const SceneVertex> v(mesh.vertices);
    const std::span<const uint32_t> i(mesh.indices);
    ASSERT_TRUE(p->submit(shader, v, i, Instances{4, 0}, last_face_wins(), got.framebuffer()).ok());
    ASSERT_TRUE(p->submit(shader, v, i, Instances{0, 0}, last_face_wins(), got.framebuffer()).ok());
    ASSERT_TRUE(p->submit(shader, v, i, Instances{2, 4}, last_face_wins(), got.framebuffer()).ok());
    p->flush();
    const Result<std::vector<DrawStats>> r = p->finish();
    ASSERT_TRUE(r.ok()) << r.status().message();
    ASSERT_EQ(r->size(), 3u);
    EXPECT_EQ((*r)[0].triangles_in, 4 * mesh.triangles());
    EXPECT_EQ((*r)[1].triangles_in, 0u);
    EXPECT_EQ((*r)[2].triangles_in, 2 * mesh.triangles());
    // Instances 0-3 then 4-5: one draw per instance, 0 to 5.
    const Expected expected = one_draw_per_instance(mesh, Instances{6, 0}, last_face_wins(), &*p);
    EXPECT_TRUE(images_match(expected.targets, got, kExact, "one draw each", "fast"));
}

TEST(Instancing, NoInstancesDrawNothingAndIndicesPastThirtyTwoBitsAreRefused) {
    const Mesh mesh = soup_2d(53, kW, kH, 20);
    InstancedShader shader;
    std::optional<Pipeline> p = make_pipeline({2, 16, 0});
    ASSERT_TRUE(p);
    Targets t(kW, kH);
    const std::span<const SceneVertex> v(mesh.vertices);
    const std::span<const uint32_t> i(mesh.indices);
    const Result<DrawStats> none =
        p->draw(shader, v, i, Instances{0, 5}, DrawState{}, t.framebuffer());
    ASSERT_TRUE(none.ok());
    EXPECT_EQ(none->triangles_in, 0u);
    EXPECT_EQ(none->fragments_shaded, 0u);
    for (const Rgba8& c : t.color.pixels()) ASSERT_EQ(c, (Rgba8{0, 0, 0, 0}));
    const Instances past{2, UINT32_MAX};
    const Result<DrawStats> fast = p->draw(shader, v, i, past, DrawState{}, t.framebuffer());
    EXPECT_EQ(fast.status().code(), ErrorCode::invalid_argument);
    EXPECT_NE(fast.status().message().find("instances"), std::string::npos)
        << fast.status().message();
    const Result<DrawStats> ref = reference::draw(shader, v, i, past, DrawState{}, t.framebuffer());
    EXPECT_EQ(ref.status().message(), fast.status().message());
    EXPECT_TRUE(p->draw(shader, v, i, Instances{1, UINT32_MAX}, DrawState{}, t.framebuffer()).ok());
}

}  // namespace
}  // namespace tessera::test
