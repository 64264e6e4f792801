// Triangle setup (src/geometry/triangle_setup.cpp): the viewport transform and snapping, facing and
// culling, the edge functions and the bounding box, each checked against its definition in
// triangle_setup.h; coverage against the geometric fill rule of tests/reference/support.h.
#include "geometry/triangle_setup.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "reference/support.h"

namespace tessera::detail {
namespace {

// The contract of to_window, in long double: (x/w * 0.5 + 0.5) * width in 1/256 pixel, ties to
// even.
int32_t expected_fixed(long double ndc, int size, bool flip) {
    const long double v = (flip ? 0.5L - ndc * 0.5L : ndc * 0.5L + 0.5L) * size * 256.0L;
    const long double down = std::floor(v);
    const long double frac = v - down;
    long double r = frac > 0.5L   ? down + 1
                    : frac < 0.5L ? down
                                  : (std::fmod(down, 2.0L) == 0 ? down : down + 1);
    return int32_t(r);
}

TEST(TriangleSetup, WindowTransformSnapsToTheNearestSubPixel) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> ndc(-1.5f, 1.5f), w(0.01f, 100.0f);
    for (int trial = 0; trial < 10000; ++trial) {
        const int width = 1 + int(rng() % 3000), height = 1 + int(rng() % 2000);
        const float wi = w(rng);
        const vec4 clip(ndc(rng) * wi, ndc(rng) * wi, ndc(rng) * wi, wi);
        const WindowVertex v = to_window(clip, width, height);
        EXPECT_EQ(v.x, expected_fixed((long double)clip.x / clip.w, width, false));
        EXPECT_EQ(v.y, expected_fixed((long double)clip.y / clip.w, height, true));
        EXPECT_NEAR(v.z, double(clip.z) / clip.w * 0.5 + 0.5, 1e-6);
        EXPECT_FLOAT_EQ(v.q, 1.0f / clip.w);
    }
    // NDC (0, 0) is the centre of the target; +y is the top row.
    const WindowVertex centre = to_window(vec4(0, 0, 0, 1), 100, 50);
    EXPECT_EQ(centre.x, 50 * 256);
    EXPECT_EQ(centre.y, 25 * 256);
    EXPECT_EQ(to_window(vec4(0, 1, 0, 1), 100, 50).y, 0);
    // An exact tie rounds to even: NDC x = 1/1024 on a 1-pixel target is 128.125 units.
    EXPECT_EQ(to_window(vec4(1.0f / 1024.0f, 0, 0, 1), 1, 1).x, 128);
    // Non-finite input is clamped to a defined value, never undefined behaviour.
    const WindowVertex bad = to_window(vec4(NAN, INFINITY, 0, 1), 10, 10);
    EXPECT_LE(std::abs(int64_t(bad.x)), int64_t(1) << 24);
    EXPECT_LE(std::abs(int64_t(bad.y)), int64_t(1) << 24);
}

WindowVertex at(int32_t x, int32_t y) { return {x, y, 0.5f, 1.0f}; }

TEST(TriangleSetup, FacingCullingAndDegenerateTriangles) {
    TriangleSetup s;
    // Counter-clockwise in the picture (y grows downward): right, then up.
    const WindowVertex a = at(0, 2560), b = at(2560, 2560), c = at(0, 0);
    ASSERT_EQ(setup_triangle(a, b, c, CullMode::none, 10, 10, s), SetupResult::ok);
    EXPECT_TRUE(s.front_facing);
    EXPECT_EQ(s.area, 2560ll * 2560ll);
    EXPECT_EQ(setup_triangle(a, b, c, CullMode::front, 10, 10, s), SetupResult::culled);
    ASSERT_EQ(setup_triangle(a, c, b, CullMode::none, 10, 10, s), SetupResult::ok);
    EXPECT_FALSE(s.front_facing);
    EXPECT_EQ(s.area, 2560ll * 2560ll);  // always positive
    EXPECT_EQ(s.order[0], 0);
    EXPECT_EQ(s.order[1], 2);  // reordered so the area is positive
    EXPECT_EQ(setup_triangle(a, c, b, CullMode::back, 10, 10, s), SetupResult::culled);
    // Collinear after snapping, and entirely off the target.
    EXPECT_EQ(setup_triangle(at(0, 0), at(256, 256), at(512, 512), CullMode::none, 10, 10, s),
              SetupResult::degenerate);
    EXPECT_EQ(setup_triangle(at(-2560, 0), at(-256, 0), at(-256, 2560), CullMode::none, 10, 10, s),
              SetupResult::empty);
    // Between two pixel centres: no centre in the box.
    EXPECT_EQ(setup_triangle(at(130, 0), at(250, 0), at(130, 2560), CullMode::none, 10, 10, s),
              SetupResult::empty);
}

// Edge i is zero on the two vertices it joins and `area` on the opposite one, for random
// triangles; the box holds exactly the pixel centres within the vertices' extent.
TEST(TriangleSetup, EdgeFunctionsAndBoundingBox) {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int32_t> coord(-40 * 256, 90 * 256);
    const int width = 64, height = 48;
    int ok = 0;
    for (int trial = 0; trial < 5000; ++trial) {
        const WindowVertex in[3] = {at(coord(rng), coord(rng)), at(coord(rng), coord(rng)),
                                    at(coord(rng), coord(rng))};
        TriangleSetup s;
        const SetupResult r = setup_triangle(in[0], in[1], in[2], CullMode::none, width, height, s);
        if (r != SetupResult::ok) continue;
        ++ok;
        for (int i = 0; i < 3; ++i) {
            EXPECT_EQ(s.v[i].x, in[s.order[i]].x);
            EXPECT_EQ(s.v[i].y, in[s.order[i]].y);
            EXPECT_EQ(s.edge[i].at(s.v[i].x, s.v[i].y), s.area);
            for (int j = 1; j < 3; ++j) {
                const WindowVertex& o = s.v[(i + j) % 3];
                EXPECT_EQ(s.edge[i].at(o.x, o.y), 0);
            }
        }
        const int64_t x0 = std::min({in[0].x, in[1].x, in[2].x}),
                      x1 = std::max({in[0].x, in[1].x, in[2].x});
        const int64_t y0 = std::min({in[0].y, in[1].y, in[2].y}),
                      y1 = std::max({in[0].y, in[1].y, in[2].y});
        for (int px = -1; px <= width; ++px) {
            const int64_t cx = int64_t(px) * 256 + 128;
            const bool in_box = px >= 0 && px < width && cx >= x0 && cx <= x1;
            EXPECT_EQ(in_box, px >= s.min_x && px <= s.max_x) << px;
        }
        for (int py = -1; py <= height; ++py) {
            const int64_t cy = int64_t(py) * 256 + 128;
            const bool in_box = py >= 0 && py < height && cy >= y0 && cy <= y1;
            EXPECT_EQ(in_box, py >= s.min_y && py <= s.max_y) << py;
        }
    }
    EXPECT_GT(ok, 1000);
}

// Coverage from the edge functions is the geometric fill rule, for triangles whose vertices and
// edges land on pixel centres often (coordinates on a coarse grid), where the top-left rule
// decides.
TEST(TriangleSetup, EdgeFunctionsCoverWhatTheFillRuleCovers) {
    std::mt19937 rng(5);
    std::uniform_int_distribution<int32_t> coord(0, 24);
    const int size = 12;
    for (int trial = 0; trial < 3000; ++trial) {
        test::Fixed2 p[3];
        WindowVertex in[3];
        for (int i = 0; i < 3; ++i) {
            p[i] = {int64_t(coord(rng)) * 128, int64_t(coord(rng)) * 128};
            in[i] = at(int32_t(p[i].x), int32_t(p[i].y));
        }
        TriangleSetup s;
        const SetupResult r = setup_triangle(in[0], in[1], in[2], CullMode::none, size, size, s);
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const int64_t cx = int64_t(x) * 256 + 128, cy = int64_t(y) * 256 + 128;
                const bool covered = r == SetupResult::ok && x >= s.min_x && x <= s.max_x &&
                                     y >= s.min_y && y <= s.max_y && s.edge[0].covers(cx, cy) &&
                                     s.edge[1].covers(cx, cy) && s.edge[2].covers(cx, cy);
                ASSERT_EQ(covered, test::oracle_covers(p[0], p[1], p[2], x, y))
                    << "trial " << trial << " pixel " << x << "," << y;
            }
    }
}

}  // namespace
}  // namespace tessera::detail
