// Triangle setup N triangles at a time: the vertex stage gathers the triangles whose corners are
// all inside the clip volume (PendingTriangles) and decides facing, culling and the pixel
// bounding box for a lane-width of them at once (cull_and_bound), so that a culled triangle
// costs a few lane operations and only the survivors go on to their edge functions and plane
// equations, one at a time, in the order they were drawn.
#pragma once

#include <bit>
#include <cstdint>

#include "tessera/draw.h"
#include "tessera/kernel/primitive_setup.h"
#include "tessera/kernel/stage_io.h"
#include "tessera/kernel/triangle_edges.h"
#include "tessera/simd/lanes.h"

namespace tessera::detail {

// Compiled once per lane width (lanes.h): each width's kernels are distinct functions.
inline namespace TESSERA_KERNEL_NAMESPACE {

// What setup_triangle decides about each lane's triangle before it builds edge functions.
template <int N>
struct TriangleLanes {
    // The lane's triangle is small enough for 32-bit lanes (below): its other fields are exactly
    // setup_triangle's. A lane that is not exact is left to setup_triangle.
    Mask<N> exact;
    Mask<N> kept;  // exact, and setup_triangle returns ok: not culled, degenerate or empty
    Int<N> area;   // twice the signed area (> 0: front facing)
    Int<N> min_x, min_y, max_x, max_y;  // setup_triangle's box, when kept
};

// Corner differences below this (128 pixels) keep the area in a 32-bit lane: both of its
// products are then at most 2^30 in magnitude and their difference below 2^31.
inline constexpr int32_t kLaneExtentLimit = 1 << 15;

// Whether each lane's triangle covers the centre of a pixel of its box, for small boxes
// (is_small_box): setup_triangle's covers_a_centre (src/geometry/triangle_setup.cpp) in lanes.
// Exact in 32-bit lanes for the exact ones (TriangleLanes::exact): corner differences, and the
// offsets of the box's centres from the corners, are below 2^15 in magnitude, so every edge
// value at a centre of the box fits, and stepping to it by wrapping additions arrives there.
template <int N>
Mask<N> covers_a_centre(const Int<N> (&x)[3], const Int<N> (&y)[3], const TriangleLanes<N>& t) {
    using I = Int<N>;
    const Mask<N> front = t.area > I(0);
    const I first_x = (t.min_x << kSubPixelBits) + I(kPixelCentre);
    const I first_y = (t.min_y << kSubPixelBits) + I(kPixelCentre);
    // Edge i runs from corner i+1 to corner i+2 of a front-facing triangle, the other way round
    // of a back-facing one (orient_triangle), with the top-left rule's bias (edge_through):
    // its value at the first centre, and its steps to the next column and row.
    I at_row[3], column_step[3], row_step[3];
    for (int i = 0; i < 3; ++i) {
        const int from = (i + 1) % 3, to = (i + 2) % 3;
        const I dx = select(front, x[to] - x[from], x[from] - x[to]);
        const I dy = select(front, y[to] - y[from], y[from] - y[to]);
        const Mask<N> top_left = (dy > I(0)) | ((dy == I(0)) & (dx < I(0)));
        at_row[i] =
            dy * (first_x - x[from]) - dx * (first_y - y[from]) + select(top_left, I(0), I(-1));
        column_step[i] = dy << kSubPixelBits;
        row_step[i] = I(0) - (dx << kSubPixelBits);
    }
    const I last_column = t.max_x - t.min_x, last_row = t.max_y - t.min_y;
    Mask<N> covered(false);
    for (int row = 0; row < kSmallBoxPixels; ++row) {
        I at[3] = {at_row[0], at_row[1], at_row[2]};
        for (int column = 0; column < kSmallBoxPixels; ++column) {
            const I outside = at[0] | at[1] | at[2];  // sign bit set where an edge leaves it out
            covered =
                covered | ((outside >= I(0)) & (last_column >= I(column)) & (last_row >= I(row)));
            for (int i = 0; i < 3; ++i) at[i] = at[i] + column_step[i];
        }
        for (int i = 0; i < 3; ++i) at_row[i] = at_row[i] + row_step[i];
    }
    return covered;
}

// setup_triangle's decisions, a lane per triangle, from corners (x[i], y[i]) in fixed point as
// to_window makes them (within +-2^24, so that corner differences never wrap).
template <int N>
TriangleLanes<N> cull_and_bound(const Int<N> (&x)[3], const Int<N> (&y)[3], CullMode cull,
                                const PixelRect& drawable, int sample_reach = 0) {
    using I = Int<N>;
    TriangleLanes<N> t;
    // The area as setup_triangle computes it: edge b->c evaluated at a.
    const I abx = x[0] - x[1], aby = y[0] - y[1], cbx = x[2] - x[1], cby = y[2] - y[1];
    const I largest = max(max(abx, aby), max(cbx, cby));
    const I smallest = min(min(abx, aby), min(cbx, cby));
    t.exact = (largest < I(kLaneExtentLimit)) & (smallest > I(-kLaneExtentLimit));
    t.area = cby * abx - cbx * aby;

    Mask<N> drawn = t.area != I(0);
    if (cull == CullMode::back) drawn = drawn & (t.area > I(0));
    if (cull == CullMode::front) drawn = drawn & (t.area < I(0));

    // First pixel whose centre is at or after the smallest coordinate (less the sample reach),
    // last at or before the largest (plus the reach), clamped to the drawable pixels.
    const I to_first(kSubPixelScale - 1 - kPixelCentre - sample_reach);
    const I to_last(kPixelCentre - sample_reach);
    t.min_x = max((min(min(x[0], x[1]), x[2]) + to_first) >> kSubPixelBits, I(drawable.min_x));
    t.min_y = max((min(min(y[0], y[1]), y[2]) + to_first) >> kSubPixelBits, I(drawable.min_y));
    t.max_x = min((max(max(x[0], x[1]), x[2]) - to_last) >> kSubPixelBits, I(drawable.max_x));
    t.max_y = min((max(max(y[0], y[1]), y[2]) - to_last) >> kSubPixelBits, I(drawable.max_y));
    t.kept = t.exact & drawn & (t.min_x <= t.max_x) & (t.min_y <= t.max_y);
    if (sample_reach == 0) {  // is_small_box
        const I last(kSmallBoxPixels - 1);
        const Mask<N> small = t.kept & (t.max_x - t.min_x <= last) & (t.max_y - t.min_y <= last);
        if (any(small)) t.kept = t.kept & (~small | covers_a_centre<N>(x, y, t));
    }
    return t;
}

// On a whole width x height target.
template <int N>
TriangleLanes<N> cull_and_bound(const Int<N> (&x)[3], const Int<N> (&y)[3], CullMode cull,
                                int width, int height) {
    return cull_and_bound<N>(x, y, cull, PixelRect{0, 0, width - 1, height - 1});
}

// Up to N triangles of the vertex stage, each inside the clip volume, waiting for setup in
// lanes. They are named by their corners' vertex cache slots, so the vertex stage sets them up
// before a cache miss takes any of those slots (holds).
template <int N>
struct PendingTriangles {
    int count = 0;
    alignas(64) int32_t x[3][N] = {}, y[3][N] = {};  // corner i of triangle l at [i][l]
    uint32_t slot[N][3];
    uint64_t slots_held[kVertexCacheSize / 64] = {};

    bool holds(uint32_t s) const { return (slots_held[s / 64] >> (s % 64)) & 1u; }
    bool full() const { return count == N; }

    // Always inlined: once per triangle, and GCC leaves it out of line otherwise.
    __attribute__((always_inline)) void add(const uint32_t (&corner_slot)[3],
                                            const VertexClass* const (&corner_class)[3]) {
        for (int i = 0; i < 3; ++i) {
            x[i][count] = corner_class[i]->window.x;
            y[i][count] = corner_class[i]->window.y;
            slot[count][i] = corner_slot[i];
            slots_held[corner_slot[i] / 64] |= uint64_t(1) << (corner_slot[i] % 64);
        }
        ++count;
    }
    void clear() {
        count = 0;
        for (uint64_t& word : slots_held) word = 0;
    }

    // Calls set_up_one(l, setup) for each pending triangle l to rasterize, in order, and counts
    // all of them in `stats` as setup_inside_triangle would; then empties the list.
    template <class SetUp>
    void set_up(const VertexClass* cache_class, CullMode cull, const TargetShape& target,
                DrawStats& stats, SetUp&& set_up_one) {
        if (count == 0) return;
        Int<N> cx[3], cy[3];
        for (int i = 0; i < 3; ++i) cx[i] = Int<N>::load(x[i]), cy[i] = Int<N>::load(y[i]);
        const TriangleLanes<N> t =
            cull_and_bound<N>(cx, cy, cull, target.drawable, target.sample_reach);
        alignas(64) int32_t area[N], min_x[N], min_y[N], max_x[N], max_y[N];
        t.area.store(area);
        t.min_x.store(min_x), t.min_y.store(min_y), t.max_x.store(max_x), t.max_y.store(max_y);

        const uint32_t used = (1u << count) - 1u;  // count <= 16
        const uint32_t exact = t.exact.bits() & used, kept = t.kept.bits() & used;
        stats.triangles_culled += uint64_t(std::popcount(exact & ~kept));
        stats.triangles_rasterized += uint64_t(std::popcount(kept));
        for (uint32_t todo = kept | (used & ~exact); todo != 0; todo &= todo - 1) {
            const int l = std::countr_zero(todo);
            const VertexClass* const corner_class[3] = {
                &cache_class[slot[l][0]], &cache_class[slot[l][1]], &cache_class[slot[l][2]]};
            TriangleSetup setup;
            if ((exact >> l) & 1u) {
                finish_inside_triangle(corner_class, area[l], min_x[l], min_y[l], max_x[l],
                                       max_y[l], target, setup);
            } else if (!setup_inside_triangle(corner_class, cull, target, stats, setup)) {
                continue;
            }
            set_up_one(l, setup);
        }
        clear();
    }
};

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
