// What a draw call is given besides its shader: the index buffer and the fixed-function state.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <ranges>
#include <span>
#include <type_traits>

#include "tessera/color_format.h"
#include "tessera/math/vec.h"

namespace tessera {

// Counter-clockwise (as seen in the picture) triangles are front faces.
enum class CullMode { none, back, front };

// OpenGL's comparison functions. The depth test passes when `fragment_depth FUNC stored_depth`,
// the stencil test when `(reference & read_mask) FUNC (stored & read_mask)`.
enum class CompareFunc { never, less, lequal, equal, greater, gequal, notequal, always };
using DepthFunc = CompareFunc;

// OpenGL's blend equations (glBlendEquationSeparate): how the weighted source (the fragment's
// colour) and destination (the stored colour) combine. min and max ignore the factors.
enum class BlendOp { add, subtract, reverse_subtract, min, max };

// OpenGL's blend factors (glBlendFuncSeparate). src_alpha_saturate is min(As, 1 - Ad) for red,
// green and blue and 1 for alpha; the constant ones read BlendState::constant.
enum class BlendFactor {
    zero,
    one,
    src_color,
    one_minus_src_color,
    dst_color,
    one_minus_dst_color,
    src_alpha,
    one_minus_src_alpha,
    dst_alpha,
    one_minus_dst_alpha,
    constant_color,
    one_minus_constant_color,
    constant_alpha,
    one_minus_constant_alpha,
    src_alpha_saturate,
};

// Blending into the RGBA8 colour target, as OpenGL blends into an 8-bit normalized one: the
// source colour, the destination (stored byte / 255), the constant and the factors each
// clamped to [0, 1] (a NaN as 0), then per channel
//   add: S * Fs + D * Fd   subtract: S * Fs - D * Fd   reverse_subtract: D * Fd - S * Fs
//   min: min(S, D)         max: max(S, D)
// in float, and the result stored as round(clamp(result, 0, 1) * 255). Red, green and blue use
// the colour factors and op, alpha the alpha ones. Disabled, the fragment's colour is stored.
//
// Into a float target (FloatImage) nothing is clamped, as OpenGL blends into a floating-point
// one: S, D (the stored texel as it reads, an R32F one as (r, 0, 0, 1)), the constant and the
// result are used as they are, and the result stored as the target stores (RGBA16F rounds it to a
// half). min(S, D) is D when D < S, else S, and max(S, D) is D when S < D, else S (for a NaN: S),
// src_alpha_saturate min(As, 1 - Ad) likewise.
struct BlendState {
    bool enabled = false;
    BlendFactor src_color = BlendFactor::one;
    BlendFactor dst_color = BlendFactor::zero;
    BlendOp color_op = BlendOp::add;
    BlendFactor src_alpha = BlendFactor::one;
    BlendFactor dst_alpha = BlendFactor::zero;
    BlendOp alpha_op = BlendOp::add;
    vec4 constant = vec4(0.0f, 0.0f, 0.0f, 0.0f);  // glBlendColor

