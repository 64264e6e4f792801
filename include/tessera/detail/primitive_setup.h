// From three shaded vertices to set-up triangles ready to rasterize: the NaN/Inf check,
// clipping, the viewport transform and fixed-point setup with culling. Every pipeline runs
// each triangle through this one function, so they agree on which triangles exist, where
// their vertices snap to, and how they are counted.
#pragma once

#include <cmath>

#include "tessera/detail/clip.h"
#include "tessera/detail/triangle_setup.h"
#include "tessera/draw.h"

namespace tessera::detail {

struct TargetShape {
    int width, height;
    ClipSpace space;
};

// Calls emit(setup, v) for each triangle to rasterize, where v[i] is the clip vertex of
// setup.v[i] (varyings included). `polygon` is scratch space for clipping.
template <class Emit>
void setup_primitive(const ClipVertex (&corner)[3], int varying_count, CullMode cull,
                     const TargetShape& target,
                     std::array<ClipVertex, kMaxClippedVertices>& polygon, DrawStats& stats,
                     Emit&& emit) {
    for (const ClipVertex& c : corner) {
        for (int i = 0; i < 4; ++i) {
            if (!std::isfinite(c.position[i])) {
                ++stats.triangles_invalid;
                return;
            }
        }
    }

    int count = 3;
    const ClipVertex* poly[kMaxClippedVertices] = {&corner[0], &corner[1], &corner[2]};
    switch (clip_triangle(corner[0], corner[1], corner[2], varying_count, target.space, polygon,
                          count)) {
        case ClipResult::outside:
            ++stats.triangles_culled;
            return;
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
            return;
        }
        window[i] = to_window(poly[i]->position, target.width, target.height);
    }
    bool any_drawn = false;
    for (int i = 1; i + 1 < count; ++i) {
        TriangleSetup setup;
        if (setup_triangle(window[0], window[i], window[i + 1], cull, target.width, target.height,
                           setup) != SetupResult::ok)
            continue;
        const int fan[3] = {0, i, i + 1};
        const ClipVertex* v[3];
        for (int k = 0; k < 3; ++k) v[k] = poly[fan[setup.order[k]]];
        ++stats.triangles_rasterized;
        any_drawn = true;
        emit(setup, v);
    }
    if (!any_drawn) ++stats.triangles_culled;
}

}  // namespace tessera::detail
