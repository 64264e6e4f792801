// What the fragment stage needs of a face: plane equations, in screen space, of depth, of
// q = 1/w and of every varying times q (seed section 3.1, "interpolation deltas computed as a
// gradient vector for each varying attribute using the plane equation").
#pragma once

#include <array>
#include <cmath>

#include "tessera/kernel/primitive_setup.h"
#include "tessera/shader.h"
#include "tessera/simd/double_lanes.h"

namespace tessera::detail {

template <int K>
struct FaceShading {
    // Planes are written relative to a reference point: the centre of the first pixel of the
    // face's bounding box, which depends on the triangle alone (not on tiles or threads), so
    // every configuration interpolates bit-identically. Values at that point:
    float x0, y0;
    float z_dx, z_dy;
    // Depth is evaluated per 8x8 block from this double-precision plane, then per lane from the
    // float slopes over at most 7 pixels: a steep sliver's depth stays within 1e-6 of the exact
    // plane, where evaluating a float plane over a whole bounding box would not.
    double z_ref, z_ref_dx, z_ref_dy;
    // Depth changes by more than 2 across a block: the block's float terms would be large and
    // cancel, so such faces (slivers seen edge-on) evaluate depth per lane in double.
    bool steep_depth;
    float q0;
    std::array<float, K> p0;        // varying * q
    VaryingGradients<K> gradients;  // d(varying * q) and dq per pixel in x and y
    bool front_facing;
};

// Compiled once per lane width (lanes.h): each width's kernels are distinct functions.
inline namespace TESSERA_KERNEL_NAMESPACE {

// Plane equations from the set-up triangle, in double from the exact edge coefficients (the
// barycentric gradients), like the reference pipeline's interpolation. varyings[i]: the K
// varyings of t.v[i].
template <int K>
FaceShading<K> make_face_shading(const TriangleSetup& t, const float* const (&varyings)[3],
                                 int min_x, int min_y) {
    using simd::Double4;
    FaceShading<K> f;
    // Corner i's barycentric plane as lanes (value at the reference point, d/dx, d/dy, unused),
    // so that every plane below is a sum over the three corners in lanes, each lane the same
    // double expression as the scalar plane: ((0 + l0 v0) + l1 v1) + l2 v2, and each varying a
    // lane of its own. GCC vectorised only part of the scalar loops (8 of 11 varyings, the
    // corners' planes not at all): in lanes a face of the small-triangle scene takes about 15 ns
    // instead of 21 (AVX2).
    const Double4 inv_area = Double4::splat(1.0 / double(t.area));
    const int64_t ref_x = int64_t(min_x) * kSubPixelScale + kPixelCentre,
                  ref_y = int64_t(min_y) * kSubPixelScale + kPixelCentre;
    Double4 corner[3];
    for (int i = 0; i < 3; ++i) {
        const EdgeFunction& e = t.edge[i];
        corner[i] = Double4::set(double(e.at(ref_x, ref_y)), double(e.a) * kSubPixelScale,
                                 double(e.b) * kSubPixelScale, 0.0) *
                    inv_area;
    }
    auto plane = [&](double v0, double v1, double v2) __attribute__((always_inline)) {
        return Double4::splat(0.0) + corner[0] * Double4::splat(v0) +
               corner[1] * Double4::splat(v1) + corner[2] * Double4::splat(v2);
    };
    f.x0 = float(double(min_x) + 0.5);
    f.y0 = float(double(min_y) + 0.5);
    const Double4 z = plane(t.v[0].z, t.v[1].z, t.v[2].z);
    f.z_ref = z.get<0>(), f.z_ref_dx = z.get<1>(), f.z_ref_dy = z.get<2>();
    f.z_dx = float(f.z_ref_dx);
    f.z_dy = float(f.z_ref_dy);
    f.steep_depth = (std::fabs(f.z_ref_dx) + std::fabs(f.z_ref_dy)) * 7.0 > 2.0;
    const Double4 q = plane(t.v[0].q, t.v[1].q, t.v[2].q);
    f.q0 = float(q.get<0>()), f.gradients.dq_dx = float(q.get<1>());
    f.gradients.dq_dy = float(q.get<2>());
    // The varyings' planes are those of varying * q: the barycentric planes are scaled by each
    // corner's q once, not once per varying (within double rounding of the same planes).
    const Double4 lq[3] = {corner[0] * Double4::splat(t.v[0].q),
                           corner[1] * Double4::splat(t.v[1].q),
                           corner[2] * Double4::splat(t.v[2].q)};
    const Double4 a0 = lq[0].broadcast<0>(), a1 = lq[1].broadcast<0>(), a2 = lq[2].broadcast<0>();
    const Double4 x0 = lq[0].broadcast<1>(), x1 = lq[1].broadcast<1>(), x2 = lq[2].broadcast<1>();
    const Double4 y0 = lq[0].broadcast<2>(), y1 = lq[1].broadcast<2>(), y2 = lq[2].broadcast<2>();
    // Four varyings at a time, each lane float(lq0 v0 + lq1 v1 + lq2 v2).
    auto planes = [&]<int Count>(int j) __attribute__((always_inline)) {
        const Double4 v0 = Double4::widen<Count>(varyings[0] + j),
                      v1 = Double4::widen<Count>(varyings[1] + j),
                      v2 = Double4::widen<Count>(varyings[2] + j);
        (a0 * v0 + a1 * v1 + a2 * v2).template narrow_to<Count>(f.p0.data() + j);
        (x0 * v0 + x1 * v1 + x2 * v2).template narrow_to<Count>(f.gradients.dx.data() + j);
        (y0 * v0 + y1 * v1 + y2 * v2).template narrow_to<Count>(f.gradients.dy.data() + j);
    };
    for (int j = 0; j + 4 <= K; j += 4) planes.template operator()<4>(j);
    if constexpr (K % 4 != 0) planes.template operator()<K % 4>(K - K % 4);
    f.front_facing = t.front_facing;
    return f;
}

}  // namespace TESSERA_KERNEL_NAMESPACE

// Bytes of one face's shading data in a FaceBuffer: FaceShading<K> rounded up to 16 bytes.
template <int K>
constexpr size_t shading_stride() {
    return (sizeof(FaceShading<K>) + 15) / 16 * 16;
}

}  // namespace tessera::detail