    // Straight (not premultiplied) alpha, "over": colour S * As + D * (1 - As), alpha
    // As + Ad * (1 - As).
    static constexpr BlendState alpha();
    // Premultiplied alpha, "over": S + D * (1 - As) for colour and alpha.
    static constexpr BlendState premultiplied_alpha();
    // Additive: S + D for colour and alpha.
    static constexpr BlendState additive();
};

constexpr BlendState BlendState::alpha() {
    BlendState b;
    b.enabled = true;
    b.src_color = BlendFactor::src_alpha;
    b.dst_color = BlendFactor::one_minus_src_alpha;
    b.src_alpha = BlendFactor::one;
    b.dst_alpha = BlendFactor::one_minus_src_alpha;
    return b;
}

constexpr BlendState BlendState::premultiplied_alpha() {
    BlendState b;
    b.enabled = true;
    b.dst_color = BlendFactor::one_minus_src_alpha;
    b.dst_alpha = BlendFactor::one_minus_src_alpha;
    return b;
}

constexpr BlendState BlendState::additive() {
    BlendState b;
    b.enabled = true;
    b.dst_color = BlendFactor::one;
    b.dst_alpha = BlendFactor::one;
    return b;
}

// OpenGL's scissor test (glScissor): when enabled, only the pixels (px, py) with
// x <= px < x + width and y <= py < y + height are drawn. In the target's pixels, row 0 at the
// top (this library's window convention; OpenGL counts rows from the bottom). The rectangle may
// reach beyond the target; an empty one draws nothing.
struct Scissor {
    bool enabled = false;
    int x = 0, y = 0;
    int width = 0, height = 0;  // not negative
};

// OpenGL's viewport and depth range (glViewport, glDepthRange): where normalized device
// coordinates land in the target,
//   x_w = x + (x_ndc + 1) / 2 * width,   y_w = y + (1 - y_ndc) / 2 * height  (row 0 at the top),
//   z_w = min_depth + (max_depth - min_depth) * (z_ndc + 1) / 2,
// and nothing is drawn outside it. 0 x 0 (the default) is the whole target. Otherwise width
// and height are 1 to 8192 and the rectangle lies within [-8192, 8192] on both axes (it may
// reach beyond the target); depths are clamped to [0, 1], as OpenGL does.
struct Viewport {
    int x = 0, y = 0;
    int width = 0, height = 0;
    float min_depth = 0.0f, max_depth = 1.0f;
};

// OpenGL's polygon offset (glPolygonOffset with GL_POLYGON_OFFSET_FILL): every fragment of a
// face has o = m * factor + r * units added to its depth before the depth test, m the larger of
// the face's window-space depth slopes |dz/dx| and |dz/dy|, r = 2^(e - 23) for a float depth
// target, e the exponent of the face's largest vertex depth; then the depth is clamped to
// [0, 1]. Negative values pull a decal in front of the surface it lies on. Finite values only.
struct PolygonOffset {
    float factor = 0.0f;
    float units = 0.0f;
};

// OpenGL's stencil operations (glStencilOp) on the stored 8-bit value s: keep s, 0, the
// reference, s + 1 saturating at 255 (increment) or wrapping to 0, s - 1 saturating at 0
// (decrement) or wrapping to 255, and ~s.
enum class StencilOp {
    keep,
    zero,
    replace,
    increment,
    increment_wrap,
    decrement,
    decrement_wrap,
    invert,
};

// The stencil test and update of one facing (glStencilFuncSeparate, glStencilOpSeparate,
// glStencilMaskSeparate). The test passes when (reference & read_mask) func
// (stored & read_mask). A fragment that fails it takes stencil_fail; one that passes it and
// fails the depth test depth_fail; one that passes both, pass. The op's result r is stored as
// (stored & ~write_mask) | (r & write_mask). A fragment its shader discards changes nothing
// (the shader runs on every fragment whose stencil value an op would change).
struct StencilFace {
    CompareFunc func = CompareFunc::always;
    uint8_t reference = 0;
    uint8_t read_mask = 0xff;
    uint8_t write_mask = 0xff;
    StencilOp stencil_fail = StencilOp::keep;
    StencilOp depth_fail = StencilOp::keep;
    StencilOp pass = StencilOp::keep;
};

// OpenGL's stencil test (GL_STENCIL_TEST), after the scissor test and before the depth test,
// front and back faces with their own state (counter-clockwise in the picture is front). Only
// with a stencil image in the Framebuffer: without one every fragment passes, as in OpenGL.
struct StencilState {
    bool enabled = false;
    StencilFace front, back;
};

// What the index buffer's indices make (OpenGL's glDrawElements modes):
//   triangles   three indices a triangle;
//   lines       two a line (GL_LINES);
//   line_strip  a line from each index to the next (n - 1 lines; none under two indices);
//   line_loop   the strip and a line from the last index back to the first (n lines);
//   points      one a point (GL_POINTS).
// Lines are one pixel wide, rasterized by OpenGL's diamond-exit rule: a line from a to b makes
// the fragments of the pixels whose diamond |x - x_c| + |y - y_c| < 1/2 (x_c, y_c the pixel's
// centre) it crosses, except the one holding b, so a strip draws each shared vertex's pixel once.
// An endpoint on a diamond's border, or a line through its corner, counts as if both endpoints
// were moved left by a vanishing e and up by e^2 (OpenGL's perturbed endpoints (x, y) - (e, e^2)
// in the picture's coordinates, whose y grows downwards: a line midway between two columns
// belongs to the left one, midway between two rows to the upper one). Points
// are squares of DrawState::point_size pixels centred on the vertex: the pixels whose centres lie
// in it, a centre on its left or top side counted in and on its right or bottom side out (the
// top-left rule of triangles). Varyings of a line are interpolated perspective-correctly along it
// (OpenGL's t: the pixel centre projected onto the line), depth linearly; a point's are its
// vertex's. Lines and points are front-facing, never culled, and take no polygon offset.
enum class Primitive { triangles, lines, line_strip, line_loop, points };

// Primitives the draw makes of `index_count` indices.
constexpr size_t primitive_count(Primitive p, size_t index_count) {
    switch (p) {
        case Primitive::triangles:
            return index_count / 3;
        case Primitive::lines:
            return index_count / 2;
        case Primitive::line_strip:
            return index_count < 2 ? 0 : index_count - 1;
        case Primitive::line_loop:
            return index_count < 2 ? 0 : index_count;
        case Primitive::points:
            return index_count;
    }
    return 0;
}

constexpr bool is_line(Primitive p) {
    return p == Primitive::lines || p == Primitive::line_strip || p == Primitive::line_loop;
}

// On a multisampled target (4-sample colour and depth images: image.h), a triangle covers the
// samples of each pixel that the fill rule puts inside it at kSamplePositions, and each covered
// sample is tested (stencil aside: a stencil image needs one sample) with the face's depth at
// that sample against its own stored depth. The fragment shader runs once per pixel and face,
// at the pixel centre (position, varyings and in.depth there, even outside the face), when one
// of the pixel's samples passes; its colour is written, or blended with each sample's stored
// colour, into every sample that passed, with that sample's depth. Lines and points cover all
// four samples of the pixels they cover, with the centre's depth. DrawState applies unchanged;
// sample_mask turns samples off.
struct DrawState {
    Primitive primitive = Primitive::triangles;
    float point_size = 1.0f;  // glPointSize: the side of a point's square, (0, 1024] pixels
    CullMode cull = CullMode::back;
    DepthFunc depth_func = DepthFunc::less;
    bool depth_write = true;  // passing fragments store their depth (ALWAYS + no write = no test)
    bool color_write = true;
    // After the depth test, when colour is written: every colour target's blending, target 0's
    // alone with independent_blend.
    BlendState blend;
    // Direct3D's IndependentBlendEnable (OpenGL's glBlendFunci): colour target i >= 1 blends by
    // other_blend[i - 1] instead.
    bool independent_blend = false;
    std::array<BlendState, kMaxColorTargets - 1> other_blend{};
    Scissor scissor;
    Viewport viewport;
    PolygonOffset polygon_offset;
    // OpenGL's depth clamp (GL_DEPTH_CLAMP): faces are not clipped at the near and far planes,
    // and every fragment's depth is clamped to the depth range [min(n, f), max(n, f)] (Viewport)
    // before the depth test, so geometry in front of the near plane or beyond the far one is
    // drawn at the range's end instead of cut away (shadow volumes, shadow maps of casters
    // behind the light's near plane). Off, depths are clamped to [0, 1] as before.
    bool depth_clamp = false;
    StencilState stencil;
    // OpenGL's sample mask (glSampleMaski) on multisampled targets: bit s enables sample s
    // (kSamplePositions, image.h); a sample whose bit is 0 is neither tested nor written, as if
    // uncovered. Targets of one sample ignore it.
    uint32_t sample_mask = ~0u;

