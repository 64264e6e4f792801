// Triangle setup in fixed point, shared by every pipeline so that all of them cover exactly the
// same pixels: viewport transform and snapping to 8 sub-pixel bits, facing and culling, edge
// functions with the top-left rule, and the pixel bounding box.
#pragma once

#include "tessera/draw.h"
#include "tessera/kernel/primitive_setup.h"

namespace tessera::detail {

// The viewport transform of a clip-space position (w > 0) onto a width x height target:
// x_win = (x/w * 0.5 + 0.5) * width, y_win = (0.5 - y/w * 0.5) * height (NDC +y is the top row),
// computed in double and rounded to the nearest 1/256 pixel (ties to even).
WindowVertex to_window(const vec4& clip, int width, int height);

enum class SetupResult {
    ok,
    culled,      // facing rejected by the cull mode
    degenerate,  // zero area after snapping
    empty,       // no pixel centre of the target inside the bounding box
};

SetupResult setup_triangle(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c,
                           CullMode cull, int width, int height, TriangleSetup& out);

}  // namespace tessera::detail
