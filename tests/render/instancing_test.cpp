// Meshes that several nodes share are drawn with instanced draws (render::flatten_scene): one
// copy of the mesh and a transform per node, placed by the shaders' InstancePlacement. The
// expectations come from the flattened scene, every copy in world space, which the other render
// tests check against the contract.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "render/draw_batches.h"
#include "render_scene.h"

namespace {

using namespace render_test;

// A bumpy n x n grid of quads over [-1, 1]^2 facing +z, with analytic normals (or none).
scene::Primitive bumpy_grid(int n, int material, bool normals = true) {
    scene::Primitive p;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float x = -1.0f + 2.0f * float(i) / float(n),
                        y = -1.0f + 2.0f * float(j) / float(n);
            p.positions.push_back({x, y, 0.15f * std::sin(3.0f * x) * std::cos(2.0f * y)});
            if (normals)
                p.normals.push_back(
                    normalize(vec3(-0.45f * std::cos(3.0f * x) * std::cos(2.0f * y),
                                   0.3f * std::sin(3.0f * x) * std::sin(2.0f * y), 1.0f)));
            p.uvs.push_back({float(i) / float(n), float(j) / float(n)});
        }
    const uint32_t stride = uint32_t(n + 1);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t a = uint32_t(j) * stride + uint32_t(i), b = a + 1, c = a + stride,
                           d = c + 1;
            p.indices.insert(p.indices.end(), {a, b, d, a, d, c});
        }
    p.material = material;
    return p;
}

// One mesh (a 12 x 12 grid: 288 triangles, enough to be instanced) drawn by the given nodes,
// before a backdrop drawn once.
scene::Scene shared_mesh(const std::vector<mat4>& worlds, bool normals = true) {
    scene::Scene s;
    s.materials = {plain({0.8f, 0.5f, 0.3f}), plain({0.3f, 0.6f, 0.8f})};
    s.meshes.push_back({"tile", {bumpy_grid(12, 0, normals)}});
    s.meshes.push_back({"backdrop", {rectangle(-3, 3, -3, 3, -1, 1)}});
    for (const mat4& w : worlds) s.instances.push_back({0, w, ""});
    s.instances.push_back({1, mat4::identity(), "backdrop"});
    return s;
}

const std::vector<mat4> kPlacements = {
    mat4::translate({-1.2f, 0.6f, 0.0f}) * mat4::scale({0.5f, 0.5f, 0.5f}),
    mat4::translate({0.9f, 0.5f, 0.2f}) * mat4::rotate({1, 1, 0}, 0.7f) *
        mat4::scale({0.6f, 0.4f, 0.6f}),
    mat4::translate({0.0f, -1.0f, -0.3f}) * mat4::rotate({0, 0, 1}, 2.0f) *
        mat4::scale({0.7f, 0.7f, 1.5f}),
};

void expect_same_vertex(const render::RenderVertex& a, const render::RenderVertex& b) {
    EXPECT_EQ(a.position.x, b.position.x);
    EXPECT_EQ(a.position.y, b.position.y);
    EXPECT_EQ(a.position.z, b.position.z);
    EXPECT_EQ(a.normal.x, b.normal.x);
    EXPECT_EQ(a.normal.y, b.normal.y);
    EXPECT_EQ(a.normal.z, b.normal.z);
    EXPECT_EQ(a.uv.x, b.uv.x);
    EXPECT_EQ(a.uv.y, b.uv.y);
}

