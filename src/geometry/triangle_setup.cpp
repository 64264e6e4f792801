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

// Whether the set-up triangle covers the centre of a pixel of its box.
bool covers_a_centre(const TriangleSetup& t) {
    for (int y = t.min_y; y <= t.max_y; ++y) {
        for (int x = t.min_x; x <= t.max_x; ++x) {
            const int64_t cx = int64_t(x) * kSubPixelScale + kPixelCentre;
            const int64_t cy = int64_t(y) * kSubPixelScale + kPixelCentre;
            if (t.edge[0].covers(cx, cy) && t.edge[1].covers(cx, cy) && t.edge[2].covers(cx, cy))
                return true;
        }
    }
    return false;
}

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
    // Most triangles of a dense mesh are this small, and many fall between pixel centres: culled
    // here, they cost no face, bin entry or rasterization (cull_and_bound decides the same).
    if (is_small_box(out.min_x, out.min_y, out.max_x, out.max_y, sample_reach) &&
        !covers_a_centre(out))
        return SetupResult::empty;
    return SetupResult::ok;
}

}  // namespace tessera::detail
