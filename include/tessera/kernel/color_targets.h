// The fragment stage's colour targets on lanes: how each ColorFormat packs, loads and stores a
// register of colours, and how a float target blends (FloatBlender: OpenGL's rules for a
// floating-point target, nothing clamped). A shader's single RGBA8 target keeps its own faster
// path in fragment_stage.h; the shaders that declare other outputs (color_formats, shader.h) write
// through these, one target after another, each lane to its own texel.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <tuple>
#include <type_traits>
#include <utility>

#include "tessera/color_format.h"
#include "tessera/draw.h"
#include "tessera/kernel/blend.h"
#include "tessera/math/half.h"
#include "tessera/math/vec.h"
#include "tessera/simd/pixel_group.h"

namespace tessera::detail {

// Compiled once per lane width (lanes.h): each width's kernels are distinct functions.
inline namespace TESSERA_KERNEL_NAMESPACE {

// RGBA8 packed as one int per pixel: round(clamp(c, 0, 1) * 255) per channel, ties away from
// zero, NaN as 0, the same arithmetic as to_rgba8.
template <int N>
inline Int<N> pack_rgba8(const Vec4<Float<N>>& c) {
    Int<N> packed(0);
    for (int i = 0; i < 4; ++i) {
        const Float<N> unit = min(max(c[i], Float<N>(0.0f)), Float<N>(1.0f));
        packed = packed | (round_half_away_to_int_nonnegative(unit * Float<N>(255.0f)) << (8 * i));
    }
    return packed;
}

// The texels of one format: what a register of them holds (Stored), the colours' conversion to
// it, and masked loads and stores of lane l at texels + offsets[l] * texel_bytes(Format).
template <int N, ColorFormat Format>
struct TargetTexels {
    static constexpr size_t kBytes = texel_bytes(Format);
    static constexpr int kWords = int(kBytes / 4);  // 32-bit words a texel
    using F = Float<N>;
    using I = Int<N>;
    // RGBA8: packed bytes; float formats: the four channels as they read (R32F (r, 0, 0, 1)).
    using Stored = std::conditional_t<Format == ColorFormat::rgba8, I, Vec4<F>>;

    // What store() takes for fragment colours c: RGBA8 packs them; the float formats take them
    // as they are (store() rounds RGBA16F's).
    static Stored from_colour(const Vec4<F>& c) {
        if constexpr (Format == ColorFormat::rgba8)
            return pack_rgba8(c);
        else
            return c;
    }

    // The texels of the lanes `lanes` (the others read as 0), lane l's at texels + offsets[l]
    // texels: a masked gather a word. (Through int32_t: the targets hold Rgba8 and uint32_t
    // words, which the gathers read as bytes.)
    static Stored load(const std::byte* texels, const int32_t* offsets, Mask<N> lanes) {
        const auto* words = reinterpret_cast<const int32_t*>(texels);
        const I first = I::load(offsets) * I(kWords);
        const auto word = [&](int w) { return gather(words, first + I(w), lanes); };
        if constexpr (Format == ColorFormat::rgba8) {
            return word(0);
        } else if constexpr (Format == ColorFormat::r32f) {
            return {bit_cast_to_float(word(0)), F(0.0f), F(0.0f), F(1.0f)};
        } else if constexpr (Format == ColorFormat::rgba16f) {
            const I low = word(0), high = word(1);
            return {float_from_half(low & I(0xffff)), float_from_half(shift_right_logical(low, 16)),
                    float_from_half(high & I(0xffff)),
                    float_from_half(shift_right_logical(high, 16))};
        } else {
            return {bit_cast_to_float(word(0)), bit_cast_to_float(word(1)),
                    bit_cast_to_float(word(2)), bit_cast_to_float(word(3))};
        }
    }

    // The lanes' texels stored a scatter a word (the lanes' offsets differ).
    static void store(std::byte* texels, const int32_t* offsets, Mask<N> lanes,
                      const Stored& value) {
        auto* words = reinterpret_cast<int32_t*>(texels);
        const I first = I::load(offsets) * I(kWords);
        const auto put = [&](int w, I x) { scatter(words, first + I(w), lanes, x); };
        if constexpr (Format == ColorFormat::rgba8) {
            put(0, value);
        } else if constexpr (Format == ColorFormat::r32f) {
            put(0, bit_cast_to_int(value.x));
        } else if constexpr (Format == ColorFormat::rgba16f) {
            put(0, half_from_float(value.x) | (half_from_float(value.y) << 16));
            put(1, half_from_float(value.z) | (half_from_float(value.w) << 16));
        } else {
            for (int c = 0; c < 4; ++c) put(c, bit_cast_to_int(value[c]));
        }
    }
};

// A pixel group's lanes (simd::PixelGroup: lane l at offsets[l], rows `stride` texels apart):
// one masked vector load or store for the 4-byte formats, lane by lane for the wider ones.
template <int N, ColorFormat Format>
typename TargetTexels<N, Format>::Stored load_group_texels(const std::byte* texels,
                                                           ptrdiff_t stride, const int32_t* offsets,
                                                           Mask<N> lanes) {
    using Texels = TargetTexels<N, Format>;
    if constexpr (Texels::kBytes == 4) {
        // (Through int32_t: the targets hold Rgba8 and uint32_t words.)
        const Int<N> words =
            simd::load_group<N>(reinterpret_cast<const int32_t*>(texels), stride, lanes);
        if constexpr (Format == ColorFormat::rgba8)
            return words;
        else
            return {bit_cast_to_float(words), Float<N>(0.0f), Float<N>(0.0f), Float<N>(1.0f)};
    } else {
        return Texels::load(texels, offsets, lanes);
    }
}

template <int N, ColorFormat Format>
void store_group_texels(std::byte* texels, ptrdiff_t stride, const int32_t* offsets, Mask<N> lanes,
                        const typename TargetTexels<N, Format>::Stored& value) {
    using Texels = TargetTexels<N, Format>;
    if constexpr (Format == ColorFormat::rgba8)
        simd::store_group<N>(reinterpret_cast<int32_t*>(texels), stride, lanes, value);
    else if constexpr (Format == ColorFormat::r32f)
        simd::store_group<N>(reinterpret_cast<int32_t*>(texels), stride, lanes,
                             bit_cast_to_int(value.x));
    else
        Texels::store(texels, offsets, lanes, value);
}

// Blending into a float target (BlendState, draw.h): nothing clamped, every factor and op picked
// by lane masks made once a tile, so that an infinite or NaN colour gives exactly what the
// reference's table gives (a weight of 0 would turn an infinity into a NaN). Disabled, the
// source passes unchanged.
template <int N>
class FloatBlender {
    using F = Float<N>;
    using M = Mask<N>;

  public:
    explicit FloatBlender(const BlendState& b) : enabled_(b.enabled) {
        for (int i = 0; i < 4; ++i) {
            const bool alpha = i == 3;
            src_[i] = factor(alpha ? b.src_alpha : b.src_color, i, b.constant);
            dst_[i] = factor(alpha ? b.dst_alpha : b.dst_color, i, b.constant);
            const BlendOp op = alpha ? b.alpha_op : b.color_op;
            add_[i] = M(op == BlendOp::add);
            subtract_[i] = M(op == BlendOp::subtract);
            reverse_subtract_[i] = M(op == BlendOp::reverse_subtract);
            min_[i] = M(op == BlendOp::min);
        }
    }

    // The first kChannels channels blended (an R32F target stores red alone); the others are s's.
    template <int kChannels = 4>
    Vec4<F> blend(const Vec4<F>& s, const Vec4<F>& d) const {
        alignas(64) F value[9];
        for (int i = 0; i < 4; ++i) {
            value[i] = s[i];
            value[4 + i] = d[i];
        }
        const F one_minus_da = F(1.0f) - d.w;
        value[8] = select(one_minus_da < s.w, one_minus_da, s.w);
        Vec4<F> r = s;
        for (int i = 0; i < kChannels; ++i) {
            const F ws = s[i] * src_[i].of(value), wd = d[i] * dst_[i].of(value);
            const F lowest = select(d[i] < s[i], d[i], s[i]);
            const F highest = select(s[i] < d[i], d[i], s[i]);
            r[i] = select(
                add_[i], ws + wd,
                select(subtract_[i], ws - wd,
                       select(reverse_subtract_[i], wd - ws, select(min_[i], lowest, highest))));
            r[i] = select(enabled_, r[i], s[i]);
        }
        return r;
    }

  private:
    // A constant, value[source] or 1 - value[source].
    struct Factor {
        F constant;
        M is_value, is_one_minus;
        int source = 0;
        F of(const F (&value)[9]) const {
            const F v = value[source];
            return select(is_value, v, select(is_one_minus, F(1.0f) - v, constant));
        }
    };
    static Factor factor(BlendFactor f, int i, const vec4& constant) {
        const auto make = [](float c, bool value, bool one_minus, int source) {
            return Factor{F(c), M(value), M(one_minus), source};
        };
        switch (f) {
            case BlendFactor::zero:
                return make(0.0f, false, false, 0);
            case BlendFactor::one:
                return make(1.0f, false, false, 0);
            case BlendFactor::src_color:
                return make(0.0f, true, false, i);
            case BlendFactor::one_minus_src_color:
                return make(0.0f, false, true, i);
            case BlendFactor::dst_color:
                return make(0.0f, true, false, 4 + i);
            case BlendFactor::one_minus_dst_color:
                return make(0.0f, false, true, 4 + i);
            case BlendFactor::src_alpha:
                return make(0.0f, true, false, 3);
            case BlendFactor::one_minus_src_alpha:
                return make(0.0f, false, true, 3);
            case BlendFactor::dst_alpha:
                return make(0.0f, true, false, 7);
            case BlendFactor::one_minus_dst_alpha:
                return make(0.0f, false, true, 7);
            case BlendFactor::constant_color:
                return make(constant[i], false, false, 0);
            case BlendFactor::one_minus_constant_color:
                return make(1.0f - constant[i], false, false, 0);
            case BlendFactor::constant_alpha:
                return make(constant.w, false, false, 0);
            case BlendFactor::one_minus_constant_alpha:
                return make(1.0f - constant.w, false, false, 0);
            case BlendFactor::src_alpha_saturate:
                return i == 3 ? make(1.0f, false, false, 0) : make(0.0f, true, false, 8);
        }
        return make(0.0f, false, false, 0);
    }

    M enabled_;
    std::array<Factor, 4> src_, dst_;
    std::array<M, 4> add_, subtract_, reverse_subtract_, min_;  // else max
};

// One target's blending: RGBA8 by Blender (clamped, any factors), the float formats by
// FloatBlender.
template <int N, ColorFormat Format>
class TargetBlender {
    using Texels = TargetTexels<N, Format>;
    using Kind = std::conditional_t<Format == ColorFormat::rgba8, Blender<N>, FloatBlender<N>>;

  public:
    // (A disabled state blends as the default one/zero/add, which stores the source exactly.)
    explicit TargetBlender(const BlendState& b)
        : blender_(Format == ColorFormat::rgba8 && !b.enabled ? BlendState{} : b) {}
    // The value to store for colours c over `stored`.
    typename Texels::Stored blend(const Vec4<Float<N>>& c,
                                  const typename Texels::Stored& stored) const {
        if constexpr (Format == ColorFormat::rgba8)
            return blender_.template blend<false>(c, stored);
        else
            return blender_.template blend < Format == ColorFormat::r32f ? 1 : 4 > (c, stored);
    }

  private:
    Kind blender_;
};

// Every target's TargetBlender, for a shader's color_formats, made once a tile.
template <int N, auto Formats, class = std::make_index_sequence<Formats.size()>>
class TargetBlenders;
template <int N, auto Formats, size_t... I>
class TargetBlenders<N, Formats, std::index_sequence<I...>> {
  public:
    explicit TargetBlenders(const std::array<const BlendState*, kMaxColorTargets>& blend)
        : blenders_(TargetBlender<N, Formats[I]>(*blend[I])...) {}
    template <size_t K>
    const auto& get() const {
        return std::get<K>(blenders_);
    }

  private:
    std::tuple<TargetBlender<N, Formats[I]>...> blenders_;
};

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
