// classify_vertex (kernel/vertex_class.h), what the vertex stage keeps in its cache:
// the outcode is the plane inequalities' answer, computed here in double; the window position is
// the viewport transform's; and setting up a triangle from its classified corners gives what
// clipping and setting up its corners from scratch gives, counts included.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "geometry/clip.h"
#include "geometry/triangle_setup.h"
#include "tessera/kernel/primitive_setup.h"

namespace tessera::detail {
namespace {

constexpr int kWidth = 320, kHeight = 200;
const TargetShape kShape = TargetShape::for_draw(kWidth, kHeight, DrawState{});

unsigned expected_outcode(const vec4& p) {
    const double x = p.x, y = p.y, z = p.z, w = p.w;
    const double gx = kShape.space.guard_x, gy = kShape.space.guard_y;
    const double d[6] = {gx * w + x, gx * w - x, gy * w + y, gy * w - y, w + z, w - z};
    unsigned code = 0;
    for (int i = 0; i < 6; ++i)
        if (!(d[i] >= 0.0)) code |= 1u << i;
    return code;
}

TEST(VertexClass, OutcodeAndWindowOfEachKindOfVertex) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (const vec4& bad : {vec4(nan, 0, 0, 1), vec4(0, 0, 0, inf), vec4(0, -inf, 0, 1)}) {
        VertexClass c;
        classify_vertex(bad, kShape, c);
        EXPECT_EQ(c.outcode, VertexClass::kInvalid);
    }

    const vec4 inside(0.25f, -0.5f, 0.1f, 2.0f);
    VertexClass in;
    classify_vertex(inside, kShape, in);
    EXPECT_EQ(in.outcode, 0u);
    EXPECT_TRUE(in.positive_w);
    const WindowVertex w = to_window(inside, kWidth, kHeight);
    EXPECT_EQ(in.window.x, w.x);
    EXPECT_EQ(in.window.y, w.y);
    EXPECT_EQ(in.window.z, w.z);
    EXPECT_EQ(in.window.q, w.q);

