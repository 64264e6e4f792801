// The one path from three shaded vertices to set-up triangles (kernel/primitive_setup.h).
#include "tessera/kernel/primitive_setup.h"

#include <cmath>

#include "geometry/clip.h"
#include "geometry/triangle_setup.h"

namespace tessera::detail {

int setup_primitive(const ClipVertex (&corner)[3], int varying_count, CullMode cull,
                    const TargetShape& target, std::array<ClipVertex, kMaxClippedVertices>& polygon,
                    DrawStats& stats, SetUpTriangle (&out)[kMaxSetUpTriangles]) {
    for (const ClipVertex& c : corner) {
        for (int i = 0; i < 4; ++i) {
            if (!std::isfinite(c.position[i])) {
                ++stats.triangles_invalid;
                return 0;
            }
        }
    }

    int count = 3;
    const ClipVertex* poly[kMaxClippedVertices] = {&corner[0], &corner[1], &corner[2]};
    switch (clip_triangle(corner[0], corner[1], corner[2], varying_count, target.space, polygon,
                          count)) {
        case ClipResult::outside:
            ++stats.triangles_culled;
            return 0;
        case ClipResult::inside:
            break;
        case ClipResult::clipped:
            ++stats.triangles_clipped;
            for (int i = 0; i < count; ++i) poly[i] = &polygon[i];
            break;
    }

    WindowVertex window[kMaxClippedVertices];
    for (int i = 0; i < count; ++i) {
        // After clipping w >= 0; w == 0 only for the degenerate clip-space origin.
        if (!(poly[i]->position.w > 0.0f)) {
            ++stats.triangles_culled;
            return 0;
        }
        window[i] = to_window(poly[i]->position, target.width, target.height);
    }
    int emitted = 0;
    for (int i = 1; i + 1 < count; ++i) {
        SetUpTriangle& t = out[emitted];
        if (setup_triangle(window[0], window[i], window[i + 1], cull, target.width, target.height,
                           t.setup) != SetupResult::ok)
            continue;
        const int fan[3] = {0, i, i + 1};
        for (int k = 0; k < 3; ++k) t.v[k] = poly[fan[t.setup.order[k]]];
        ++emitted;
    }
    stats.triangles_rasterized += uint64_t(emitted);
    if (emitted == 0) ++stats.triangles_culled;
    return emitted;
}

}  // namespace tessera::detail