TEST(Instancing, ASharedMeshIsKeptOnceAndPlacedAsFlatteningPlacesItsCopies) {
    std::vector<mat4> worlds = kPlacements;
    worlds.push_back(mat4::translate({1.0f, -1.0f, 0.0f}) * mat4::scale({-0.5f, 0.5f, 0.5f}));
    const scene::Scene s = shared_mesh(worlds);
    const render::FlatScene instanced = render::flatten_scene(s);
    const render::FlatScene flat = render::flatten_scene(s, false);
    const size_t n = s.meshes[0].primitives[0].positions.size();

    // The three unmirrored nodes share one instanced batch of the mesh's own vertices; the
    // mirrored one (its triangles' winding reversed) and the backdrop are flattened.
    ASSERT_EQ(instanced.batches.size(), 3u);
    const render::DrawBatch& shared = instanced.batches[0];
    ASSERT_EQ(shared.instances.size(), 3u);
    ASSERT_EQ(shared.vertices.size(), n);
    EXPECT_EQ(shared.indices, s.meshes[0].primitives[0].indices);
    EXPECT_TRUE(instanced.batches[1].instances.empty());
    EXPECT_EQ(instanced.batches[1].vertices.size(), n);  // the mirrored copy
    EXPECT_EQ(instanced.triangle_count, flat.triangle_count);
    EXPECT_EQ(instanced.triangle_count, 4u * 288u + 2u);

    // Flattened, the four copies come one after another in one batch.
    ASSERT_EQ(flat.batches[0].vertices.size(), 4 * n);
    for (uint32_t k = 0; k < 3; ++k) {
        const render::InstancePlacement place{shared.instances.data(), flat.bounds.render_scale};
        for (size_t i = 0; i < n; ++i)
            expect_same_vertex(place(shared.vertices[i], k), flat.batches[0].vertices[k * n + i]);
    }
    for (size_t i = 0; i < n; ++i)
        expect_same_vertex(instanced.batches[1].vertices[i], flat.batches[0].vertices[3 * n + i]);
    EXPECT_EQ(instanced.bounds.center.x, flat.bounds.center.x);
    EXPECT_EQ(instanced.bounds.center.y, flat.bounds.center.y);
    EXPECT_EQ(instanced.bounds.center.z, flat.bounds.center.z);
    EXPECT_EQ(instanced.bounds.radius, flat.bounds.radius);
}

TEST(Instancing, FarFromTheOriginTheRenderScaleIsAppliedAsFlatteningAppliesIt) {
    std::vector<mat4> worlds;
    for (const mat4& w : kPlacements) worlds.push_back(mat4::scale({3e15f, 3e15f, 3e15f}) * w);
    scene::Scene s = shared_mesh(worlds);
    s.instances.back().world = mat4::scale({3e15f, 3e15f, 3e15f});
    const render::FlatScene instanced = render::flatten_scene(s);
    const render::FlatScene flat = render::flatten_scene(s, false);
    ASSERT_NE(flat.bounds.render_scale, 1.0f);
    ASSERT_EQ(instanced.bounds.render_scale, flat.bounds.render_scale);
    const render::DrawBatch& shared = instanced.batches[0];
    ASSERT_EQ(shared.instances.size(), 3u);
    const size_t n = shared.vertices.size();
    const render::InstancePlacement place{shared.instances.data(), flat.bounds.render_scale};
    for (uint32_t k = 0; k < 3; ++k)
        for (size_t i = 0; i < n; ++i)
            expect_same_vertex(place(shared.vertices[i], k), flat.batches[0].vertices[k * n + i]);
}

TEST(Instancing, FlatNormalsKeepTheirDirections) {
    const scene::Scene s = shared_mesh(kPlacements, false);
    const render::FlatScene instanced = render::flatten_scene(s);
    const render::FlatScene flat = render::flatten_scene(s, false);
    const render::DrawBatch& shared = instanced.batches[0];
    ASSERT_EQ(shared.instances.size(), 3u);
    const size_t n = shared.vertices.size();  // three a triangle, in the flattened order too
    ASSERT_EQ(flat.batches[0].vertices.size(), 3 * n);
    const render::InstancePlacement place{shared.instances.data(), 1.0f};
    for (uint32_t k = 0; k < 3; ++k)
        for (size_t i = 0; i < n; ++i) {
            const render::RenderVertex a = place(shared.vertices[i], k);
            const render::RenderVertex& b = flat.batches[0].vertices[k * n + i];
            EXPECT_EQ(a.position.x, b.position.x);
            EXPECT_EQ(a.position.y, b.position.y);
            EXPECT_EQ(a.position.z, b.position.z);
            EXPECT_GT(dot(normalize(a.normal), normalize(b.normal)), 1.0f - 1e-6f) << k << " " << i;
        }
}