    // Behind the eye, beyond the far plane, far out of the guard band.
    for (const vec4& p : {vec4(0, 0, -3, 1), vec4(0, 0, 2, 1), vec4(1e9f, 0, 0, 1),
                          vec4(0, -1e9f, 0.5f, 1), vec4(1, 1, 1, -1)}) {
        VertexClass c;
        classify_vertex(p, kShape, c);
        EXPECT_EQ(c.outcode, expected_outcode(p)) << p.x << " " << p.y << " " << p.z << " " << p.w;
        EXPECT_NE(c.outcode, 0u);
        EXPECT_EQ(c.positive_w, p.w > 0.0f);
    }
    // The degenerate clip-space origin is inside every plane, with w = 0.
    VertexClass origin;
    classify_vertex(vec4(0, 0, 0, 0), kShape, origin);
    EXPECT_EQ(origin.outcode, 0u);
    EXPECT_FALSE(origin.positive_w);
}

bool same(const TriangleSetup& a, const TriangleSetup& b) {
    for (int i = 0; i < 3; ++i) {
        if (a.v[i].x != b.v[i].x || a.v[i].y != b.v[i].y || a.order[i] != b.order[i]) return false;
        if (a.edge[i].a != b.edge[i].a || a.edge[i].b != b.edge[i].b ||
            a.edge[i].c != b.edge[i].c || a.edge[i].bias != b.edge[i].bias)
            return false;
    }
    return a.area == b.area && a.front_facing == b.front_facing && a.min_x == b.min_x &&
           a.min_y == b.min_y && a.max_x == b.max_x && a.max_y == b.max_y;
}

// Reference: clip and set up the corners without any cached classification, spelled out with
// the geometry functions themselves.
int set_up_from_scratch(const ClipVertex (&corner)[3], CullMode cull, DrawStats& stats,
                        TriangleSetup (&out)[kMaxSetUpTriangles]) {
    for (const ClipVertex& c : corner)
        for (int i = 0; i < 4; ++i)
            if (!std::isfinite(c.position[i])) return ++stats.triangles_invalid, 0;
    std::array<ClipVertex, kMaxClippedVertices> polygon;
    int count = 3;
    const ClipVertex* poly[kMaxClippedVertices] = {&corner[0], &corner[1], &corner[2]};
    switch (clip_triangle(corner[0], corner[1], corner[2], 1, kShape.space, polygon, count)) {
        case ClipResult::outside:
            return ++stats.triangles_culled, 0;
        case ClipResult::inside:
            break;
        case ClipResult::clipped:
            ++stats.triangles_clipped;
            for (int i = 0; i < count; ++i) poly[i] = &polygon[i];
            break;
    }
    WindowVertex window[kMaxClippedVertices];
    for (int i = 0; i < count; ++i) {
        if (!(poly[i]->position.w > 0.0f)) return ++stats.triangles_culled, 0;
        window[i] = to_window(poly[i]->position, kWidth, kHeight);
    }
    int emitted = 0;
    for (int i = 1; i + 1 < count; ++i)
        if (setup_triangle(window[0], window[i], window[i + 1], cull, kWidth, kHeight,
                           out[emitted]) == SetupResult::ok)
            ++emitted;
    stats.triangles_rasterized += uint64_t(emitted);
    if (emitted == 0) ++stats.triangles_culled;
    return emitted;
}

TEST(VertexClass, ClassifiedCornersSetUpAsFromScratch) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> near_view(-1.6f, 1.6f), depth(-1.5f, 1.5f),
        w_range(-0.3f, 3.0f), huge(-1e8f, 1e8f);
    std::uniform_int_distribution<int> kind(0, 19);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    int clipped = 0, invalid = 0, drawn = 0;
    for (int t = 0; t < 20000; ++t) {
        ClipVertex corner[3]{};
        VertexClass vertex_class[3];
        for (int i = 0; i < 3; ++i) {
            const int k = kind(rng);
            const float w = k == 0 ? 0.0f : w_range(rng);
            vec4 p(near_view(rng) * w, near_view(rng) * w, depth(rng) * w, w);
            if (k == 1) p.x = huge(rng);
            if (k == 2 && t % 7 == 0) p.y = nan;
            if (k == 3) p = vec4(0, 0, 0, 0);
            corner[i].position = p;
            corner[i].varyings[0] = float(i);
            classify_vertex(p, kShape, vertex_class[i]);
        }
        const CullMode cull = t % 3 == 0 ? CullMode::back : CullMode::none;
        std::array<ClipVertex, kMaxClippedVertices> polygon;
        SetUpTriangle got[kMaxSetUpTriangles];
        TriangleSetup want[kMaxSetUpTriangles];
        DrawStats got_stats, want_stats;
        const VertexClass* const classes[3] = {&vertex_class[0], &vertex_class[1],
                                               &vertex_class[2]};
        const int n = setup_primitive(corner, classes, 1, cull, kShape, polygon, got_stats, got);
        const int m = set_up_from_scratch(corner, cull, want_stats, want);
        ASSERT_EQ(n, m) << "triangle " << t;
        for (int k = 0; k < n; ++k) ASSERT_TRUE(same(got[k].setup, want[k])) << "triangle " << t;
        ASSERT_EQ(got_stats.triangles_invalid, want_stats.triangles_invalid);
        ASSERT_EQ(got_stats.triangles_culled, want_stats.triangles_culled);
        ASSERT_EQ(got_stats.triangles_clipped, want_stats.triangles_clipped);
        ASSERT_EQ(got_stats.triangles_rasterized, want_stats.triangles_rasterized);
        clipped += int(want_stats.triangles_clipped);
        invalid += int(want_stats.triangles_invalid);
        drawn += m > 0;
    }
    // The cases the loop was meant to reach.
    EXPECT_GT(clipped, 1000);
    EXPECT_GT(invalid, 50);
    EXPECT_GT(drawn, 1000);
}

}  // namespace
}  // namespace tessera::detail
