// From three shaded vertices to set-up triangles ready to rasterize: the NaN/Inf check,
// clipping, the viewport transform and fixed-point setup with culling. Every pipeline runs each
// triangle through this one function (src/geometry/primitive_setup.cpp), so they agree on which
// triangles exist, where their vertices snap to, and how they are counted.
//
// This header holds what the templates that see the user's shader (the vertex stage, the
// reference pipeline) exchange with it; how clipping and setup work is private to src/geometry.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

#include "tessera/draw.h"
#include "tessera/math/vec.h"
#include "tessera/shader.h"

namespace tessera::detail {

// Pixels of guard band beyond each edge of the target: post-clip window coordinates lie in
// [-kGuardBandPixels, size + kGuardBandPixels], which with 8 sub-pixel bits is within +-2^22.
inline constexpr int kGuardBandPixels = 8192;

// Sutherland-Hodgman against six planes adds at most one vertex per plane.
inline constexpr int kMaxClippedVertices = 3 + 6;
// A clipped polygon is drawn as a fan: at most this many triangles come out of one.
inline constexpr int kMaxSetUpTriangles = kMaxClippedVertices - 2;

inline constexpr int kSubPixelBits = 8;
inline constexpr int kSubPixelScale = 1 << kSubPixelBits;  // fixed-point units per pixel
inline constexpr int kPixelCentre = kSubPixelScale / 2;    // pixel centres sit at +0.5

struct ClipVertex {
    vec4 position;
    std::array<float, kMaxVaryings> varyings;
};

// The clip planes of a draw: the guard-band factors g_x, g_y for a target of this size, and
// which of the six planes (bit i: -x, +x, -y, +y, near, far) clip; depth clamp leaves out near
// and far.
struct ClipSpace {
    static constexpr uint8_t kAllPlanes = 0x3f;
    static constexpr uint8_t kSidePlanes = 0x0f;
    float guard_x, guard_y;
    uint8_t planes = kAllPlanes;
    static ClipSpace for_target(int width, int height, uint8_t planes = kAllPlanes);
};

// Pixels [min_x, max_x] x [min_y, max_y]; empty when a max is below its min.
struct PixelRect {
    int min_x = 0, min_y = 0, max_x = -1, max_y = -1;
};

// A draw's viewport transform (Viewport, draw.h) with its defaults resolved, as to_window
// applies it to normalized device coordinates (in fixed point: 1/256 pixel):
//   x = x_ndc * scale_x + offset_x,  y = offset_y - y_ndc * scale_y,
//   z = near + depth_scale * (z_ndc * 0.5 + 0.5).
struct ViewportTransform {
    int x = 0, y = 0, width = 1, height = 1;
    double scale_x = 0, scale_y = 0, offset_x = 0, offset_y = 0;
    double near = 0, depth_scale = 1;

    static ViewportTransform make(int x, int y, int width, int height, float min_depth,
                                  float max_depth) {
        const double half_w = double(width) * double(kSubPixelScale / 2);
        const double half_h = double(height) * double(kSubPixelScale / 2);
        return {x,
                y,
                width,
                height,
                half_w,
                half_h,
                half_w + double(x) * kSubPixelScale,
                half_h + double(y) * kSubPixelScale,
                double(min_depth),
                double(max_depth) - double(min_depth)};
    }
};

// The range a fragment's depth is clamped to before the depth test: [0, 1], or with depth clamp
// the depth range [min(n, f), max(n, f)].
struct DepthBounds {
    float min = 0.0f, max = 1.0f;
};

struct TargetShape {
    int width, height;
    ClipSpace space;     // the guard band around the viewport, and the planes that clip
    PixelRect drawable;  // the pixels the draw may write: target, viewport and scissor
    ViewportTransform viewport;
    PolygonOffset polygon_offset;
    DepthBounds fragment_depth;
    int samples = 1;  // a pixel's (1 or kMultisampleCount, image.h)
    // How far (in 1/256 pixel) a pixel's samples lie from its centre along each axis, at most:
    // 0 with one sample, 96 with the four standard ones. A triangle's box holds the pixels with
    // a sample in its corners' bounds, and bounds over a rectangle of pixels reach this far.
    int sample_reach = 0;
    // Which of the samples a draw writes (DrawState::sample_mask; every one with one sample).
    uint32_t sample_mask = 1;

