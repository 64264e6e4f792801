// Clipping of triangles in homogeneous clip space, shared by every pipeline so that all of them
// cut the same triangles at the same points.
//
// The six planes are z = -w, z = +w (near, far) and x, y = +-g w, where g is the guard band:
// the visible x/y range widened so that a triangle that pokes out of the viewport is not cut
// geometrically (its rasterization is bounded by the target instead, which gives exactly the
// picture an infinitely precise six-plane clip would, without snapping new vertices), while any
// vertex that survives still fits the fixed-point range of the rasterizer.
#pragma once

#include <array>

#include "tessera/kernel/primitive_setup.h"
#include "tessera/kernel/vertex_class.h"  // outcode

namespace tessera::detail {

enum class ClipResult {
    inside,   // entirely inside all planes: draw the input triangle unchanged
    outside,  // entirely outside one plane (or degenerate after clipping): draw nothing
    clipped,  // cut: draw the polygon written to `out` as a fan from out[0]
};

// Clips the triangle (a, b, c) interpolating `varying_count` varyings; on `clipped`, writes the
// polygon's vertices to `out` (in the triangle's winding) and their number to `out_count`.
ClipResult clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                         int varying_count, const ClipSpace& space,
                         std::array<ClipVertex, kMaxClippedVertices>& out, int& out_count);
// The same with the corners' outcodes already known (outcode of a, b and c).
ClipResult clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                         unsigned code_a, unsigned code_b, unsigned code_c, int varying_count,
                         const ClipSpace& space, std::array<ClipVertex, kMaxClippedVertices>& out,
                         int& out_count);

}  // namespace tessera::detail
