// Blending on lanes (BlendState, draw.h): the fragment stage's colour write when a draw blends.
// Any factors and ops run through one loop without a branch on them: each factor is
// base + scale * (one of S, As, D, Ad, min(As, 1 - Ad)), picked by uniform lane masks made
// once a tile, and each op a sign on the two weighted terms or a pick of min or max. With
// bases and scales of 0, 1 and -1, every value is bit for bit the one OpenGL's table names,
// so the result is the reference pipeline's (blend_rgba8, reference.h) exactly.
#pragma once

#include <array>

#include "tessera/draw.h"
#include "tessera/simd/lanes.h"

namespace tessera::detail {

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
            src_sign_[i] = F(op == BlendOp::reverse_subtract ? -1.0f : 1.0f);
            dst_sign_[i] = F(op == BlendOp::subtract ? -1.0f : 1.0f);
            takes_min_[i] = Mask<N>(op == BlendOp::min);
            takes_max_[i] = Mask<N>(op == BlendOp::max);
        }
    }

    // The packed RGBA8 colours to store for fragment colours `colour` over `stored`.
    Int<N> blend(const Vec4<F>& colour, Int<N> stored) const {
        Vec4<F> s, d;
        for (int i = 0; i < 4; ++i) {
            s[i] = clamp_unit(colour[i]);
            d[i] = to_float(shift_right_logical(stored, 8 * i) & Int<N>(255)) / F(255.0f);
        }
        const F saturate = min(s.w, F(1.0f) - d.w);
        Int<N> packed(0);
        for (int i = 0; i < 4; ++i) {
            const F ws = s[i] * src_[i].value(s[i], s.w, d[i], d.w, saturate);
            const F wd = d[i] * dst_[i].value(s[i], s.w, d[i], d.w, saturate);
            const F weighted = ws * src_sign_[i] + wd * dst_sign_[i];
            const F r = select(takes_min_[i], min(s[i], d[i]),
                               select(takes_max_[i], max(s[i], d[i]), weighted));
            packed = packed | (round_to_int(clamp_unit(r) * F(255.0f)) << (8 * i));
        }
        return packed;
    }

  private:
    // base + scale * source, the source picked from the five by masks.
    struct Factor {
        F base, scale;
        Mask<N> src_alpha, dst, dst_alpha, saturate;

        F value(F s, F sa, F d, F da, F sat) const {
            F v = select(src_alpha, sa, s);
            v = select(dst, d, v);
            v = select(dst_alpha, da, v);
            v = select(saturate, sat, v);
            return base + scale * v;
        }
    };

    enum class Source { src, src_alpha, dst, dst_alpha, saturate };

    static Factor make(float base, float scale, Source source) {
        return {F(base),
                F(scale),
                Mask<N>(source == Source::src_alpha),
                Mask<N>(source == Source::dst),
                Mask<N>(source == Source::dst_alpha),
                Mask<N>(source == Source::saturate)};
    }

    // Channel i's factor; the constant clamped as OpenGL clamps it for a normalized target.
    static Factor factor(BlendFactor f, int i, const vec4& constant) {
        const auto unit = [](float x) { return !(x > 0.0f) ? 0.0f : x > 1.0f ? 1.0f : x; };
        const float c = unit(constant[i]), ca = unit(constant.w);
        switch (f) {
            case BlendFactor::zero:
                return make(0.0f, 0.0f, Source::src);
            case BlendFactor::one:
                return make(1.0f, 0.0f, Source::src);
            case BlendFactor::src_color:
                return make(0.0f, 1.0f, Source::src);
            case BlendFactor::one_minus_src_color:
                return make(1.0f, -1.0f, Source::src);
            case BlendFactor::dst_color:
                return make(0.0f, 1.0f, Source::dst);
            case BlendFactor::one_minus_dst_color:
                return make(1.0f, -1.0f, Source::dst);
            case BlendFactor::src_alpha:
                return make(0.0f, 1.0f, Source::src_alpha);
            case BlendFactor::one_minus_src_alpha:
                return make(1.0f, -1.0f, Source::src_alpha);
            case BlendFactor::dst_alpha:
                return make(0.0f, 1.0f, Source::dst_alpha);
            case BlendFactor::one_minus_dst_alpha:
                return make(1.0f, -1.0f, Source::dst_alpha);
            case BlendFactor::constant_color:
                return make(c, 0.0f, Source::src);
            case BlendFactor::one_minus_constant_color:
                return make(1.0f - c, 0.0f, Source::src);
            case BlendFactor::constant_alpha:
                return make(ca, 0.0f, Source::src);
            case BlendFactor::one_minus_constant_alpha:
                return make(1.0f - ca, 0.0f, Source::src);
            case BlendFactor::src_alpha_saturate:
                return i == 3 ? make(1.0f, 0.0f, Source::src) : make(0.0f, 1.0f, Source::saturate);
        }
        return make(0.0f, 0.0f, Source::src);
    }

    std::array<Factor, 4> src_, dst_;
    std::array<F, 4> src_sign_, dst_sign_;
    std::array<Mask<N>, 4> takes_min_, takes_max_;
};

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
