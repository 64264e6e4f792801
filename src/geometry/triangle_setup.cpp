#include "geometry/triangle_setup.h"

#include <algorithm>
#include <cmath>

namespace tessera::detail {

namespace {

// First pixel whose centre is at or after fixed-point coordinate v, and last at or before.
int first_pixel_at_or_after(int64_t v) {
    return int((v - kPixelCentre + kSubPixelScale - 1) >> kSubPixelBits);
}
int last_pixel_at_or_before(int64_t v) { return int((v - kPixelCentre) >> kSubPixelBits); }

}  // namespace

SetupResult setup_triangle(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c,
                           CullMode cull, int width, int height, TriangleSetup& out) {
    return setup_triangle(a, b, c, cull, PixelRect{0, 0, width - 1, height - 1}, out);
}

SetupResult setup_triangle(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c,
                           CullMode cull, const PixelRect& drawable, TriangleSetup& out,
                           int sample_reach) {
    const int64_t area = edge_through(b, c).at(a.x, a.y);
    if (area == 0) return SetupResult::degenerate;
    if ((cull == CullMode::back && area < 0) || (cull == CullMode::front && area > 0))
        return SetupResult::culled;

    orient_triangle(a, b, c, area, out);

    // Pixels with a sample in the corners' bounds: their centres within sample_reach of them.
    const int64_t x0 = std::min({a.x, b.x, c.x}) - sample_reach;
    const int64_t x1 = std::max({a.x, b.x, c.x}) + sample_reach;
    const int64_t y0 = std::min({a.y, b.y, c.y}) - sample_reach;
    const int64_t y1 = std::max({a.y, b.y, c.y}) + sample_reach;
    out.min_x = std::max(first_pixel_at_or_after(x0), drawable.min_x);
    out.max_x = std::min(last_pixel_at_or_before(x1), drawable.max_x);
    out.min_y = std::max(first_pixel_at_or_after(y0), drawable.min_y);
    out.max_y = std::min(last_pixel_at_or_before(y1), drawable.max_y);
    if (out.min_x > out.max_x || out.min_y > out.max_y) return SetupResult::empty;
    return SetupResult::ok;
}

}  // namespace tessera::detail
