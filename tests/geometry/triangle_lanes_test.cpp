// cull_and_bound (kernel/triangle_lanes.h) at every lane width the build has, against
// setup_triangle, the 64-bit scalar setup every pipeline uses otherwise: the same facing,
// culling, degenerate and empty decisions (a small box's centres missed among them), the same
// area and box, for every triangle whose corner differences are under the 32-bit bound;
// triangles beyond it are reported as not exact.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "geometry/triangle_setup.h"
#include "simd/lane_check.h"
#include "tessera/kernel/triangle_lanes.h"

namespace tessera::detail {
namespace {

using simd::test::WidthName;
using simd::test::Widths;

struct Corners {
    int32_t x[3], y[3];
};

// Corners spread by about `spread` fixed-point units around a point near a small target, with
// exact ties (collinear, repeated corners, edges on pixel centres) frequent.
std::vector<Corners> make_triangles(uint32_t seed, int width, int height) {
    std::mt19937 rng(seed);
    const int32_t spreads[] = {
        0, 3, 200, 2000, kLaneExtentLimit - 1, kLaneExtentLimit, kLaneExtentLimit + 1, 1 << 20};
    std::vector<Corners> out;
    for (int i = 0; i < 20000; ++i) {
        const int32_t spread = spreads[rng() % 8];
        const int32_t cx = int32_t(rng() % uint32_t(width * 256 + 1024)) - 512;
        const int32_t cy = int32_t(rng() % uint32_t(height * 256 + 1024)) - 512;
        Corners c;
        for (int k = 0; k < 3; ++k) {
            const int32_t dx = spread == 0 ? 0 : int32_t(rng() % uint32_t(2 * spread + 1)) - spread;
            const int32_t dy = spread == 0 ? 0 : int32_t(rng() % uint32_t(2 * spread + 1)) - spread;
            c.x[k] = cx + dx, c.y[k] = cy + dy;
            // Snap some corners to pixel centres and to whole pixels.
            if (rng() % 4 == 0) c.x[k] = (c.x[k] & ~255) | 128;
            if (rng() % 4 == 0) c.y[k] = c.y[k] & ~255;
        }
        if (rng() % 8 == 0) {  // collinear: the third corner on the line through the first two
            c.x[2] = 2 * c.x[1] - c.x[0], c.y[2] = 2 * c.y[1] - c.y[0];
        }
        if (rng() % 16 == 0) c.x[1] = c.x[0], c.y[1] = c.y[0];
        out.push_back(c);
    }
    // The bound itself, in each of the four differences the area uses.
    const int32_t l = kLaneExtentLimit;
    for (int32_t d : {l - 1, l, -(l - 1), -l}) {
        out.push_back({{1000, 0, 0}, {0, 0, 1000}});
        out.push_back({{d, 0, 300}, {0, 0, 700}});
        out.push_back({{0, 0, 300}, {d, 0, 700}});
        out.push_back({{300, 0, d}, {700, 0, 0}});
        out.push_back({{300, 0, 0}, {700, 0, d}});
    }
    // The extremes snapping can produce, far outside the target.
    out.push_back({{1 << 24, (1 << 24) - 100, 1 << 24}, {-(1 << 24), -(1 << 24), 500 - (1 << 24)}});
    return out;
}

template <class W>
class TriangleLanesTest : public ::testing::Test {};
TYPED_TEST_SUITE(TriangleLanesTest, Widths, WidthName);

TYPED_TEST(TriangleLanesTest, DecidesAsSetupTriangleDoesWhereExact) {
    constexpr int N = TypeParam::value;
    const int sizes[][2] = {{1, 1}, {7, 5}, {37, 64}};
    int exact_seen = 0, kept_seen = 0, inexact_seen = 0, between_centres_seen = 0;
    for (const auto& size : sizes) {
        const int width = size[0], height = size[1];
        const std::vector<Corners> triangles =
            make_triangles(uint32_t(width * 7 + N), width, height);
        for (CullMode cull : {CullMode::none, CullMode::back, CullMode::front}) {
            for (size_t first = 0; first < triangles.size(); first += N) {
                alignas(64) int32_t x[3][N] = {}, y[3][N] = {};
                const size_t count = std::min(triangles.size() - first, size_t(N));
                for (size_t l = 0; l < count; ++l)
                    for (int k = 0; k < 3; ++k)
                        x[k][l] = triangles[first + l].x[k], y[k][l] = triangles[first + l].y[k];
                Int<N> cx[3], cy[3];
                for (int k = 0; k < 3; ++k) cx[k] = Int<N>::load(x[k]), cy[k] = Int<N>::load(y[k]);
                const TriangleLanes<N> t = cull_and_bound<N>(cx, cy, cull, width, height);
                alignas(64) int32_t area[N], min_x[N], min_y[N], max_x[N], max_y[N];
                t.area.store(area);
                t.min_x.store(min_x), t.min_y.store(min_y);
                t.max_x.store(max_x), t.max_y.store(max_y);
                for (size_t l = 0; l < count; ++l) {
                    const Corners& c = triangles[first + l];
                    bool small = true;
                    for (int k : {0, 2}) {
                        for (int64_t d : {int64_t(c.x[k]) - c.x[1], int64_t(c.y[k]) - c.y[1]})
                            small = small && d < kLaneExtentLimit && d > -kLaneExtentLimit;
                    }
                    const bool exact = (t.exact.bits() >> l) & 1u;
                    const bool kept = (t.kept.bits() >> l) & 1u;
                    ASSERT_EQ(exact, small) << "triangle " << first + l;
                    if (!exact) {
                        EXPECT_FALSE(kept);
                        ++inexact_seen;
                        continue;
                    }
                    ++exact_seen;
                    WindowVertex v[3];
                    for (int k = 0; k < 3; ++k) v[k] = {c.x[k], c.y[k], 0.5f, 1.0f};
                    TriangleSetup s;
                    const SetupResult r = setup_triangle(v[0], v[1], v[2], cull, width, height, s);
                    ASSERT_EQ(kept, r == SetupResult::ok) << "triangle " << first + l;
                    const int64_t expected_area = (int64_t(c.y[2]) - c.y[1]) * (c.x[0] - c.x[1]) -
                                                  (int64_t(c.x[2]) - c.x[1]) * (c.y[0] - c.y[1]);
                    EXPECT_EQ(area[l], expected_area);
                    // A small box whose centres the triangle misses (is_small_box).
                    between_centres_seen +=
                        r == SetupResult::empty && s.min_x <= s.max_x && s.min_y <= s.max_y;
                    if (!kept) continue;
                    ++kept_seen;
                    EXPECT_EQ(area[l], s.front_facing ? s.area : -s.area);
                    EXPECT_EQ(min_x[l], s.min_x);
                    EXPECT_EQ(min_y[l], s.min_y);
                    EXPECT_EQ(max_x[l], s.max_x);
                    EXPECT_EQ(max_y[l], s.max_y);
                }
            }
        }
    }
    // The cases are not all of one kind.
    EXPECT_GT(kept_seen, 1000);
    EXPECT_GT(exact_seen - kept_seen, 1000);
    EXPECT_GT(inexact_seen, 1000);
    EXPECT_GT(between_centres_seen, 100);
}

}  // namespace
}  // namespace tessera::detail
