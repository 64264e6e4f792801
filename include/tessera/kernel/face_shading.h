// What the fragment stage needs of a face: plane equations, in screen space, of depth, of
// q = 1/w and of every varying times q (seed section 3.1, "interpolation deltas computed as a
// gradient vector for each varying attribute using the plane equation").
#pragma once

#include <array>
#include <cmath>

#include "tessera/kernel/primitive_setup.h"
#include "tessera/shader.h"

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
    FaceShading<K> f;
    const double inv_area = 1.0 / double(t.area);
    const double rx = double(min_x) + 0.5, ry = double(min_y) + 0.5;
    double l[3], dl_dx[3], dl_dy[3];
    for (int i = 0; i < 3; ++i) {
        dl_dx[i] = double(t.edge[i].a) * kSubPixelScale * inv_area;
        dl_dy[i] = double(t.edge[i].b) * kSubPixelScale * inv_area;
        l[i] = double(t.edge[i].at(int64_t(min_x) * kSubPixelScale + kPixelCentre,
                                   int64_t(min_y) * kSubPixelScale + kPixelCentre)) *
               inv_area;
    }
    // Always inlined: called once per varying, and GCC's unit-growth limits leave them out of
    // line in a unit of many kernels, which costs the vertex stage a tenth.
    auto plane_d = [&](const double value[3], double& at_ref, double& d_dx, double& d_dy)
        __attribute__((always_inline)) {
        at_ref = d_dx = d_dy = 0;
        for (int i = 0; i < 3; ++i) {
            at_ref += l[i] * value[i];
            d_dx += dl_dx[i] * value[i];
            d_dy += dl_dy[i] * value[i];
        }
    };
    auto plane = [&](const double value[3], float& at_ref, float& d_dx, float& d_dy)
        __attribute__((always_inline)) {
        double r, gx, gy;
        plane_d(value, r, gx, gy);
        at_ref = float(r), d_dx = float(gx), d_dy = float(gy);
    };
    f.x0 = float(rx);
    f.y0 = float(ry);
    const double z[3] = {t.v[0].z, t.v[1].z, t.v[2].z};
    plane_d(z, f.z_ref, f.z_ref_dx, f.z_ref_dy);
    f.z_dx = float(f.z_ref_dx);
    f.z_dy = float(f.z_ref_dy);
    f.steep_depth = (std::fabs(f.z_ref_dx) + std::fabs(f.z_ref_dy)) * 7.0 > 2.0;
    const double q[3] = {t.v[0].q, t.v[1].q, t.v[2].q};
    plane(q, f.q0, f.gradients.dq_dx, f.gradients.dq_dy);
    // The varyings' planes are those of varying * q: the barycentric gradients are scaled by
    // each corner's q once, not once per varying (within double rounding of the same planes).
    double lq[3], lq_dx[3], lq_dy[3];
    for (int i = 0; i < 3; ++i)
        lq[i] = l[i] * q[i], lq_dx[i] = dl_dx[i] * q[i], lq_dy[i] = dl_dy[i] * q[i];
    for (int j = 0; j < K; ++j) {
        const double v0 = varyings[0][j], v1 = varyings[1][j], v2 = varyings[2][j];
        f.p0[j] = float(lq[0] * v0 + lq[1] * v1 + lq[2] * v2);
        f.gradients.dx[j] = float(lq_dx[0] * v0 + lq_dx[1] * v1 + lq_dx[2] * v2);
        f.gradients.dy[j] = float(lq_dy[0] * v0 + lq_dy[1] * v1 + lq_dy[2] * v2);
    }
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
