// The one path from three shaded vertices to set-up triangles (kernel/primitive_setup.h).
#include "tessera/kernel/primitive_setup.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "geometry/clip.h"
#include "geometry/triangle_setup.h"
#include "tessera/image.h"
#include "tessera/kernel/vertex_class.h"

namespace tessera::detail {

namespace {

// `r` cut to [x, x + w) x [y, y + h), in 64 bits: x + w may pass INT_MAX.
void intersect(PixelRect& r, int x, int y, int w, int h) {
    r.min_x = int(std::max<int64_t>(r.min_x, x));
    r.min_y = int(std::max<int64_t>(r.min_y, y));
    r.max_x = int(std::min<int64_t>(r.max_x, int64_t(x) + w - 1));
    r.max_y = int(std::min<int64_t>(r.max_y, int64_t(y) + h - 1));
}

float unit_depth(float d) { return std::clamp(d, 0.0f, 1.0f); }

}  // namespace

TargetShape TargetShape::for_draw(int width, int height, const DrawState& state, int samples) {
    const Viewport& v = state.viewport;
    const bool whole = v.width == 0 && v.height == 0;
    const ViewportTransform vp = ViewportTransform::make(
        whole ? 0 : v.x, whole ? 0 : v.y, whole ? width : v.width, whole ? height : v.height,
        unit_depth(v.min_depth), unit_depth(v.max_depth));
    PixelRect drawable{0, 0, width - 1, height - 1};
    // Faces are clipped to the guard band, not to the viewport: its rectangle cuts them.
    intersect(drawable, vp.x, vp.y, vp.width, vp.height);
    if (state.scissor.enabled)
        intersect(drawable, state.scissor.x, state.scissor.y, state.scissor.width,
                  state.scissor.height);
    const uint8_t planes = state.depth_clamp ? ClipSpace::kSidePlanes : ClipSpace::kAllPlanes;
    DepthBounds fragment_depth;
    if (state.depth_clamp) {
        const float near = unit_depth(v.min_depth), far = unit_depth(v.max_depth);
        fragment_depth = {std::min(near, far), std::max(near, far)};
    }
    TargetShape shape{width,         height, ClipSpace::for_target(vp.width, vp.height, planes),
                      drawable,      vp,     state.polygon_offset,
                      fragment_depth};
    if (samples > 1) {
        shape.samples = samples;
        shape.sample_reach = kMultisampleReach;
        shape.sample_mask = state.sample_mask & ((1u << samples) - 1u);
    }
    return shape;
}

// Declared in kernel/triangle_edges.h. o = m * factor + r * units: m the depth plane's largest
// slope, r the float resolution at the largest corner depth.
void apply_polygon_offset(const PolygonOffset& offset, TriangleSetup& t) {
    if (offset.factor == 0.0f && offset.units == 0.0f) return;
    // The plane's slopes per pixel, from the edge functions (barycentric i = edge i / area).
    double dz_dx = 0, dz_dy = 0, largest = 0;
    for (int i = 0; i < 3; ++i) {
        dz_dx += double(t.edge[i].a) * kSubPixelScale * double(t.v[i].z);
        dz_dy += double(t.edge[i].b) * kSubPixelScale * double(t.v[i].z);
        largest = std::max(largest, std::fabs(double(t.v[i].z)));
    }
    const double m = std::max(std::fabs(dz_dx), std::fabs(dz_dy)) / double(t.area);
    int exponent = 0;
    std::frexp(largest, &exponent);  // largest = f * 2^exponent, f in [0.5, 1)
    const double r = std::ldexp(1.0, exponent - 1 - 23);
    const double o = m * double(offset.factor) + r * double(offset.units);
    for (WindowVertex& v : t.v) v.z = window_depth(double(v.z) + o);
}

bool setup_inside_triangle(const VertexClass* const (&vertex_class)[3], CullMode cull,
                           const TargetShape& target, DrawStats& stats, TriangleSetup& setup) {
    if (setup_triangle(vertex_class[0]->window, vertex_class[1]->window, vertex_class[2]->window,
                       cull, target.drawable, setup, target.sample_reach) != SetupResult::ok) {
        ++stats.triangles_culled;
        return false;
    }
    apply_polygon_offset(target.polygon_offset, setup);
    ++stats.triangles_rasterized;
    return true;
}

int setup_primitive(const ClipVertex (&corner)[3], int varying_count, CullMode cull,
                    const TargetShape& target, std::array<ClipVertex, kMaxClippedVertices>& polygon,
                    DrawStats& stats, SetUpTriangle (&out)[kMaxSetUpTriangles]) {
    VertexClass classes[3];
    for (int i = 0; i < 3; ++i) classify_vertex(corner[i].position, target, classes[i]);
    const VertexClass* const vertex_class[3] = {&classes[0], &classes[1], &classes[2]};
    return setup_primitive(corner, vertex_class, varying_count, cull, target, polygon, stats, out);
}

int setup_primitive(const ClipVertex (&corner)[3], const VertexClass* const (&vertex_class)[3],
                    int varying_count, CullMode cull, const TargetShape& target,
                    std::array<ClipVertex, kMaxClippedVertices>& polygon, DrawStats& stats,
                    SetUpTriangle (&out)[kMaxSetUpTriangles]) {
    const unsigned ca = vertex_class[0]->outcode, cb = vertex_class[1]->outcode,
                   cc = vertex_class[2]->outcode;
    if ((ca | cb | cc) & VertexClass::kInvalid) {
        ++stats.triangles_invalid;
        return 0;
    }

    if (is_inside(*vertex_class[0]) && is_inside(*vertex_class[1]) && is_inside(*vertex_class[2])) {
        SetUpTriangle& t = out[0];
        if (!setup_inside_triangle(vertex_class, cull, target, stats, t.setup)) return 0;
        for (int k = 0; k < 3; ++k) t.v[k] = &corner[t.setup.order[k]];
        return 1;
    }

    int count = 3;
    const ClipVertex* poly[kMaxClippedVertices] = {&corner[0], &corner[1], &corner[2]};
    WindowVertex window[kMaxClippedVertices];
    switch (clip_triangle(corner[0], corner[1], corner[2], ca, cb, cc, varying_count, target.space,
                          polygon, count)) {
        case ClipResult::outside:
            ++stats.triangles_culled;
            return 0;
        case ClipResult::inside:
            // The corners' own windows (w == 0 only for the degenerate clip-space origin).
            for (int i = 0; i < 3; ++i) {
                if (!vertex_class[i]->positive_w) {
                    ++stats.triangles_culled;
                    return 0;
                }
                window[i] = vertex_class[i]->window;
            }
            break;
        case ClipResult::clipped:
            ++stats.triangles_clipped;
            for (int i = 0; i < count; ++i) {
                poly[i] = &polygon[i];
                // After clipping w >= 0; w == 0 only for the degenerate clip-space origin.
                if (!(polygon[i].position.w > 0.0f)) {
                    ++stats.triangles_culled;
                    return 0;
                }
                window[i] = to_window(polygon[i].position, target.viewport);
            }
            break;
    }

    int emitted = 0;
    for (int i = 1; i + 1 < count; ++i) {
        SetUpTriangle& t = out[emitted];
        if (setup_triangle(window[0], window[i], window[i + 1], cull, target.drawable, t.setup,
                           target.sample_reach) != SetupResult::ok)
            continue;
        apply_polygon_offset(target.polygon_offset, t.setup);
        const int fan[3] = {0, i, i + 1};
        for (int k = 0; k < 3; ++k) t.v[k] = poly[fan[t.setup.order[k]]];
        ++emitted;
    }
    stats.triangles_rasterized += uint64_t(emitted);
    if (emitted == 0) ++stats.triangles_culled;
    return emitted;
}

}  // namespace tessera::detail
