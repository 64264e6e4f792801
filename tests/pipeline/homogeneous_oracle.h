// An independent coverage oracle for triangles given in clip space, after Olano and Greer's 2D
// homogeneous rasterization: no clipping, no perspective divide of the vertices, no fixed point.
// Nothing here uses the library's clip or setup code.
//
// The pixel centre p (NDC) sees the point P = sum b_i V_i of the triangle with
// sum b_i V_i.(x, y, w) = w_p (p, 1); by Cramer's rule b_i is proportional to
// E_i(p) = det(V_j, V_k, (p, 1)) (i, j, k cyclic, V = (x, y, w)), and normalising sum b_i = 1
// gives b_i = E_i / S with S = sum E_i. The centre is covered when every b_i >= 0 and the point
// lies between the near and far planes, -w <= z <= w, i.e. (z + w)(p) = sum E_i (z_i + w_i) / S
// >= 0 and (w - z)(p) >= 0 (which together also give w >= 0). With s = sign S, each condition
// is the half-plane s L(p) >= 0 of a line L in the picture, so the covered region is convex and
// the distance of p to its boundary follows from the distances to those lines. The guard band
// plays no part: a point seen through a pixel of the target has |x| <= w < g w.
//
// The library snaps vertices to 1/256 pixel and computes clip points and window coordinates in
// float, so a centre within a tiny distance of the boundary may legitimately go either way:
// `classify` calls such a pixel ambiguous, and tests compare every other pixel exactly.
#pragma once

#include <cmath>
#include <cstdint>

#include "tessera/math/vec.h"

namespace tessera::test {

using Real = long double;

// A line A x + B y + C = 0 in window pixel coordinates (x right, y down, centres at +0.5).
struct PixelLine {
    Real a, b, c;
    Real at(Real x, Real y) const { return a * x + b * y + c; }
};

enum class Oracle { outside, covered, ambiguous };

class HomogeneousTriangle {
  public:
    HomogeneousTriangle(const vec4& v0, const vec4& v1, const vec4& v2, int width, int height)
        : width_(width), height_(height) {
        const vec4* v[3] = {&v0, &v1, &v2};
        for (int i = 0; i < 3; ++i) {
            const vec4& p = *v[(i + 1) % 3];
            const vec4& q = *v[(i + 2) % 3];
            // (p.x, p.y, p.w) x (q.x, q.y, q.w): the NDC line nx L.x + ny L.y + L.w = 0.
            const Real px = p.x, py = p.y, pw = p.w, qx = q.x, qy = q.y, qw = q.w;
            edge_[i] = to_pixels(py * qw - pw * qy, pw * qx - px * qw, px * qy - py * qx);
        }
        // (z + w), (w - z) and 1 weighted by the E_i: lines in the picture as well.
        for (int k = 0; k < 3; ++k) {
            Real near = 0, far = 0, sum = 0;
            for (int i = 0; i < 3; ++i) {
                const Real coefficient = component(edge_[i], k);
                const Real z = v[i]->z, w = v[i]->w;
                near += coefficient * (z + w);
                far += coefficient * (w - z);
                sum += coefficient;
            }
            component(near_, k) = near;
            component(far_, k) = far;
            component(sum_, k) = sum;
        }
    }

    // Covered, outside, or within `margin` pixels of the region's boundary (or of the line
    // S = 0, where the sign convention flips).
    Oracle classify(int px, int py, Real margin) const {
        const Real x = Real(px) + 0.5L, y = Real(py) + 0.5L;
        const Real s_value = sum_.at(x, y);
        const Real s_distance = distance(sum_, x, y);
        if (!(s_distance > margin)) return Oracle::ambiguous;
        const Real sign = s_value > 0 ? 1 : -1;
        const PixelLine* lines[5] = {&edge_[0], &edge_[1], &edge_[2], &near_, &far_};
        Real inside = INFINITY, worst_violation = 0;
        for (const PixelLine* l : lines) {
            const Real norm = std::hypot(l->a, l->b);
            // A line without slope is a constant: a condition that holds or fails everywhere.
            const Real signed_distance =
                norm > 0 ? sign * l->at(x, y) / norm : (sign * l->c >= 0 ? INFINITY : -INFINITY);
            inside = std::fmin(inside, signed_distance);
            worst_violation = std::fmax(worst_violation, -signed_distance);
        }
        if (inside >= margin) return Oracle::covered;
        if (worst_violation >= margin) return Oracle::outside;
        return Oracle::ambiguous;
    }

    // The coverage decision alone, without the margin (for reporting).
    bool centre_inside(int px, int py) const {
        const Real x = Real(px) + 0.5L, y = Real(py) + 0.5L;
        const Real sign = sum_.at(x, y) > 0 ? 1 : -1;
        for (const PixelLine* l : {&edge_[0], &edge_[1], &edge_[2], &near_, &far_})
            if (sign * l->at(x, y) < 0) return false;
        return sum_.at(x, y) != 0;
    }

    // Distance from the centre of pixel (px, py) to the nearest of the region's lines.
    Real nearest_line(int px, int py) const {
        const Real x = Real(px) + 0.5L, y = Real(py) + 0.5L;
        Real d = INFINITY;
        for (const PixelLine* l : {&edge_[0], &edge_[1], &edge_[2], &near_, &far_, &sum_})
            d = std::fmin(d, distance(*l, x, y));
        return d;
    }

  private:
    // nx = 2 x / W - 1, ny = 1 - 2 y / H.
    PixelLine to_pixels(Real lx, Real ly, Real lw) const {
        return {lx * 2 / width_, -ly * 2 / height_, lw - lx + ly};
    }
    static Real& component(PixelLine& l, int k) { return k == 0 ? l.a : k == 1 ? l.b : l.c; }
    static Real distance(const PixelLine& l, Real x, Real y) {
        const Real norm = std::hypot(l.a, l.b);
        if (!(norm > 0)) return INFINITY;
        return std::fabs(l.at(x, y)) / norm;
    }

    int width_, height_;
    PixelLine edge_[3];
    PixelLine near_{}, far_{}, sum_{};
};

}  // namespace tessera::test
