// A shaded vertex's classification, computed once per vertex (the vertex stage keeps it in its
// cache): its outcode against the clip planes and, when it is inside them all, its window
// position. Inline, so that the kernels compiled for each ISA do it without a call per vertex;
// the arithmetic is the same IEEE double arithmetic at every ISA (the library is built with
// -ffp-contract=off), so every pipeline classifies and snaps a vertex to the same bits.
#pragma once

#include <emmintrin.h>

#include <cmath>
#include <cstdint>

#include "tessera/kernel/primitive_setup.h"
#include "tessera/simd/lanes.h"

namespace tessera::detail {

// Compiled once per lane width (lanes.h): each ISA's copy is a distinct function.
inline namespace TESSERA_KERNEL_NAMESPACE {

// Bit i set when the position is outside plane i (order: -x, +x, -y, +y, near, far) and that
// plane clips (space.planes), or for a NaN component on the planes of its axis. The signed
// distance to a plane, sign * p[axis] + weight * w, is in double: the product of two floats is
// exact there, so the distance is correctly rounded and its sign is the exact one.
[[gnu::always_inline]] inline unsigned outcode(const vec4& p, const ClipSpace& space) {
    const double x = p.x, y = p.y, z = p.z, w = p.w;
    const double gx = double(space.guard_x) * w, gy = double(space.guard_y) * w;
    return (unsigned(!(x + gx >= 0.0)) | unsigned(!(gx - x >= 0.0)) << 1 |
            unsigned(!(y + gy >= 0.0)) << 2 | unsigned(!(gy - y >= 0.0)) << 3 |
            unsigned(!(z + w >= 0.0)) << 4 | unsigned(!(w - z >= 0.0)) << 5) &
           space.planes;
}

// Fixed point from double, defined for any input; real post-clip values are far inside the
// limits. Rounded as lrint rounds (to nearest, ties to even, the default mode), by the SSE2
// conversion itself: std::lrint is a call into libm here (it may set errno).
inline int32_t snap_to_fixed(double fixed) {
    constexpr double kLimit = double(1 << 24);
    if (!(fixed > -kLimit)) return -(1 << 24);  // also NaN
    if (fixed > kLimit) return 1 << 24;
    return _mm_cvtsd_si32(_mm_set_sd(fixed));
}

// The viewport transform of a clip-space position (w > 0) onto a width x height target:
// x_win = (x/w * 0.5 + 0.5) * width, y_win = (0.5 - y/w * 0.5) * height (NDC +y is the top row),
// computed in double and rounded to the nearest 1/256 pixel (ties to even).
//
// x / w in double, not x * (1 / w) in float: for w below 2^-128 (denormal, or from a vertex
// scaled down as a whole) 1 / w overflows float, and 0 * inf would be NaN; for w near the float
// maximum 1 / w is denormal and loses bits. The quotients of a post-clip vertex are bounded by
// the guard band whatever w is. The three quotients are one division of a vector (the same
// IEEE quotient in each lane as one at a time), not three in a row: with the snapping after
// each, they were the longest chain of the vertex stage.
[[gnu::always_inline]] inline WindowVertex to_window(const vec4& clip,
                                                     const ViewportTransform& viewport) {
    using Double4 = double __attribute__((vector_size(32)));
    const Double4 ndc =
        Double4{double(clip.x), double(clip.y), double(clip.z), 1.0} / double(clip.w);
    WindowVertex v;
    v.x = snap_to_fixed(ndc[0] * viewport.scale_x + viewport.offset_x);
    v.y = snap_to_fixed(viewport.offset_y - ndc[1] * viewport.scale_y);
    // With the default range [0, 1], exactly z_ndc * 0.5 + 0.5.
    v.z = window_depth(viewport.near + viewport.depth_scale * (ndc[2] * 0.5 + 0.5));
    v.q = 1.0f / clip.w;  // in float: inf rather than an out-of-range conversion
    return v;
}

// On a whole width x height target, depth range [0, 1].
[[gnu::always_inline]] inline WindowVertex to_window(const vec4& clip, int width, int height) {
    return to_window(clip, ViewportTransform::make(0, 0, width, height, 0.0f, 1.0f));
}

// Writes the class in place: the vertex stage classifies into its cache and reads the fields
// back one by one (a copy of the whole struct just after its field-wise stores would stall on
// store forwarding). Always inlined: once per vertex shaded.
[[gnu::always_inline]] inline void classify_vertex(const vec4& p, const TargetShape& target,
                                                   VertexClass& c) {
    c.positive_w = false;
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w))) {
        c.outcode = VertexClass::kInvalid;
        return;
    }
    c.outcode = uint8_t(outcode(p, target.space));
    c.positive_w = p.w > 0.0f;
    if (c.outcode == 0 && c.positive_w) c.window = to_window(p, target.viewport);
}

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
