// Sutherland-Hodgman polygon clipping in homogeneous coordinates.
#include "tessera/detail/clip.h"

#include <cmath>

namespace tessera::detail {

namespace {

constexpr int kPlaneCount = 6;

// Signed distance to plane i, >= 0 inside. In double: a vertex a million units away and one
// near the eye differ by far more than float can resolve at the near plane.
double plane_distance(int plane, const vec4& p, const ClipSpace& s) {
    const double x = p.x, y = p.y, z = p.z, w = p.w;
    switch (plane) {
        case 0:
            return x + double(s.guard_x) * w;
        case 1:
            return double(s.guard_x) * w - x;
        case 2:
            return y + double(s.guard_y) * w;
        case 3:
            return double(s.guard_y) * w - y;
        case 4:
            return z + w;
        default:
            return w - z;
    }
}

// The point where the edge from `in` (inside) to `out` (outside) crosses the plane. Always
// interpolating from the inside end makes the two triangles that share an edge compute the
// same point bit for bit, which keeps clipped meshes watertight. Double precision keeps the
// new vertex accurate even when the edge is huge compared with where it is cut.
void intersect(const ClipVertex& in, double d_in, const ClipVertex& out, double d_out,
               int varying_count, ClipVertex& result) {
    const double t = d_in / (d_in - d_out);
    auto mix = [t](float a, float b) { return float(double(a) + (double(b) - double(a)) * t); };
    for (int i = 0; i < 4; ++i) result.position[i] = mix(in.position[i], out.position[i]);
    for (int i = 0; i < varying_count; ++i)
        result.varyings[i] = mix(in.varyings[i], out.varyings[i]);
}

}  // namespace

ClipSpace ClipSpace::for_target(int width, int height) {
    return {1.0f + 2.0f * float(kGuardBandPixels) / float(width),
            1.0f + 2.0f * float(kGuardBandPixels) / float(height)};
}

unsigned outcode(const vec4& p, const ClipSpace& space) {
    unsigned code = 0;
    for (int plane = 0; plane < kPlaneCount; ++plane)
        if (!(plane_distance(plane, p, space) >= 0.0)) code |= 1u << plane;
    return code;
}

ClipResult clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                         int varying_count, const ClipSpace& space,
                         std::array<ClipVertex, kMaxClippedVertices>& out, int& out_count) {
    const unsigned ca = outcode(a.position, space), cb = outcode(b.position, space),
                   cc = outcode(c.position, space);
    if ((ca | cb | cc) == 0) return ClipResult::inside;
    if (ca & cb & cc) return ClipResult::outside;

    // Ping-pong between two polygons, one plane at a time.
    std::array<ClipVertex, kMaxClippedVertices> scratch;
    std::array<ClipVertex, kMaxClippedVertices>* src = &out;
    std::array<ClipVertex, kMaxClippedVertices>* dst = &scratch;
    (*src)[0] = a;
    (*src)[1] = b;
    (*src)[2] = c;
    int count = 3;
    const unsigned crossed = ca | cb | cc;
    for (int plane = 0; plane < kPlaneCount; ++plane) {
        if (!(crossed & (1u << plane))) continue;
        int n = 0;
        for (int i = 0; i < count; ++i) {
            const ClipVertex& p = (*src)[i];
            const ClipVertex& q = (*src)[(i + 1) % count];
            const double dp = plane_distance(plane, p.position, space);
            const double dq = plane_distance(plane, q.position, space);
            const bool p_in = dp >= 0.0, q_in = dq >= 0.0;
            // A convex polygon gains at most one vertex per plane; rounding can make a sliver
            // non-convex, and such a triangle is dropped rather than overflow the buffer.
            if (n + int(p_in) + int(p_in != q_in) > kMaxClippedVertices) return ClipResult::outside;
            if (p_in) (*dst)[n++] = p;
            if (p_in != q_in) {
                if (p_in)
                    intersect(p, dp, q, dq, varying_count, (*dst)[n++]);
                else
                    intersect(q, dq, p, dp, varying_count, (*dst)[n++]);
            }
        }
        count = n;
        std::swap(src, dst);
        if (count < 3) return ClipResult::outside;
    }
    if (src != &out)
        for (int i = 0; i < count; ++i) out[i] = (*src)[i];
    out_count = count;
    return ClipResult::clipped;
}

}  // namespace tessera::detail
