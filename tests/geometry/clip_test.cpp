// Clipping in homogeneous clip space (src/geometry/clip.cpp), checked against what the planes mean:
// outcodes from the plane inequalities, polygons whose vertices lie inside every plane and on
// the original triangle's edges, varyings interpolated with the positions' parameter, and the
// triangle's winding kept. Expectations are computed here in double, not by the clipper.
#include "geometry/clip.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

namespace tessera::detail {
namespace {

constexpr int kWidth = 640, kHeight = 480;

ClipVertex vertex(float x, float y, float z, float w, float varying = 0.0f) {
    ClipVertex v{};
    v.position = vec4(x, y, z, w);
    v.varyings[0] = varying;
    v.varyings[1] = 2.0f * varying + 1.0f;
    return v;
}

// The six plane distances the header defines: -x, +x, -y, +y, near, far (inside when >= 0).
std::array<double, 6> distances(const vec4& p, const ClipSpace& s) {
    const double x = p.x, y = p.y, z = p.z, w = p.w;
    return {
        s.guard_x * w + x, s.guard_x * w - x, s.guard_y * w + y, s.guard_y * w - y, w + z, w - z};
}

// Twice the signed area of the polygon's projection to NDC x, y.
double ndc_area(const ClipVertex* v, int n) {
    double area = 0.0;
    for (int i = 0; i < n; ++i) {
        const vec4& a = v[i].position;
        const vec4& b = v[(i + 1) % n].position;
        area += double(a.x) / a.w * (double(b.y) / b.w) - double(b.x) / b.w * (double(a.y) / a.w);
    }
    return area;
}

// A clipped vertex lies on one of the triangle's edges: p = a + t (b - a) for some t in [0, 1]
// (within float rounding), and its varyings are those of the same t.
bool on_an_edge(const ClipVertex& p, const ClipVertex* tri, int varying_count) {
    for (int e = 0; e < 3; ++e) {
        const ClipVertex& a = tri[e];
        const ClipVertex& b = tri[(e + 1) % 3];
        // t from the coordinate that changes most along the edge.
        double best = 0.0, t = 0.0;
        for (int k = 0; k < 4; ++k) {
            const double d = double(b.position[k]) - a.position[k];
            if (std::fabs(d) > best) {
                best = std::fabs(d);
                t = (double(p.position[k]) - a.position[k]) / d;
            }
        }
        if (best == 0.0 || t < -1e-5 || t > 1.0 + 1e-5) continue;
        bool all = true;
        for (int k = 0; k < 4 && all; ++k) {
            const double expected = a.position[k] + t * (double(b.position[k]) - a.position[k]);
            all = std::fabs(expected - p.position[k]) <= 1e-4 * (1.0 + std::fabs(expected));
        }
        for (int j = 0; j < varying_count && all; ++j) {
            const double expected = a.varyings[j] + t * (double(b.varyings[j]) - a.varyings[j]);
            all = std::fabs(expected - p.varyings[j]) <= 1e-4 * (1.0 + std::fabs(expected));
        }
        if (all) return true;
    }
    return false;
}

TEST(Clip, OutcodesFollowThePlaneInequalities) {
    const ClipSpace s = ClipSpace::for_target(kWidth, kHeight);
    EXPECT_FLOAT_EQ(s.guard_x, 1.0f + 2.0f * 8192.0f / kWidth);
    EXPECT_FLOAT_EQ(s.guard_y, 1.0f + 2.0f * 8192.0f / kHeight);
    EXPECT_EQ(outcode(vec4(0, 0, 0, 1), s), 0u);
    EXPECT_EQ(outcode(vec4(-s.guard_x * 2.0f, 0, 0, 1), s), 1u << 0);
    EXPECT_EQ(outcode(vec4(s.guard_x * 2.0f, 0, 0, 1), s), 1u << 1);
    EXPECT_EQ(outcode(vec4(0, -s.guard_y * 2.0f, 0, 1), s), 1u << 2);
    EXPECT_EQ(outcode(vec4(0, s.guard_y * 2.0f, 0, 1), s), 1u << 3);
    EXPECT_EQ(outcode(vec4(0, 0, -2, 1), s), 1u << 4);
    EXPECT_EQ(outcode(vec4(0, 0, 2, 1), s), 1u << 5);
    // On a plane is inside; NaN is outside every plane.
    EXPECT_EQ(outcode(vec4(0, 0, -1, 1), s), 0u);
    EXPECT_EQ(outcode(vec4(0, 0, 1, 1), s), 0u);
    EXPECT_EQ(outcode(vec4(NAN, 0, 0, 1), s) & 3u, 3u);
    // Behind the eye (w < 0) a point is outside near or far whatever its z.
    EXPECT_NE(outcode(vec4(0, 0, 0, -1), s) & (3u << 4), 0u);
}

// Depth clamp: only the four side planes clip. A point behind the eye (w < 0) is still outside
// one of them, as x >= -g w and x <= g w together need w >= 0.
TEST(Clip, WithoutNearAndFarOnlyTheSidePlanesClip) {
    const ClipSpace s = ClipSpace::for_target(kWidth, kHeight, ClipSpace::kSidePlanes);
    EXPECT_EQ(outcode(vec4(0, 0, -2, 1), s), 0u);
    EXPECT_EQ(outcode(vec4(0, 0, 1e30f, 1), s), 0u);
    EXPECT_EQ(outcode(vec4(s.guard_x * 2.0f, 0, 5, 1), s), 1u << 1);
    EXPECT_NE(outcode(vec4(0.5f, 0.5f, 0, -1), s) & 3u, 0u);
    EXPECT_NE(outcode(vec4(-0.5f, -0.5f, 0, -1), s) & 3u, 0u);
    // Cut only by the side plane it crosses, never at z = -w.
    const ClipVertex a{vec4(0, 0, -5, 1), {}}, b{vec4(s.guard_x * 3.0f, 0, -5, 1), {}},
        c{vec4(0, 1, 5, 1), {}};
    std::array<ClipVertex, kMaxClippedVertices> out;
    int count = 0;
    ASSERT_EQ(clip_triangle(a, b, c, 0, s, out, count), ClipResult::clipped);
    EXPECT_EQ(count, 4);
    bool beyond_near = false;
    for (int i = 0; i < count; ++i) {
        EXPECT_LE(out[i].position.x, s.guard_x * out[i].position.w * 1.000001f);
        beyond_near |= out[i].position.z < -out[i].position.w;
    }
    EXPECT_TRUE(beyond_near);
}

TEST(Clip, InsideAndOutsideNeedNoPolygon) {
    const ClipSpace s = ClipSpace::for_target(kWidth, kHeight);
    std::array<ClipVertex, kMaxClippedVertices> out{};
    int n = -1;
    // Beyond the viewport but within the guard band: drawn unchanged, not cut.
    EXPECT_EQ(
        clip_triangle(vertex(-3, -1, 0, 1), vertex(3, -1, 0, 1), vertex(0, 4, 0, 1), 2, s, out, n),
        ClipResult::inside);
    // Entirely beyond the far plane, or entirely behind the eye.
    EXPECT_EQ(
        clip_triangle(vertex(0, 0, 2, 1), vertex(1, 0, 3, 1), vertex(0, 1, 5, 1), 2, s, out, n),
        ClipResult::outside);
    EXPECT_EQ(
        clip_triangle(vertex(0, 0, 0, -1), vertex(1, 0, 0, -1), vertex(0, 1, 0, -2), 2, s, out, n),
        ClipResult::outside);
}

// One vertex on the eye's side of the near plane makes a quadrilateral, two make a triangle, one
// beyond each of near and far a pentagon; every vertex of the result is inside all planes and on
// the input's edges, the winding is kept.
TEST(Clip, NearPlaneCutsIntoAPolygonOnTheEdges) {
    const ClipSpace s = ClipSpace::for_target(kWidth, kHeight);
    struct Case {
        std::array<ClipVertex, 3> tri;
        int vertices;
    };
    const Case cases[] = {
        {{vertex(-0.5f, -0.5f, -2.0f, 1.0f, 0.0f), vertex(0.5f, -0.5f, 0.0f, 1.0f, 1.0f),
          vertex(0.0f, 0.5f, 0.5f, 1.0f, 2.0f)},
         4},
        {{vertex(-0.5f, -0.5f, -2.0f, 1.0f, 0.0f), vertex(0.5f, -0.5f, -3.0f, 1.0f, 1.0f),
          vertex(0.0f, 0.5f, 0.5f, 1.0f, 2.0f)},
         3},
        // Clockwise, crossing near and far at once.
        {{vertex(-0.5f, -0.5f, -2.0f, 1.0f, 5.0f), vertex(0.0f, 0.5f, 0.0f, 1.0f, -1.0f),
          vertex(0.5f, -0.5f, 2.0f, 1.0f, 3.0f)},
         5},
    };
    for (const Case& c : cases) {
        std::array<ClipVertex, kMaxClippedVertices> out{};
        int n = 0;
        ASSERT_EQ(clip_triangle(c.tri[0], c.tri[1], c.tri[2], 2, s, out, n), ClipResult::clipped);
        ASSERT_EQ(n, c.vertices);
        for (int i = 0; i < n; ++i) {
            for (double d : distances(out[i].position, s)) EXPECT_GE(d, -1e-5);
            EXPECT_TRUE(on_an_edge(out[i], c.tri.data(), 2)) << "vertex " << i;
        }
        const double before = ndc_area(c.tri.data(), 3), after = ndc_area(out.data(), n);
        EXPECT_GT(before * after, 0.0) << "the winding changed";
    }
}

// Random triangles straddling the near plane and the guard band: the same promises, plus the
// polygon covers exactly the part of the triangle inside (its NDC area is that of an
// independent clip of the triangle in double against the near plane only, where the guard
// band is not reached).
TEST(Clip, RandomTrianglesAcrossTheNearPlane) {
    const ClipSpace s = ClipSpace::for_target(kWidth, kHeight);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> xy(-1.0f, 1.0f), z(-3.0f, 1.0f), w(0.5f, 2.0f);
    int clipped = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        std::array<ClipVertex, 3> tri;
        for (int i = 0; i < 3; ++i) {
            const float wi = w(rng);
            tri[size_t(i)] = vertex(xy(rng) * wi, xy(rng) * wi, z(rng) * wi, wi, float(i));
        }
        std::array<ClipVertex, kMaxClippedVertices> out{};
        int n = 0;
        const ClipResult r = clip_triangle(tri[0], tri[1], tri[2], 2, s, out, n);
        // Independent: Sutherland-Hodgman in double against z >= -w.
        std::vector<std::array<double, 4>> poly;
        for (int i = 0; i < 3; ++i) {
            const vec4& a = tri[size_t(i)].position;
            const vec4& b = tri[size_t((i + 1) % 3)].position;
            const double da = double(a.w) + a.z, db = double(b.w) + b.z;
            if (da >= 0) poly.push_back({a.x, a.y, a.z, a.w});
            if ((da >= 0) != (db >= 0)) {
                const double t = da / (da - db);
                poly.push_back({a.x + t * (double(b.x) - a.x), a.y + t * (double(b.y) - a.y),
                                a.z + t * (double(b.z) - a.z), a.w + t * (double(b.w) - a.w)});
            }
        }
        double expected_area = 0.0;
        for (size_t i = 0; i < poly.size(); ++i) {
            const auto& a = poly[i];
            const auto& b = poly[(i + 1) % poly.size()];
            expected_area += a[0] / a[3] * (b[1] / b[3]) - b[0] / b[3] * (a[1] / a[3]);
        }
        if (r == ClipResult::inside) {
            EXPECT_EQ(poly.size(), 3u);
            continue;
        }
        if (r == ClipResult::outside) {
            EXPECT_NEAR(expected_area, 0.0, 1e-4);
            continue;
        }
        ++clipped;
        double area = 0.0;
        for (int i = 0; i < n; ++i) {
            for (double d : distances(out[size_t(i)].position, s)) EXPECT_GE(d, -1e-5);
            EXPECT_TRUE(on_an_edge(out[size_t(i)], tri.data(), 2));
        }
        area = ndc_area(out.data(), n);
        EXPECT_NEAR(area, expected_area, 1e-3 * (1.0 + std::fabs(expected_area))) << trial;
    }
    EXPECT_GT(clipped, 500);
}

}  // namespace
}  // namespace tessera::detail