    // A draw's shape on a width x height target of `samples` samples a pixel.
    static TargetShape for_draw(int width, int height, const DrawState& state, int samples = 1);
};

// A window depth from double: rounded to float, saturating at the float range rather than
// overflowing to inf (with depth clamp z_ndc has no bound, and an infinite corner depth would
// make the face's depth plane NaN).
inline float window_depth(double z) {
    constexpr double kFloatMax = double(std::numeric_limits<float>::max());
    return float(std::clamp(z, -kFloatMax, kFloatMax));
}

// A triangle's box of at most kSmallBoxPixels x kSmallBoxPixels pixels with one sample each (no
// sample reach). Setup keeps a triangle of such a box only when it covers one of those pixel
// centres (setup_triangle, and cull_and_bound in lanes): in a dense mesh most triangles are this
// small and many fall between centres (slivers most of all), and culled in setup they cost no
// face, bin entry or rasterization.
inline constexpr int kSmallBoxPixels = 3;
inline bool is_small_box(int min_x, int min_y, int max_x, int max_y, int sample_reach) {
    return sample_reach == 0 && max_x - min_x < kSmallBoxPixels && max_y - min_y < kSmallBoxPixels;
}

// A vertex after the perspective divide and viewport transform.
struct WindowVertex {
    int32_t x, y;  // window position in 1/256 pixel, row 0 on top, y growing downward
    float z;       // window depth, z_ndc * 0.5 + 0.5 (within +-FLT_MAX: with depth clamp
                   // z_ndc is unbounded)
    float q;       // 1 / w_clip, for perspective-correct interpolation (inf for w < 2^-128:
                   // coverage is unaffected, but such a vertex's varyings do not fit float)
};

// E(X, Y) = a X + b Y + c at a fixed-point sample position (X, Y). E is positive inside, zero on
// the edge; the sample is covered when E + bias >= 0, where bias is -1 for edges that are not
// top or left edges, so that a sample exactly on a shared edge belongs to exactly one triangle.
//
// Range: post-clip coordinates lie within +-2^22 (the guard band), so a and b are below 2^23 in
// magnitude and c below 2^46: 64-bit arithmetic never overflows.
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

// What setup needs of one shaded vertex, computed once per vertex (the vertex stage keeps it in
// its cache beside the vertex, so a vertex shared by several triangles is classified once).
struct VertexClass {
    static constexpr uint8_t kInvalid = 0x80;  // a NaN or infinite position component
    uint8_t outcode;  // bit i: outside clip plane i (-x, +x, -y, +y, near, far); or kInvalid
    bool positive_w;  // w > 0
    // The viewport transform, when the vertex is inside every plane with w > 0: what the
    // triangle's setup uses unless clipping makes new vertices.
    WindowVertex window;
};

// classify_vertex (kernel/vertex_class.h) computes it.

// The common case of setup_primitive, for a triangle whose three corners are inside every clip
// plane with w > 0 (each class's outcode is 0 and positive_w is set: is_inside): sets it up from
// the corners' window positions alone, no vertex needed. Returns whether it is to be rasterized
// (setup.order then says which corner each setup.v[i] is), counting it in `stats` as
// setup_primitive would (triangles_rasterized, or triangles_culled when culled by facing, of zero
// area or covering no pixel centre of the target).
bool setup_inside_triangle(const VertexClass* const (&vertex_class)[3], CullMode cull,
                           const TargetShape& target, DrawStats& stats, TriangleSetup& setup);
inline bool is_inside(const VertexClass& c) { return c.outcode == 0 && c.positive_w; }
// (finish_inside_triangle, kernel/triangle_edges.h: the rest of it for a triangle whose area and
// box cull_and_bound computed in lanes.)

// One triangle to rasterize: its setup, and the clip vertex (varyings included) of each
// setup.v[i], pointing into the corners or the clipper's polygon.
struct SetUpTriangle {
    TriangleSetup setup;
    const ClipVertex* v[3];
};

// Sets up the triangle of the three shaded corners: writes the triangles to rasterize to `out`
// (none when it is invalid, culled or outside; several when clipping cut it into a polygon) and
// returns their number, counting it in `stats` (triangles_invalid / culled / clipped /
// rasterized). `polygon` is scratch space for clipping that `out` may point into.
int setup_primitive(const ClipVertex (&corner)[3], int varying_count, CullMode cull,
                    const TargetShape& target, std::array<ClipVertex, kMaxClippedVertices>& polygon,
                    DrawStats& stats, SetUpTriangle (&out)[kMaxSetUpTriangles]);
// The same, with the corners already classified (classify_vertex of each corner's position):
// the same triangles, the same counts.
int setup_primitive(const ClipVertex (&corner)[3], const VertexClass* const (&vertex_class)[3],
                    int varying_count, CullMode cull, const TargetShape& target,
                    std::array<ClipVertex, kMaxClippedVertices>& polygon, DrawStats& stats,
                    SetUpTriangle (&out)[kMaxSetUpTriangles]);

// A line or a point set up to rasterize. Which pixels it covers: those of `pixels` (exact, and
// within the drawable rectangle) whose centres pass the three edges (for an x-major line the
// band of one pixel per column; a point's square is `pixels` alone). How it is interpolated:
// `shading`, a triangle whose planes vary along the line and not across it (corners a, b and a
// moved across the line, with a's depth, 1/w and varyings); its box is `pixels`.
struct LineSetup {
    EdgeFunction edge[3];
    PixelRect pixels;
    TriangleSetup shading;
};

// One line or point to rasterize, and the clip vertex (varyings included) of each shading.v[i],
// pointing into the ends or the clipper's copies.
struct SetUpLine {
    LineSetup setup;
    const ClipVertex* v[3];
};

// Sets up the line between two shaded ends (NaN check, clipping at the guard band and, unless
// depth clamp, the near and far planes, snapping, the diamond-exit rule: Primitive, draw.h).
// Returns whether it covers a pixel, counting it in `stats` as setup_primitive counts a triangle.
// `clipped` is scratch space `out` may point into.
bool setup_line(const ClipVertex (&end)[2], const VertexClass* const (&vertex_class)[2],
                int varying_count, const TargetShape& target, std::array<ClipVertex, 2>& clipped,
                DrawStats& stats, SetUpLine& out);
// The same, classifying the ends itself.
bool setup_line(const ClipVertex (&end)[2], int varying_count, const TargetShape& target,
                std::array<ClipVertex, 2>& clipped, DrawStats& stats, SetUpLine& out);
// Sets up a point of `size` pixels: dropped (counted culled) when its vertex is outside the view
// volume (x, y within +-w; z too unless depth clamp), as OpenGL clips points.
bool setup_point(const ClipVertex& vertex, const VertexClass& vertex_class, float size,
                 const TargetShape& target, DrawStats& stats, SetUpLine& out);
bool setup_point(const ClipVertex& vertex, float size, const TargetShape& target, DrawStats& stats,
                 SetUpLine& out);

// The indices (positions in the index buffer) of primitive `p`'s vertices for a line or point
// draw of `index_count` indices: first and second (the same for a point).
inline void primitive_vertices(Primitive primitive, size_t p, size_t index_count, size_t& first,
                               size_t& second) {
    switch (primitive) {
        case Primitive::lines:
            first = 2 * p, second = 2 * p + 1;
            return;
        case Primitive::line_strip:
            first = p, second = p + 1;
            return;
        case Primitive::line_loop:
            first = p, second = p + 1 == index_count ? 0 : p + 1;
            return;
        default:
            first = second = p;
            return;
    }
}

}  // namespace tessera::detail
