// Flattening a scene for drawing: world space, mirrored winding, flat normals, bounds, batches.
#include <gtest/gtest.h>

#include <cmath>

#include "render/draw_batches.h"
#include "render_scene.h"

namespace {

using namespace render_test;

vec3 geometric_normal(const render::DrawBatch& b, size_t t) {
    const vec3 a = b.vertices[b.indices[t]].position, c = b.vertices[b.indices[t + 1]].position,
               d = b.vertices[b.indices[t + 2]].position;
    return cross(c - a, d - a);
}

TEST(Flatten, PositionsAndNormalsGoToWorldSpace) {
    scene::Primitive p = rectangle(0, 1, 0, 1, 0, -1);
    // A plane tilted about x, then stretched along y: its normal goes through the
    // inverse-transpose, (0, -1, 1) -> (0, -1/2, 1), not through the matrix itself.
    p.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 1}, {0, 1, 1}};
    p.normals.assign(4, vec3(0, -1, 1));
    const mat4 world = mat4::translate({5, 0, 0}) * mat4::scale({1, 2, 1});
    const render::FlatScene flat = render::flatten_scene(scene_of({p}, {}, world));
    ASSERT_EQ(flat.batches.size(), 1u);
    const render::DrawBatch& b = flat.batches[0];
    ASSERT_EQ(b.vertices.size(), 4u);
    EXPECT_EQ(b.vertices[2].position.x, 6.0f);
    EXPECT_EQ(b.vertices[2].position.y, 2.0f);
    EXPECT_EQ(b.vertices[2].position.z, 1.0f);
    const vec3 n = normalize(b.vertices[0].normal);
    const vec3 want = normalize(vec3(0.0f, -0.5f, 1.0f));
    EXPECT_NEAR(n.y, want.y, 1e-6f);
    EXPECT_NEAR(n.z, want.z, 1e-6f);
    // Still perpendicular to the transformed surface.
    EXPECT_NEAR(dot(b.vertices[0].normal, b.vertices[3].position - b.vertices[0].position), 0.0f,
                1e-6f);
    EXPECT_EQ(flat.triangle_count, 2u);
}

TEST(Flatten, MirroringMatrixReversesWinding) {
    const scene::Primitive p = rectangle(0, 1, 0, 1, 0, -1);
    for (const mat4& world : {mat4::identity(), mat4::scale({-1, 1, 1}), mat4::scale({1, 1, -2})}) {
        const render::FlatScene flat = render::flatten_scene(scene_of({p}, {}, world));
        const render::DrawBatch& b = flat.batches[0];
        for (size_t t = 0; t < b.indices.size(); t += 3) {
            // The winding still agrees with the (transformed) normal: front faces stay front.
            EXPECT_GT(dot(geometric_normal(b, t), b.vertices[b.indices[t]].normal), 0.0f);
        }
    }
}

TEST(Flatten, MissingNormalsBecomeFlatFaceNormals) {
    scene::Primitive p;
    p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    p.indices = {0, 1, 2, 0, 3, 1};  // two faces of a corner, sharing vertices 0 and 1
    const render::FlatScene flat =
        render::flatten_scene(scene_of({p}, {}, mat4::scale({1, 1, -1})));
    const render::DrawBatch& b = flat.batches[0];
    ASSERT_EQ(b.vertices.size(), 6u);  // three vertices a triangle
    for (size_t t = 0; t < 6; t += 3)
        for (size_t k = 0; k < 3; ++k) {
            const vec3 n = normalize(b.vertices[b.indices[t + k]].normal);
            const vec3 g = normalize(geometric_normal(b, t));
            EXPECT_NEAR(dot(n, g), 1.0f, 1e-6f);
        }
    // Face 0 lies in z = 0 and is mirrored in z: its flat normal is -z seen after mirroring and
    // reversal (counter-clockwise (0,0,0), (0,1,0), (1,0,0) about -z).
    EXPECT_NEAR(normalize(b.vertices[0].normal).z, -1.0f, 1e-6f);
}

TEST(Flatten, BoundsCountOnlyVerticesOfDrawnTriangles) {
    scene::Primitive p = rectangle(-1, 1, -1, 1, 0, -1);
    p.positions.push_back({100, 100, 100});  // used by no triangle
    p.normals.push_back({0, 0, 1});
    p.uvs.push_back({0, 0});
    const render::FlatScene flat = render::flatten_scene(scene_of({p}, {}));
    EXPECT_FLOAT_EQ(flat.bounds.center.x, 0.0f);
    EXPECT_FLOAT_EQ(flat.bounds.radius, std::sqrt(2.0f));
    // Nothing drawn: C = 0, R = 1.
    const render::FlatScene empty = render::flatten_scene({});
    EXPECT_FLOAT_EQ(empty.bounds.radius, 1.0f);
    EXPECT_FLOAT_EQ(empty.bounds.center.y, 0.0f);
}

TEST(Flatten, PrimitivesOfOneMaterialShareABatch) {
    const std::vector<scene::Material> m = {plain({1, 0, 0}), plain({0, 1, 0}, true)};
    const render::FlatScene flat =
        render::flatten_scene(scene_of({rectangle(0, 1, 0, 1, 0, 0), rectangle(1, 2, 0, 1, 0, 0),
                                        rectangle(2, 3, 0, 1, 0, 1), rectangle(3, 4, 0, 1, 0, 0)},
                                       m));
    ASSERT_EQ(flat.batches.size(), 2u);  // red (three rectangles, in scene order), then green
    ASSERT_EQ(flat.batches[0].indices.size(), 18u);
    EXPECT_EQ(flat.batches[0].material, 0);
    EXPECT_FALSE(flat.batches[0].double_sided);
    EXPECT_TRUE(flat.batches[1].double_sided);
    // The third red rectangle (x in [3, 4]) comes after the first two.
    EXPECT_EQ(flat.batches[0].vertices[flat.batches[0].indices[12]].position.x, 3.0f);
    EXPECT_EQ(flat.triangle_count, 8u);
    // Vertex colour defaults to white, uv to (0,0) when missing.
    scene::Primitive bare;
    bare.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    bare.normals.assign(3, vec3(0, 0, 1));
    bare.indices = {0, 1, 2};
    const render::FlatScene b = render::flatten_scene(scene_of({bare}, {}));
    EXPECT_EQ(b.batches[0].vertices[1].color.x, 1.0f);
    EXPECT_EQ(b.batches[0].vertices[1].uv.x, 0.0f);
}

}  // namespace
