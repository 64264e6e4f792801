// Faces of a few pixels take the rasterizer's short-edge path (src/raster/rasterize_tile.h: per
// 8x8 block, three edges at once, only the lanes that meet the face's box). Against the
// reference, pixel for pixel and triangle for triangle, with the kernels of every ISA this CPU
// has: faces at every offset from a block's corner, across a target whose border cuts its
// blocks, and huge faces of which only a corner of a few pixels is on the target (their box is
// small once clamped, their edges are not). Long slivers take the general walk.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

// Clip-space position (w = 1) of window position (x, y) in pixels on a w x h target.
vec4 at_pixel(float x, float y, int w, int h) {
    return {2.0f * x / float(w) - 1.0f, 1.0f - 2.0f * y / float(h), 0.25f, 1.0f};
}

Mesh small_faces(uint32_t seed, int w, int h, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> cx(-6.0f, float(w) + 6.0f), cy(-6.0f, float(h) + 6.0f);
    std::uniform_real_distribution<float> angle(0.0f, float(2 * M_PI)), spread(0.2f, 1.0f);
    Mesh m;
    for (int t = 0; t < count; ++t) {
        // From below a pixel to 14 pixels across: inside one block, across two, or more.
        const float r = log_uniform(rng, 0.3f, 7.0f);
        const float x0 = cx(rng), y0 = cy(rng);
        vec4 p[3];
        for (vec4& q : p) {
            const float a = angle(rng), s = r * spread(rng);
            q = at_pixel(x0 + s * std::cos(a), y0 + s * std::sin(a), w, h);
        }
        m.add_triangle(p[0], p[1], p[2], 1 + uint32_t(t), rng);
    }
    return m;
}

// Huge triangles whose long edge cuts a corner of the target a few pixels from it: the clamped
// box lies in one block, the edges are thousands of pixels long.
Mesh corner_cuts(int w, int h, uint32_t first_id) {
    std::mt19937 rng(7);
    Mesh m;
    const float far = 4000.0f, cut = 3.3f;
    const float W = float(w), H = float(h);
    // (corner, direction into the target) for the four corners.
    const float corners[4][4] = {{0, 0, 1, 1}, {W, 0, -1, 1}, {0, H, 1, -1}, {W, H, -1, -1}};
    uint32_t id = first_id;
    for (const auto& c : corners) {
        const float x = c[0], y = c[1], dx = c[2], dy = c[3];
        // Covers the points p with (p - corner) . (dx, dy) <= cut, out to `far` beyond.
        const vec4 a = at_pixel(x + dx * (cut + far), y - dy * far, w, h);
        const vec4 b = at_pixel(x - dx * far, y + dy * (cut + far), w, h);
        const vec4 o = at_pixel(x - dx * far, y - dy * far, w, h);
        m.add_triangle(a, b, o, id++, rng);
    }
    return m;
}

TEST(SmallFaces, EveryIsaRasterizesThemAsTheReferenceDoes) {
    for (const auto& [w, h] : {std::pair{61, 43}, std::pair{8, 8}, std::pair{130, 9}}) {
        const Mesh soup = small_faces(w * 131 + h, w, h, 600);
        const Mesh cuts = corner_cuts(w, h, 1000);
        const DrawState state = last_face_wins();
        auto scene = [&](auto& c) {
            SceneShader s;
            s.record = c.record();
            c.draw(s, soup.vertices, soup.indices, state);
            c.draw(s, cuts.vertices, cuts.indices, state);
        };
        const Frame check = render_reference(w, h, scene);
        // The corner cuts do reach the target, and only a few pixels of each corner.
        ASSERT_GT(check.per_draw.at(1).fragments_shaded, 4u);
        ASSERT_LT(check.per_draw.at(1).fragments_shaded, 4u * 12u);
        expect_matches_reference("small faces on " + std::to_string(w) + "x" + std::to_string(h), w,
                                 h, scene, configs_for_every_isa());
    }
}

// Long thin faces at every angle, crossing many blocks of a tile diagonally: the general walk
// leaves out each block row's blocks that an edge rejects before testing them
// (FaceEdgeSteps::columns), which must never leave out a covered block, at the target's ragged
// right border either.
Mesh slivers(uint32_t seed, int w, int h, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> cx(-20.0f, float(w) + 20.0f),
        cy(-20.0f, float(h) + 20.0f), angle(0.0f, float(2 * M_PI)), width(0.3f, 6.0f);
    Mesh m;
    for (int t = 0; t < count; ++t) {
        const float length = log_uniform(rng, 20.0f, 400.0f), a = angle(rng), d = width(rng);
        const float x0 = cx(rng), y0 = cy(rng);
        const float ux = std::cos(a), uy = std::sin(a);
        const vec4 p0 = at_pixel(x0, y0, w, h);
        const vec4 p1 = at_pixel(x0 + ux * length, y0 + uy * length, w, h);
        const vec4 p2 =
            at_pixel(x0 + ux * length * 0.5f - uy * d, y0 + uy * length * 0.5f + ux * d, w, h);
        m.add_triangle(p0, p1, p2, 1 + uint32_t(t), rng);
    }
    return m;
}

TEST(SmallFaces, SliversAcrossManyBlocksAsTheReferenceDoes) {
    for (const auto& [w, h] : {std::pair{203, 141}, std::pair{64, 64}, std::pair{131, 37}}) {
        const Mesh mesh = slivers(uint32_t(w * 7 + h), w, h, 400);
        const DrawState state = last_face_wins();
        auto scene = [&](auto& c) {
            SceneShader s;
            s.record = c.record();
            c.draw(s, mesh.vertices, mesh.indices, state);
        };
        expect_matches_reference("slivers on " + std::to_string(w) + "x" + std::to_string(h), w, h,
                                 scene, configs_for_every_isa());
    }
}

}  // namespace
}  // namespace tessera::test
