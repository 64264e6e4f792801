// Triangle setup in fixed point, shared by every pipeline so that all of them cover exactly the
// same pixels: viewport transform and snapping to 8 sub-pixel bits, facing and culling, edge
// functions with the top-left rule, and the pixel bounding box.
#pragma once

#include "tessera/draw.h"
#include "tessera/kernel/primitive_setup.h"
#include "tessera/kernel/triangle_edges.h"
#include "tessera/kernel/vertex_class.h"  // to_window

namespace tessera::detail {

enum class SetupResult {
    ok,
    culled,      // facing rejected by the cull mode
    degenerate,  // zero area after snapping
    empty,       // no pixel centre of the target inside the bounding box, or a small box
                 // (is_small_box) with none inside the triangle
};

// (orient_triangle, the part after facing and culling: kernel/triangle_edges.h.)

// The box is clamped to `drawable` (empty: no pixel centre of it inside the box). With a
// sample reach (TargetShape::sample_reach), the box is of the pixels with a sample inside the
// corners' bounds.
SetupResult setup_triangle(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c,
                           CullMode cull, const PixelRect& drawable, TriangleSetup& out,
                           int sample_reach = 0);
// On a whole width x height target.
SetupResult setup_triangle(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c,
                           CullMode cull, int width, int height, TriangleSetup& out);

}  // namespace tessera::detail