    const BlendState& blend_of(int target) const {
        return independent_blend && target > 0 ? other_blend[size_t(target - 1)] : blend;
    }
};

// An instanced draw's instances (OpenGL's glDrawElementsInstancedBaseInstance): every triangle
// of the draw is drawn once per instance, instance first + i after all of instance
// first + i - 1's, with the vertex shader given the instance's index (vertex(v, instance)).
// count 0 draws nothing; first + count must fit in 32 bits.
struct Instances {
    uint32_t count = 1;
    uint32_t first = 0;
};

enum class IndexType { u16, u32 };

// An index buffer (three indices a triangle, or as DrawState::primitive says), u16 or u32, from
// any contiguous range of them
// (a std::vector, std::array, std::span, C array); it refers to the range's memory, which must
// outlive the draw (for Pipeline::submit, until finish()).
class Indices {
  public:
    Indices(std::span<const uint16_t> indices)
        : data_(indices.data()), count_(indices.size()), type_(IndexType::u16) {}
    Indices(std::span<const uint32_t> indices)
        : data_(indices.data()), count_(indices.size()), type_(IndexType::u32) {}
    // A temporary container is fine for draw() (it lives until the call returns), never for
    // Pipeline::submit.
    template <std::ranges::contiguous_range R>
    requires std::ranges::sized_range<R> &&
        (std::same_as<std::remove_cv_t<std::ranges::range_value_t<R>>, uint16_t> ||
         std::same_as<std::remove_cv_t<std::ranges::range_value_t<R>>, uint32_t>)
            Indices(R&& indices)
        : Indices(std::span<const std::remove_cv_t<std::ranges::range_value_t<R>>>(
              std::ranges::data(indices), std::ranges::size(indices))) {}

    size_t size() const { return count_; }
    IndexType type() const { return type_; }
    // The first index: size() of them, uint16_t or uint32_t as type() says.
    const void* data() const { return data_; }
    uint32_t operator[](size_t i) const {
        return type_ == IndexType::u16 ? static_cast<const uint16_t*>(data_)[i]
                                       : static_cast<const uint32_t*>(data_)[i];
    }

  private:
    const void* data_;
    size_t count_;
    IndexType type_;
};

// Counters of one draw. The triangle counters count the draw's primitives: its lines or points
// when it draws those.
struct DrawStats {
    uint64_t triangles_in = 0;          // primitive_count, times the instance count
    uint64_t triangles_invalid = 0;     // a vertex position was NaN or infinite
    uint64_t triangles_culled = 0;      // back/front-face culled, outside the frustum, or zero area
    uint64_t triangles_clipped = 0;     // crossed a clip plane and were cut
    uint64_t triangles_rasterized = 0;  // after clipping (a clipped triangle may give several)
    uint64_t fragments_shaded = 0;      // covered pixels that passed the depth test
    uint64_t fragments_discarded = 0;

    DrawStats& operator+=(const DrawStats& o);
};

inline DrawStats& DrawStats::operator+=(const DrawStats& o) {
    triangles_in += o.triangles_in;
    triangles_invalid += o.triangles_invalid;
    triangles_culled += o.triangles_culled;
    triangles_clipped += o.triangles_clipped;
    triangles_rasterized += o.triangles_rasterized;
    fragments_shaded += o.fragments_shaded;
    fragments_discarded += o.fragments_discarded;
    return *this;
}

}  // namespace tessera
