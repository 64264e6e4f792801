// Triangle setup in fixed point, shared by every pipeline so that all of them cover exactly the
// same pixels: viewport transform and snapping to 8 sub-pixel bits, facing and culling, edge
// functions with the top-left rule, and the pixel bounding box.
#pragma once

#include <cstdint>

#include "tessera/draw.h"
#include "tessera/math/vec.h"

namespace tessera::detail {

inline constexpr int kSubPixelBits = 8;
inline constexpr int kSubPixelScale = 1 << kSubPixelBits;  // fixed-point units per pixel
inline constexpr int kPixelCentre = kSubPixelScale / 2;    // pixel centres sit at +0.5

// A vertex after the perspective divide and viewport transform.
struct WindowVertex {
    int32_t x, y;  // window position in 1/256 pixel, row 0 on top, y growing downward
    float z;       // window depth, z_ndc * 0.5 + 0.5
    float q;       // 1 / w_clip, for perspective-correct interpolation (inf for w < 2^-128:
                   // coverage is unaffected, but such a vertex's varyings do not fit float)
};

// The viewport transform of a clip-space position (w > 0) onto a width x height target:
// x_win = (x/w * 0.5 + 0.5) * width, y_win = (0.5 - y/w * 0.5) * height (NDC +y is the top row),
// computed in double and rounded to the nearest 1/256 pixel (ties to even).
WindowVertex to_window(const vec4& clip, int width, int height);

// E(X, Y) = a X + b Y + c at a fixed-point sample position (X, Y). E is positive inside, zero on
// the edge; the sample is covered when E + bias >= 0, where bias is -1 for edges that are not
// top or left edges, so that a sample exactly on a shared edge belongs to exactly one triangle.
//
// Range: post-clip coordinates lie within +-2^22 (guard band, see clip.h), so a and b are below
// 2^23 in magnitude and c below 2^46: 64-bit arithmetic never overflows.
struct EdgeFunction {
    int64_t a, b, c;
    int64_t bias;  // 0 (top or left edge) or -1

    int64_t at(int64_t x, int64_t y) const { return a * x + b * y + c; }
    bool covers(int64_t x, int64_t y) const { return at(x, y) + bias >= 0; }
};

struct TriangleSetup {
    WindowVertex v[3];     // in an order that makes the area positive
    int order[3];          // which input vertex each v[i] is
    bool front_facing;     // counter-clockwise as seen in the picture
    int64_t area;          // twice the triangle's area in fixed-point units squared, > 0
    EdgeFunction edge[3];  // edge[i] is opposite v[i]: edge[i].at(v[i]) == area
    // Pixels whose centres lie in the triangle's bounding box, clamped to the target.
    int min_x, min_y, max_x, max_y;
};

enum class SetupResult {
    ok,
    culled,      // facing rejected by the cull mode
    degenerate,  // zero area after snapping
    empty,       // no pixel centre of the target inside the bounding box
};

SetupResult setup_triangle(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c,
                           CullMode cull, int width, int height, TriangleSetup& out);

}  // namespace tessera::detail
