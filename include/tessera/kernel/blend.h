// Blending on lanes (BlendState, draw.h): the fragment stage's colour write when a draw blends.
// Any factors and ops run through one loop without a branch on them: each factor is
// base + scale * (one of S, As, D, Ad, min(As, 1 - Ad)), the one an index made once a tile
// picks, and each op weights of 0 and +-1 on the two weighted terms, min(S, D) and max(S, D).
// (Picking with lane masks measured slower, 39 against 31 ns a group of 16 lanes: a mask
// register reloaded from memory per pick.)
// With bases and scales of 0, 1 and -1, every value is bit for bit the one OpenGL's table
// names, so the result is the reference pipeline's (blend_rgba8, reference.h) exactly.
#pragma once

#include <array>

#include "tessera/draw.h"
#include "tessera/kernel/stage_io.h"
#include "tessera/simd/lanes.h"

namespace tessera::detail {

// How a draw that writes colour applies blend state `b`: as a plain write when blending stores
// the source unchanged (disabled, or one, zero, add for colour and alpha: the same bytes without
// reading the target); through Blender::blend<true> when every factor is one of the source
// alpha (zero, one, src_alpha, one_minus_src_alpha) and both ops add; else the general blend.
inline ColorMode blend_color_mode(const BlendState& b) {
    const auto passes_source = [](BlendFactor src, BlendFactor dst, BlendOp op) {
        return src == BlendFactor::one && dst == BlendFactor::zero && op == BlendOp::add;
    };
    if (!b.enabled || (passes_source(b.src_color, b.dst_color, b.color_op) &&
                       passes_source(b.src_alpha, b.dst_alpha, b.alpha_op)))
        return ColorMode::write;
    const auto by_source_alpha = [](BlendFactor f) {
        return f == BlendFactor::zero || f == BlendFactor::one || f == BlendFactor::src_alpha ||
               f == BlendFactor::one_minus_src_alpha;
    };
    const bool source_alpha = by_source_alpha(b.src_color) && by_source_alpha(b.dst_color) &&
                              by_source_alpha(b.src_alpha) && by_source_alpha(b.dst_alpha) &&
                              b.color_op == BlendOp::add && b.alpha_op == BlendOp::add;
    return source_alpha ? ColorMode::blend_by_source_alpha : ColorMode::blend;
}

// The same for a shader's colour outputs (several targets, or float ones): a plain write when no
// target blends (an RGBA8 one as above; a float one only when disabled, as one/zero/add still
// turns an infinite destination into a NaN there), else the general blend, which applies each
// target's own state.
inline ColorMode blend_color_mode(const ColorOutputs& outputs, const DrawState& state) {
    if (outputs.count == 1 && outputs.formats[0] == ColorFormat::rgba8)
        return blend_color_mode(state.blend);
    for (int t = 0; t < outputs.count; ++t) {
        const BlendState& b = state.blend_of(t);
        const bool blends = outputs.formats[size_t(t)] == ColorFormat::rgba8
                                ? blend_color_mode(b) != ColorMode::write
                                : b.enabled;
        if (blends) return ColorMode::blend;
    }
    return ColorMode::write;
}

// Compiled once per lane width (lanes.h): each width's kernels are distinct functions.
inline namespace TESSERA_KERNEL_NAMESPACE {

// [0, 1] with a NaN as 0 (max returns its second operand for a NaN), as clamp_unit.
template <int N>
inline Float<N> clamp_unit(Float<N> c) {
    return min(max(c, Float<N>(0.0f)), Float<N>(1.0f));
}

template <int N>
class Blender {
    using F = Float<N>;

  public:
    explicit Blender(const BlendState& b) {
        for (int i = 0; i < 4; ++i) {
            const bool alpha = i == 3;
            src_[i] = factor(alpha ? b.src_alpha : b.src_color, i, b.constant);
            dst_[i] = factor(alpha ? b.dst_alpha : b.dst_color, i, b.constant);
            const BlendOp op = alpha ? b.alpha_op : b.color_op;
            const bool weighs = op != BlendOp::min && op != BlendOp::max;
            src_sign_[i] = F(!weighs ? 0.0f : op == BlendOp::reverse_subtract ? -1.0f : 1.0f);
            dst_sign_[i] = F(!weighs ? 0.0f : op == BlendOp::subtract ? -1.0f : 1.0f);
            takes_min_[i] = F(op == BlendOp::min ? 1.0f : 0.0f);
            takes_max_[i] = F(op == BlendOp::max ? 1.0f : 0.0f);
        }
    }

    // The packed RGBA8 colours to store for fragment colours `colour` over `stored`. With
    // kBySourceAlpha, every factor is zero, one, src_alpha or one_minus_src_alpha and both ops
    // add (blend_color_mode): a quarter of the general blend's work, the same values.
    template <bool kBySourceAlpha>
    Int<N> blend(const Vec4<F>& colour, Int<N> stored) const {
        if constexpr (kBySourceAlpha) {
            const F alpha = clamp_unit(colour.w);
            Int<N> packed(0);
            for (int i = 0; i < 4; ++i) {
                const F s = clamp_unit(colour[i]), d = destination(stored, i);
                const F ws = s * (src_[i].base + src_[i].scale * alpha);
                const F wd = d * (dst_[i].base + dst_[i].scale * alpha);
                packed = packed | to_unorm8(ws + wd, i);
            }
            return packed;
        }
        // What factors read, by Source: the four source channels, the four destination
        // channels, min(As, 1 - Ad). Each factor loads its own from here.
        alignas(64) F value[9];
        for (int i = 0; i < 4; ++i) {
            value[i] = clamp_unit(colour[i]);
            value[4 + i] = destination(stored, i);
        }
        value[8] = min(value[3], F(1.0f) - value[7]);
        Int<N> packed(0);
        for (int i = 0; i < 4; ++i) {
            const F s = value[i], d = value[4 + i];
            const F ws = s * (src_[i].base + src_[i].scale * value[src_[i].source]);
            const F wd = d * (dst_[i].base + dst_[i].scale * value[dst_[i].source]);
            // With weights of 0 and +-1 every term is exact, so the sum is the op's own value.
            const F r = (ws * src_sign_[i] + wd * dst_sign_[i]) + min(s, d) * takes_min_[i] +
                        max(s, d) * takes_max_[i];
            packed = packed | to_unorm8(r, i);
        }
        return packed;
    }

  private:
    // Channel i of the stored colours, as stored byte / 255.
    static F destination(Int<N> stored, int i) {
        return to_float(shift_right_logical(stored, 8 * i) & Int<N>(255)) / F(255.0f);
    }

    // round(clamp(r, 0, 1) * 255), ties away from zero, in the bits of channel i.
    static Int<N> to_unorm8(F r, int i) {
        return round_half_away_to_int_nonnegative(clamp_unit(r) * F(255.0f)) << (8 * i);
    }

    // base + scale * value[source].
    struct Factor {
        F base, scale;
        int source;
    };

    // Indices into blend()'s values.
    static constexpr int source_colour(int i) { return i; }
    static constexpr int destination_colour(int i) { return 4 + i; }
    static constexpr int kSourceAlpha = 3, kDestinationAlpha = 7, kSaturate = 8;

    // Channel i's factor; the constant clamped as OpenGL clamps it for a normalized target.
    static Factor factor(BlendFactor f, int i, const vec4& constant) {
        const auto unit = [](float x) { return !(x > 0.0f) ? 0.0f : x > 1.0f ? 1.0f : x; };
        const float c = unit(constant[i]), ca = unit(constant.w);
        const auto make = [](float base, float scale, int source) {
            return Factor{F(base), F(scale), source};
        };
        switch (f) {
            case BlendFactor::zero:
                return make(0.0f, 0.0f, 0);
            case BlendFactor::one:
                return make(1.0f, 0.0f, 0);
            case BlendFactor::src_color:
                return make(0.0f, 1.0f, source_colour(i));
            case BlendFactor::one_minus_src_color:
                return make(1.0f, -1.0f, source_colour(i));
            case BlendFactor::dst_color:
                return make(0.0f, 1.0f, destination_colour(i));
            case BlendFactor::one_minus_dst_color:
                return make(1.0f, -1.0f, destination_colour(i));
            case BlendFactor::src_alpha:
                return make(0.0f, 1.0f, kSourceAlpha);
            case BlendFactor::one_minus_src_alpha:
                return make(1.0f, -1.0f, kSourceAlpha);
            case BlendFactor::dst_alpha:
                return make(0.0f, 1.0f, kDestinationAlpha);
            case BlendFactor::one_minus_dst_alpha:
                return make(1.0f, -1.0f, kDestinationAlpha);
            case BlendFactor::constant_color:
                return make(c, 0.0f, 0);
            case BlendFactor::one_minus_constant_color:
                return make(1.0f - c, 0.0f, 0);
            case BlendFactor::constant_alpha:
                return make(ca, 0.0f, 0);
            case BlendFactor::one_minus_constant_alpha:
                return make(1.0f - ca, 0.0f, 0);
            case BlendFactor::src_alpha_saturate:
                return i == 3 ? make(1.0f, 0.0f, 0) : make(0.0f, 1.0f, kSaturate);
        }
        return make(0.0f, 0.0f, 0);
    }

    std::array<Factor, 4> src_, dst_;
    // Weights of the two weighted terms, of min(S, D) and of max(S, D): the op.
    std::array<F, 4> src_sign_, dst_sign_, takes_min_, takes_max_;
};

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
