// Sutherland-Hodgman polygon clipping in homogeneous coordinates.
#include "tessera/detail/clip.h"

#include <cmath>

namespace tessera::detail {

namespace {

constexpr int kPlaneCount = 6;

// Signed distance to plane i, >= 0 inside.
float plane_distance(int plane, const vec4& p, const ClipSpace& s) {
    switch (plane) {
        case 0: return p.x + s.guard_x * p.w;
        case 1: return s.guard_x * p.w - p.x;
        case 2: return p.y + s.guard_y * p.w;
        case 3: return s.guard_y * p.w - p.y;
        case 4: return p.z + p.w;
        default: return p.w - p.z;
    }
}

// The point where the edge from `in` (inside) to `out` (outside) crosses the plane. Always
// interpolating from the inside end makes the two triangles that share an edge compute the
// same point bit for bit, which keeps clipped meshes watertight.
void intersect(const ClipVertex& in, float d_in, const ClipVertex& out, float d_out,
               int varying_count, ClipVertex& result) {
    const float t = d_in / (d_in - d_out);
    for (int i = 0; i < 4; ++i)
        result.position[i] = in.position[i] + (out.position[i] - in.position[i]) * t;
    for (int i = 0; i < varying_count; ++i)
        result.varyings[i] = in.varyings[i] + (out.varyings[i] - in.varyings[i]) * t;
}

}  // namespace

ClipSpace ClipSpace::for_target(int width, int height) {
    return {1.0f + 2.0f * float(kGuardBandPixels) / float(width),
            1.0f + 2.0f * float(kGuardBandPixels) / float(height)};
}

unsigned outcode(const vec4& p, const ClipSpace& space) {
    unsigned code = 0;
    for (int plane = 0; plane < kPlaneCount; ++plane)
        if (!(plane_distance(plane, p, space) >= 0.0f)) code |= 1u << plane;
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
            const float dp = plane_distance(plane, p.position, space);
            const float dq = plane_distance(plane, q.position, space);
            const bool p_in = dp >= 0.0f, q_in = dq >= 0.0f;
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