TEST(Instancing, OnlyWhatAnInstancedDrawServesIsInstanced) {
    const auto instanced_batches = [](const scene::Scene& s) {
        size_t count = 0;
        for (const render::DrawBatch& b : render::flatten_scene(s).batches)
            count += !b.instances.empty();
        return count;
    };
    EXPECT_EQ(instanced_batches(shared_mesh(kPlacements)), 1u);
    EXPECT_EQ(instanced_batches(shared_mesh({kPlacements[0]})), 0u);  // one node
    // Blended: drawn in scene order, copy by copy.
    scene::Scene blended = shared_mesh(kPlacements);
    blended.materials[0].alpha_mode = scene::AlphaMode::blend;
    EXPECT_EQ(instanced_batches(blended), 0u);
    // A few triangles: a draw per copy would cost more than the copies.
    scene::Scene small = shared_mesh(kPlacements);
    small.meshes[0].primitives[0] = bumpy_grid(4, 0);
    EXPECT_EQ(instanced_batches(small), 0u);
    // Lines of a shared mesh stay flattened; its triangles are instanced beside them.
    scene::Scene mixed = shared_mesh(kPlacements);
    scene::Primitive lines = bumpy_grid(12, 0);
    lines.topology = scene::Topology::lines;
    lines.indices.resize(lines.indices.size() / 6 * 6);
    mixed.meshes[0].primitives.push_back(lines);
    EXPECT_EQ(instanced_batches(mixed), 1u);
    const render::FlatScene m = render::flatten_scene(mixed);
    EXPECT_EQ(m.line_count, render::flatten_scene(mixed, false).line_count);
    EXPECT_EQ(m.line_count, 3 * lines.indices.size() / 2);
}

TEST(Instancing, FlatSceneSizeCountsTheSharedMeshOnce) {
    std::vector<mat4> worlds(50, kPlacements[1]);
    const scene::Scene s = shared_mesh(worlds);
    const render::FlatSceneSize instanced = render::flat_scene_size(s);
    const render::FlatSceneSize flat = render::flat_scene_size(s, false);
    EXPECT_EQ(instanced.triangles, flat.triangles);
    EXPECT_EQ(instanced.triangles, 50u * 288u + 2u);
    EXPECT_LT(instanced.bytes * 10, flat.bytes);
    // Still an upper bound of what flattening makes.
    const render::FlatScene f = render::flatten_scene(s);
    uint64_t made = 0;
    for (const render::DrawBatch& b : f.batches)
        made += b.vertices.size() * sizeof(render::RenderVertex) +
                b.indices.size() * sizeof(uint32_t) +
                b.instances.size() * sizeof(render::InstanceTransform);
    EXPECT_LE(made, instanced.bytes);
}

// The picture of an instanced scene is the flattened scene's, pixel for pixel, in every shading
// mode, lit with shadows included, through the fast pipeline and the reference one.
TEST(Instancing, DrawsTheFlattenedScenesPicture) {
    const scene::Scene s = shared_mesh(kPlacements);
    for (const render::Shading shading : {render::Shading::lit, render::Shading::unlit,
                                          render::Shading::normal, render::Shading::depth}) {
        render::RenderSettings settings = front_view(shading, 96);
        settings.shadow_map_size = 128;
        for (const bool fast : {true, false}) {
            render::RenderSettings flattened = settings;
            flattened.instancing = false;
            const ColorImage want = draw_picture(s, flattened, fast);
            const ColorImage got = draw_picture(s, settings, fast);
            ASSERT_EQ(got.width(), want.width());
            int differing = 0;
            for (int y = 0; y < want.height(); ++y)
                for (int x = 0; x < want.width(); ++x)
                    differing += std::memcmp(&got.at(x, y), &want.at(x, y), sizeof(Rgba8)) != 0;
            EXPECT_EQ(differing, 0)
                << render::shading_name(shading) << (fast ? " fast" : " reference");
        }
    }
}

// Within the one level the two pipelines' lit shading differs by on curved surfaces (rounding in
// normalising the interpolated normal at other lane widths), as the flattened scene does.
TEST(Instancing, TheFastAndReferencePipelinesAgreeOnAnInstancedFrame) {
    const scene::Scene s = shared_mesh(kPlacements);
    render::RenderSettings settings = front_view(render::Shading::lit, 96);
    settings.shadow_map_size = 128;
    const std::optional<render::SceneRenderer> fast = draw_frame(s, settings, true);
    const std::optional<render::SceneRenderer> reference = draw_frame(s, settings, false);
    ASSERT_TRUE(fast && reference);
    int off_by_more = 0, differing = 0;
    for (int y = 0; y < 96; ++y)
        for (int x = 0; x < 96; ++x) {
            const Rgba8 a = fast->color().at(x, y), b = reference->color().at(x, y);
            const int d = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b),
                                    std::abs(a.a - b.a)});
            off_by_more += d > 1;
            differing += d > 0;
        }
    EXPECT_EQ(off_by_more, 0);
    EXPECT_LT(differing, 96 * 96 / 20);
}

}  // namespace
