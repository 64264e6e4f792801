// The reference pipeline: single-threaded, one triangle and one pixel at a time, no tiles, no
// caches, no SIMD. It is the oracle the fast pipeline is tested against, so it favours being
// obviously right over being fast: every pixel of the bounding box is tested with the exact
// 64-bit edge functions, and interpolation uses double-precision barycentrics.
//
// It shares with every pipeline only the pieces that define the picture: clipping and
// fixed-point setup (setup_primitive, kernel/primitive_setup.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/kernel/primitive_setup.h"
#include "tessera/kernel/stencil.h"
#include "tessera/kernel/validate_draw.h"
#include "tessera/shader.h"
#include "tessera/status.h"

namespace tessera {

// `a FUNC b`, for depths (floats: a NaN compares unordered) and stencil values alike.
template <class T>
bool compare_passes(CompareFunc f, T a, T b) {
    switch (f) {
        case CompareFunc::never:
            return false;
        case CompareFunc::less:
            return a < b;
        case CompareFunc::lequal:
            return a <= b;
        case CompareFunc::equal:
            return a == b;
        case CompareFunc::greater:
            return a > b;
        case CompareFunc::gequal:
            return a >= b;
        case CompareFunc::notequal:
            return a != b;
        case CompareFunc::always:
            return true;
    }
    return false;
}

inline bool depth_test_passes(DepthFunc f, float fragment, float stored) {
    return compare_passes(f, fragment, stored);
}

// The stencil test of one facing: (reference & read_mask) func (stored & read_mask).
inline bool stencil_test_passes(const StencilFace& face, uint8_t stored) {
    return compare_passes(face.func, face.reference & face.read_mask, stored & face.read_mask);
}

// What `op` makes of the stored value, before the write mask (glStencilOp's table).
inline uint8_t stencil_op_result(StencilOp op, uint8_t reference, uint8_t stored) {
    switch (op) {
        case StencilOp::keep:
            return stored;
        case StencilOp::zero:
            return 0;
        case StencilOp::replace:
            return reference;
        case StencilOp::increment:
            return stored == 255 ? 255 : uint8_t(stored + 1);
        case StencilOp::increment_wrap:
            return uint8_t(stored + 1);
        case StencilOp::decrement:
            return stored == 0 ? 0 : uint8_t(stored - 1);
        case StencilOp::decrement_wrap:
            return uint8_t(stored - 1);
        case StencilOp::invert:
            return uint8_t(~stored);
    }
    return stored;
}

// The stored value after `op`, through the face's write mask.
inline uint8_t stencil_update(const StencilFace& face, StencilOp op, uint8_t stored) {
    const uint8_t r = stencil_op_result(op, face.reference, stored);
    return uint8_t((stored & ~face.write_mask) | (r & face.write_mask));
}

namespace detail {

// [0, 1], a NaN as 0: what OpenGL does to blending's inputs for an 8-bit normalized target.
inline float clamp_unit(float c) { return !(c > 0.0f) ? 0.0f : c > 1.0f ? 1.0f : c; }

// One blend factor for channel `channel` (3 = alpha) of source s and destination d, each
// already clamped; OpenGL's table of glBlendFuncSeparate.
inline float blend_factor(BlendFactor f, int channel, const vec4& s, const vec4& d,
                          const vec4& constant) {
    switch (f) {
        case BlendFactor::zero:
            return 0.0f;
        case BlendFactor::one:
            return 1.0f;
        case BlendFactor::src_color:
            return s[channel];
        case BlendFactor::one_minus_src_color:
            return 1.0f - s[channel];
        case BlendFactor::dst_color:
            return d[channel];
        case BlendFactor::one_minus_dst_color:
            return 1.0f - d[channel];
        case BlendFactor::src_alpha:
            return s.w;
        case BlendFactor::one_minus_src_alpha:
            return 1.0f - s.w;
        case BlendFactor::dst_alpha:
            return d.w;
        case BlendFactor::one_minus_dst_alpha:
            return 1.0f - d.w;
        case BlendFactor::constant_color:
            return constant[channel];
        case BlendFactor::one_minus_constant_color:
            return 1.0f - constant[channel];
        case BlendFactor::constant_alpha:
            return constant.w;
        case BlendFactor::one_minus_constant_alpha:
            return 1.0f - constant.w;
        case BlendFactor::src_alpha_saturate:
            return channel == 3 ? 1.0f : std::min(s.w, 1.0f - d.w);
    }
    return 0.0f;
}

// The op on the weighted source ws and destination wd (min and max on the unweighted s and d:
// d when d < s, else s, and d when s < d, else s, as std::min and std::max).
inline float blend_op_result(BlendOp op, float ws, float wd, float s, float d) {
    switch (op) {
        case BlendOp::add:
            return ws + wd;
        case BlendOp::subtract:
            return ws - wd;
        case BlendOp::reverse_subtract:
            return wd - ws;
        case BlendOp::min:
            return d < s ? d : s;
        case BlendOp::max:
            return s < d ? d : s;
    }
    return ws + wd;
}

// The colour stored when `colour` is blended over `stored` (BlendState, draw.h).
inline Rgba8 blend_rgba8(const BlendState& b, const vec4& colour, Rgba8 stored) {
    const vec4 stored_unit =
        vec4(float(stored.r), float(stored.g), float(stored.b), float(stored.a)) / 255.0f;
    vec4 s, d, constant, result;
    for (int i = 0; i < 4; ++i) {
        s[i] = clamp_unit(colour[i]);
        d[i] = stored_unit[i];
        constant[i] = clamp_unit(b.constant[i]);
    }
    for (int i = 0; i < 4; ++i) {
        const bool alpha = i == 3;
        const float ws = s[i] * blend_factor(alpha ? b.src_alpha : b.src_color, i, s, d, constant);
        const float wd = d[i] * blend_factor(alpha ? b.dst_alpha : b.dst_color, i, s, d, constant);
        result[i] = blend_op_result(alpha ? b.alpha_op : b.color_op, ws, wd, s[i], d[i]);
    }
    return to_rgba8(result);
}

// The value stored when `colour` is blended over a float target's texel `stored` (as it reads):
// nothing clamped (BlendState, draw.h).
inline vec4 blend_float(const BlendState& b, const vec4& colour, const vec4& stored) {
    if (!b.enabled) return colour;
    const vec4& s = colour;
    const vec4& d = stored;
    vec4 result(0.0f);
    for (int i = 0; i < 4; ++i) {
        const bool alpha = i == 3;
        const float ws =
            s[i] * blend_factor(alpha ? b.src_alpha : b.src_color, i, s, d, b.constant);
        const float wd =
            d[i] * blend_factor(alpha ? b.dst_alpha : b.dst_color, i, s, d, b.constant);
        result[i] = blend_op_result(alpha ? b.alpha_op : b.color_op, ws, wd, s[i], d[i]);
    }
    return result;
}

// Shades the pixels of `box` whose centres the three `cover` edges cover, interpolating by the
// barycentrics of t (a triangle: its own edges and box; a line or point: LineSetup). On a
// multisampled target (shape.samples), `at_samples` (a triangle) tests the edges at each sample
// instead; otherwise (a line or point) a pixel whose centre is covered covers all its samples.
template <Shader S>
void reference_rasterize(const S& shader, const TriangleSetup& t, const EdgeFunction (&cover)[3],
                         const PixelRect& box, const ClipVertex* const v[3], const DrawState& state,
                         const TargetShape& shape, bool at_samples, const Framebuffer& target,
                         DrawStats& stats) {
    const DepthBounds& bounds = shape.fragment_depth;
    constexpr int K = S::varying_count;
    const double inv_area = 1.0 / double(t.area);

    // Screen-space gradients of v/w and 1/w, from the barycentrics' gradients: moving one pixel
    // moves the sample by kSubPixelScale fixed-point units.
    double dl_dx[3], dl_dy[3];
    for (int i = 0; i < 3; ++i) {
        dl_dx[i] = double(t.edge[i].a) * kSubPixelScale * inv_area;
        dl_dy[i] = double(t.edge[i].b) * kSubPixelScale * inv_area;
    }
    VaryingGradients<K> gradients;
    double dq_dx = 0, dq_dy = 0;
    for (int i = 0; i < 3; ++i) {
        dq_dx += dl_dx[i] * t.v[i].q;
        dq_dy += dl_dy[i] * t.v[i].q;
    }
    gradients.dq_dx = float(dq_dx);
    gradients.dq_dy = float(dq_dy);
    for (int j = 0; j < K; ++j) {
        double gx = 0, gy = 0;
        for (int i = 0; i < 3; ++i) {
            gx += dl_dx[i] * t.v[i].q * v[i]->varyings[j];
            gy += dl_dy[i] * t.v[i].q * v[i]->varyings[j];
        }
        gradients.dx[j] = float(gx);
        gradients.dy[j] = float(gy);
    }

    const bool use_depth = target.depth != nullptr;
    const bool use_stencil = state.stencil.enabled && target.stencil != nullptr;
    const StencilFace& stencil = t.front_facing ? state.stencil.front : state.stencil.back;
    const auto covered = [&](int64_t X, int64_t Y) {
        return cover[0].covers(X, Y) && cover[1].covers(X, Y) && cover[2].covers(X, Y);
    };
    // The depth at fixed-point (X, Y), clamped to the draw's bounds.
    const auto depth_at = [&](int64_t X, int64_t Y) {
        double l[3];
        for (int i = 0; i < 3; ++i) l[i] = double(t.edge[i].at(X, Y)) * inv_area;
        const double z = l[0] * t.v[0].z + l[1] * t.v[1].z + l[2] * t.v[2].z;
        const double lo = bounds.min, hi = bounds.max;
        return float(z < lo ? lo : z > hi ? hi : z);
    };
    // The shader at the centre (X, Y) of pixel (px, py); false when it discards.
    constexpr auto kFormats = color_formats_of<S>();
    using Colours = std::array<vec4, kFormats.size()>;
    const auto shade = [&](int px, int py, int64_t X, int64_t Y, float depth, Colours& colours) {
        double l[3];
        for (int i = 0; i < 3; ++i) l[i] = double(t.edge[i].at(X, Y)) * inv_area;
        const double q = l[0] * t.v[0].q + l[1] * t.v[1].q + l[2] * t.v[2].q;
        FragmentInput<1, K> in;
        in.position = {float(px) + 0.5f, float(py) + 0.5f};
        in.depth = depth;
        in.w = float(1.0 / q);
        for (int j = 0; j < K; ++j) {
            double p = 0;
            for (int i = 0; i < 3; ++i) p += l[i] * t.v[i].q * v[i]->varyings[j];
            in.varyings[j] = float(p / q);
        }
        in.gradients = &gradients;
        in.front_facing = t.front_facing;
        FragmentOutputOf<S, 1> out;
        shader.template fragment<1>(in, out);
        ++stats.fragments_shaded;
        if (out.discarded.v) {
            ++stats.fragments_discarded;
            return false;
        }
        for (size_t i = 0; i < kFormats.size(); ++i) {
            const Vec4<Float<1>>& c = out.target(int(i));
            colours[i] = vec4(c.x.v, c.y.v, c.z.v, c.w.v);
        }
        return true;
    };
    // Output i into colour target i at sample s of pixel (px, py).
    const auto write_colours = [&](int px, int py, int s, const Colours& colours) {
        if (!state.color_write) return;
        for (size_t i = 0; i < kFormats.size(); ++i) {
            const ColorTarget c = target.color_target(int(i));
            const BlendState& b = state.blend_of(int(i));
            if (ColorImage* image = c.rgba8()) {
                Rgba8& stored = image->sample_row(s, py)[px];
                stored = b.enabled ? blend_rgba8(b, colours[i], stored) : to_rgba8(colours[i]);
            } else if (FloatImage* image = c.floats()) {
                image->write(px, py, blend_float(b, colours[i], image->read(px, py, s)), s);
            }
        }
    };
    for (int py = box.min_y; py <= box.max_y; ++py) {
        for (int px = box.min_x; px <= box.max_x; ++px) {
            const int64_t X = int64_t(px) * kSubPixelScale + kPixelCentre;
            const int64_t Y = int64_t(py) * kSubPixelScale + kPixelCentre;
            if (shape.samples > 1) {
                // Each sample covered (and kept by the sample mask) is depth tested at its own
                // position against its own stored depth; the pixel is shaded once, at its
                // centre, if one passes, and the passing ones are written.
                bool passes[kMultisampleCount] = {};
                float depths[kMultisampleCount] = {};
                bool any = false;
                for (int s = 0; s < shape.samples; ++s) {
                    const int64_t sx = int64_t(px) * kSubPixelScale + kSamplePositions[s].x;
                    const int64_t sy = int64_t(py) * kSubPixelScale + kSamplePositions[s].y;
                    if (!((shape.sample_mask >> s) & 1u)) continue;
                    if (!(at_samples ? covered(sx, sy) : covered(X, Y))) continue;
                    // Lines and points: one depth, the centre's (the render contract's rule).
                    depths[s] = at_samples ? depth_at(sx, sy) : depth_at(X, Y);
                    passes[s] =
                        !use_depth || depth_test_passes(state.depth_func, depths[s],
                                                        target.depth->sample_row(s, py)[px]);
                    any = any || passes[s];
                }
                Colours colours;
                if (!any || !shade(px, py, X, Y, depth_at(X, Y), colours)) continue;
                for (int s = 0; s < shape.samples; ++s) {
                    if (!passes[s]) continue;
                    if (use_depth && state.depth_write)
                        target.depth->sample_row(s, py)[px] = depths[s];
                    write_colours(px, py, s, colours);
                }
                continue;
            }
            if (!covered(X, Y)) continue;
            const float depth = depth_at(X, Y);
            // Stencil test, then depth test. A fragment that fails either is shaded only when
            // its stencil op would change the stored value: a discard then leaves it alone.
            uint8_t* const stored_stencil = use_stencil ? &target.stencil->at(px, py) : nullptr;
            const bool stencil_passes =
                !use_stencil || stencil_test_passes(stencil, *stored_stencil);
            const bool passes =
                stencil_passes && (!use_depth || depth_test_passes(state.depth_func, depth,
                                                                   target.depth->at(px, py)));
            const StencilOp op = !stencil_passes ? stencil.stencil_fail
                                 : !passes       ? stencil.depth_fail
                                                 : stencil.pass;
            if (!passes && !(use_stencil && stencil_op_writes(op, stencil.write_mask))) continue;
            Colours colours;
            if (!shade(px, py, X, Y, depth, colours)) continue;
            if (use_stencil) *stored_stencil = stencil_update(stencil, op, *stored_stencil);
            if (!passes) continue;
            if (use_depth && state.depth_write) target.depth->at(px, py) = depth;
            write_colours(px, py, 0, colours);
        }
    }
}

template <Shader S>
void reference_rasterize(const S& shader, const TriangleSetup& t, const ClipVertex* const v[3],
                         const DrawState& state, const TargetShape& shape,
                         const Framebuffer& target, DrawStats& stats) {
    reference_rasterize(shader, t, t.edge, PixelRect{t.min_x, t.min_y, t.max_x, t.max_y}, v, state,
                        shape, true, target, stats);
}

template <Shader S>
ClipVertex reference_vertex(const S& shader, const typename S::Vertex& vertex, uint32_t instance) {
    const VertexOutput<S::varying_count> out = shade_vertex(shader, vertex, instance);
    ClipVertex v;
    v.position = out.position;
    for (int j = 0; j < S::varying_count; ++j) v.varyings[j] = out.varyings[j];
    return v;
}

// The lines or points of one instance of a draw.
template <Shader S>
void reference_lines_or_points(const S& shader, std::span<const typename S::Vertex> vertices,
                               const Indices& indices, uint32_t instance, const DrawState& state,
                               const TargetShape& shape, const Framebuffer& target,
                               DrawStats& stats) {
    constexpr int K = S::varying_count;
    const size_t count = primitive_count(state.primitive, indices.size());
    std::array<ClipVertex, 2> clipped;
    SetUpLine line;
    for (size_t p = 0; p < count; ++p) {
        size_t first = 0, second = 0;
        primitive_vertices(state.primitive, p, indices.size(), first, second);
        ClipVertex end[2];
        end[0] = reference_vertex(shader, vertices[indices[first]], instance);
        bool drawn = false;
        if (state.primitive == Primitive::points) {
            drawn = setup_point(end[0], state.point_size, shape, stats, line);
        } else {
            end[1] = reference_vertex(shader, vertices[indices[second]], instance);
            drawn = setup_line(end, K, shape, clipped, stats, line);
        }
        if (drawn)
            reference_rasterize(shader, line.setup.shading, line.setup.edge, line.setup.pixels,
                                line.v, state, shape, false, target, stats);
    }
}

}  // namespace detail

namespace reference {

// Draws a triangle list: `indices` picks three vertices per triangle from `vertices` (or two a
// line, one a point: DrawState::primitive).
// Errors (nothing is drawn): index count not a multiple of 3 (2 for lines), an index >=
// vertices.size(), no target, targets of different sizes or sample counts, colour targets that
// are not the shader's outputs (Framebuffer, image.h: a declared one missing or of another
// format, one it does not write, an image twice), or a DrawState field outside its enumeration
// (invalid_argument or mismatch, naming the target or field). Triangles with a NaN or infinite
// position are dropped and counted in DrawStats::triangles_invalid.
//
// With `instances`, every triangle is drawn once per instance, in instance order, the vertex
// shader given the instance's index (Instances, shader.h).
template <Shader S>
Result<DrawStats> draw(const S& shader, std::span<const typename S::Vertex> vertices,
                       Indices indices, Instances instances, const DrawState& state,
                       const Framebuffer& target) {
    using namespace detail;
    constexpr int K = S::varying_count;
    int width = 0, height = 0;
    if (Status s = validate_draw(vertices.size(), indices, instances, state, color_outputs_of<S>(),
                                 target, width, height);
        !s.ok())
        return s;

    const TargetShape shape = TargetShape::for_draw(width, height, state, target_samples(target));
    DrawStats stats;
    stats.triangles_in = primitive_count(state.primitive, indices.size()) * instances.count;
    if (state.primitive != Primitive::triangles) {
        for (uint32_t n = 0; n < instances.count; ++n)
            reference_lines_or_points(shader, vertices, indices, instances.first + n, state, shape,
                                      target, stats);
        return stats;
    }
    std::array<ClipVertex, kMaxClippedVertices> polygon;
    SetUpTriangle triangles[kMaxSetUpTriangles];

    for (uint32_t n = 0; n < instances.count; ++n) {
        const uint32_t instance = instances.first + n;
        for (size_t t = 0; t < indices.size(); t += 3) {
            ClipVertex corner[3];
            for (int i = 0; i < 3; ++i)
                corner[i] = reference_vertex(shader, vertices[indices[t + i]], instance);
            const int count =
                setup_primitive(corner, K, state.cull, shape, polygon, stats, triangles);
            for (int k = 0; k < count; ++k)
                reference_rasterize(shader, triangles[k].setup, triangles[k].v, state, shape,
                                    target, stats);
        }
    }
    return stats;
}

template <Shader S>
Result<DrawStats> draw(const S& shader, std::span<const typename S::Vertex> vertices,
                       Indices indices, const DrawState& state, const Framebuffer& target) {
    return draw(shader, vertices, indices, Instances{}, state, target);
}

}  // namespace reference
}  // namespace tessera
