// A triangle's edge functions and orientation from its snapped corners: the part of setup that
// every triangle to rasterize goes through. Inline, so that the vertex stage's kernels set up
// the triangles they keep without a call per triangle (a million small triangles make that
// call, and reading back its stores, a few percent of the frame); integer arithmetic only, so
// every ISA's copy gives the same bits.
#pragma once

#include <cstdint>

#include "tessera/kernel/primitive_setup.h"
#include "tessera/simd/lanes.h"

namespace tessera::detail {

// Polygon offset (PolygonOffset, draw.h) added to the face's vertex depths, when it is not zero:
// the depth planes of every pipeline are made from them, so every fragment of the face moves by
// the same amount (src/geometry/primitive_setup.cpp).
void apply_polygon_offset(const PolygonOffset& offset, TriangleSetup& t);

// Compiled once per lane width (lanes.h): each ISA's copy is a distinct function.
inline namespace TESSERA_KERNEL_NAMESPACE {

// The edge function of the edge from `from` to `to`, with the top-left rule's bias.
[[gnu::always_inline]] inline EdgeFunction edge_through(const WindowVertex& from,
                                                        const WindowVertex& to) {
    const int64_t dx = int64_t(to.x) - from.x, dy = int64_t(to.y) - from.y;
    EdgeFunction e;
    e.a = dy;
    e.b = -dx;
    e.c = dx * from.y - dy * from.x;
    // With positive area and y growing downward, the interior lies to the left of the
    // direction of travel: left edges run downward, top edges run toward -x.
    const bool top_left = dy > 0 || (dy == 0 && dx < 0);
    e.bias = top_left ? 0 : -1;
    return e;
}

// The part of setup_triangle after facing and culling, for a triangle of nonzero signed area
// (edge b->c at a): the vertices in positive order, facing, area and edge functions; not the box.
[[gnu::always_inline]] inline void orient_triangle(const WindowVertex& a, const WindowVertex& b,
                                                   const WindowVertex& c, int64_t signed_area,
                                                   TriangleSetup& out) {
    out.front_facing = signed_area > 0;
    out.v[0] = a;
    out.order[0] = 0;
    if (out.front_facing) {
        out.v[1] = b, out.v[2] = c;
        out.order[1] = 1, out.order[2] = 2;
    } else {
        out.v[1] = c, out.v[2] = b;
        out.order[1] = 2, out.order[2] = 1;
    }
    out.area = out.front_facing ? signed_area : -signed_area;
    for (int i = 0; i < 3; ++i) out.edge[i] = edge_through(out.v[(i + 1) % 3], out.v[(i + 2) % 3]);
}

// The rest of setup_inside_triangle for a triangle whose signed area and clamped box are known
// (cull_and_bound computed them in lanes and kept it): its vertices in order, its edge functions
// and the box, as setup_triangle writes them, and the polygon offset.
[[gnu::always_inline]] inline void finish_inside_triangle(
    const VertexClass* const (&vertex_class)[3], int64_t signed_area, int min_x, int min_y,
    int max_x, int max_y, const TargetShape& target, TriangleSetup& setup) {
    orient_triangle(vertex_class[0]->window, vertex_class[1]->window, vertex_class[2]->window,
                    signed_area, setup);
    setup.min_x = min_x, setup.min_y = min_y;
    setup.max_x = max_x, setup.max_y = max_y;
    if (target.polygon_offset.factor != 0.0f || target.polygon_offset.units != 0.0f)
        apply_polygon_offset(target.polygon_offset, setup);
}

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
