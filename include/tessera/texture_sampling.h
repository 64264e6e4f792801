// Texture sampling over lanes: one code path for every lane width (Float<1> up to Float<16>).
//
// Included at the end of texture.h. The rules are OpenGL's (4.6, section 8.14):
//   Filter::nearest    level 0; texel (floor(u*W), floor(v*H)), each index wrapped.
//   Filter::bilinear   level 0; texel space (u*W - 0.5, v*H - 0.5), the 2x2 texels around it
//                      weighted by the fractions, each of the four indices wrapped.
//   Filter::trilinear  lambda = the level of detail (see level_of_detail). lambda <= 0 is
//                      magnification: bilinear on level 0. Otherwise lambda is clamped to
//                      [0, level_count - 1] and the bilinear results of levels floor(lambda) and
//                      floor(lambda) + 1 (the last level when there is no next one) are blended
//                      by the fraction of lambda. Different lanes may use different levels.
//   Wrap::repeat           index mod size.
//   Wrap::clamp_to_edge    index clamped to [0, size - 1].
//   Wrap::mirrored_repeat  GL_MIRRORED_REPEAT: (size-1) - mirror((index mod 2 size) - size).
// What a texel reads as: RGBA8 as channel / 255.0f (exactly to_vec4's values at texel centres);
// R32F as (r, 0, 0, 1); RGBA16F as its four halves widened to float (exactly); RGBA32F as its
// four floats. Bilinear and trilinear filtering blend every channel a format has, in float.
//
// RGBA16F and RGBA32F are sampled out of line, lane by lane at width 1, by the library
// (src/texture/wide_texture_sampling.cpp, through sample_wide_texels and fetch_wide_texels): each
// shader including this header, compiled once per ISA, then instantiates only the RGBA8 and R32F
// paths. The results are the same bits as if inline, as every width gives Float<1>'s bits.
//
// Robustness: whatever the coordinates and derivatives (NaN, infinities, 1e30), no texel outside
// the level is ever read: texel-space coordinates are clamped to +-2^23 in float (NaN becomes
// -2^23) before they are converted to integers, and the wrap arithmetic is exact in that range.
// A coordinate that large has no fraction left and a uv that produced it cannot tell adjacent
// texels apart, so the clamp loses nothing that was there. Results are finite for finite texels. A
// view with no levels, or whose level 0 is not usable (null texels, a size outside 1 ..
// kMaxImageSize), samples as (0, 0, 0, 1) and reads no memory; trilinear filtering uses only the
// leading run of usable levels.
//
// Every lane's result depends only on that lane's inputs, through IEEE-exact lane operations, so
// all widths give the same bits as Float<1>. Branches depend on the Sampler and the view (once
// per call) and, for trilinear, on which levels any lane needs; there is none per lane.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>

#include "tessera/math/half.h"
#include "tessera/simd/functions.h"

namespace tessera {

static_assert(std::endian::native == std::endian::little,
              "RGBA8 and RGBA16F texels are unpacked from little-endian 32-bit words");

namespace texture_detail {

// |texel-space coordinate| limit: the float below which fractions still exist, and a range in
// which the integer wrap below is exact.
inline constexpr float kCoordLimit = 8388608.0f;  // 2^23

inline bool level_usable(const TextureLevel& level) {
    return level.texels != nullptr && level.width >= 1 && level.height >= 1 &&
           level.width <= kMaxImageSize && level.height <= kMaxImageSize;
}

inline bool format_known(const TextureView& t) {
    return t.format == TextureFormat::rgba8 || t.format == TextureFormat::r32f ||
           t.format == TextureFormat::rgba16f || t.format == TextureFormat::rgba32f;
}

// The formats sampled out of line (sample_wide_texels, fetch_wide_texels).
inline bool wide_format(TextureFormat f) {
    return f == TextureFormat::rgba16f || f == TextureFormat::rgba32f;
}

// How many levels, from level 0 on, a sampler may read, counted no further than `enough`.
inline int usable_levels_up_to(const TextureView& t, int enough) {
    if (!format_known(t)) return 0;
    const int count = std::min(std::min(t.level_count, kMaxMipLevels), enough);
    int n = 0;
    while (n < count && level_usable(t.levels[n])) ++n;
    return n;
}

inline int usable_levels(const TextureView& t) { return usable_levels_up_to(t, kMaxMipLevels); }

// The levels trilinear filtering of `lambda` can read: up to floor(the largest lambda) + 1 (NaN
// reads as 0, +inf as the last level). Counting only these usable levels, not the whole chain,
// gives the same samples: with this many, lambda clamped to the last of them is lambda clamped
// to the view's last usable level.
template <int N>
[[gnu::always_inline]] inline int levels_reached(Float<N> lambda) {
    const float most = reduce_max(max(lambda, Float<N>(0.0f)));
    return most < float(kMaxMipLevels) ? int(most) + 2 : kMaxMipLevels;
}

inline bool base_level_usable(const TextureView& t) {
    return format_known(t) && t.level_count >= 1 && level_usable(t.levels[0]);
}

template <int N>
inline Vec4<Float<N>> empty_colour() {
    return {Float<N>(0.0f), Float<N>(0.0f), Float<N>(0.0f), Float<N>(1.0f)};
}

// Clamps to +-kCoordLimit; NaN becomes -kCoordLimit (max returns its second operand for NaN).
template <int N>
inline Float<N> clamp_coord(Float<N> s) {
    return min(max(s, Float<N>(-kCoordLimit)), Float<N>(kCoordLimit));
}

// i mod period in [0, period), for |i| <= 2^23 + 1 and 1 <= period <= 2 * kMaxImageSize.
// There is no integer division over lanes: the quotient comes from a float reciprocal. i
// converts to float exactly, and the quotient is then off by less than 1, so r is within one
// period of the answer and one correction each way makes it exact.
template <int N>
inline Int<N> mod_positive(Int<N> i, int period) {
    using I = Int<N>;
    // A power of two: the low bits, which are the same residue for negative i too.
    if ((period & (period - 1)) == 0) return i & I(period - 1);
    const Float<N> q = floor(to_float(i) * Float<N>(1.0f / float(period)));
    I r = i - truncate_to_int(q) * I(period);
    r = select(r < I(0), r + I(period), r);
    r = select(r >= I(period), r - I(period), r);
    return r;
}

template <int N>
inline Int<N> mirror_fold(Int<N> m, int size) {  // m in [0, 2 size) -> [0, size)
    using I = Int<N>;
    const I a = m - I(size);
    const I mirrored = select(a >= I(0), a, I(-1) - a);
    return I(size - 1) - mirrored;
}

// The last line of defence: whatever happened above, an index stays inside the level.
template <int N>
inline Int<N> clamp_index(Int<N> i, int size) {
    return min(max(i, Int<N>(0)), Int<N>(size - 1));
}

template <int N>
inline Int<N> wrap_index(Int<N> i, Wrap mode, int size) {
    switch (mode) {
        case Wrap::repeat:
            return clamp_index(mod_positive(i, size), size);
        case Wrap::mirrored_repeat:
            return clamp_index(mirror_fold(mod_positive(i, 2 * size), size), size);
        case Wrap::clamp_to_edge:
        default:
            return clamp_index(i, size);
    }
}

// The two neighbouring texel indices of a bilinear footprint along one axis, wrapped, and the
// weight of the second.
template <int N>
struct AxisTaps {
    Int<N> i0, i1;
    Float<N> frac;
};

template <int N>
[[gnu::always_inline]] inline AxisTaps<N> bilinear_axis(Float<N> coord, Wrap mode, int size) {
    using I = Int<N>;
    const Float<N> s = clamp_coord(coord * Float<N>(float(size)) - Float<N>(0.5f));
    const Float<N> fs = floor(s);
    AxisTaps<N> taps;
    taps.frac = s - fs;
    const I i = truncate_to_int(fs);
    switch (mode) {
        case Wrap::repeat: {
            if ((size & (size - 1)) == 0) {
                // The low bits are inside the level already, and so is the next one's.
                taps.i0 = i & I(size - 1);
                taps.i1 = (i + I(1)) & I(size - 1);
                break;
            }
            const I r = mod_positive(i, size);
            taps.i0 = clamp_index(r, size);
            taps.i1 = clamp_index(select(r == I(size - 1), I(0), r + I(1)), size);
            break;
        }
        case Wrap::mirrored_repeat: {
            const I r = mod_positive(i, 2 * size);
            const I r1 = select(r == I(2 * size - 1), I(0), r + I(1));
            taps.i0 = clamp_index(mirror_fold(r, size), size);
            taps.i1 = clamp_index(mirror_fold(r1, size), size);
            break;
        }
        case Wrap::clamp_to_edge:
        default:
            taps.i0 = clamp_index(i, size);
            taps.i1 = clamp_index(i + I(1), size);
            break;
    }
    return taps;
}

template <int N>
inline Float<N> lerp_lanes(Float<N> a, Float<N> b, Float<N> t) {
    return a + (b - a) * t;
}

// The channels a format stores (the others read as 0, and alpha as 1).
template <TextureFormat kFormat>
inline constexpr int channels = kFormat == TextureFormat::r32f ? 1 : 4;

// 32-bit words a texel: 1 (RGBA8, R32F), 2 (RGBA16F) or 4 (RGBA32F).
template <TextureFormat kFormat>
inline constexpr int texel_words = int(texel_bytes(kFormat) / 4);

// One texel's words in every lane, as read from memory.
template <int N, TextureFormat kFormat>
struct TexelWords {
    Int<N> word[texel_words<kFormat>];
};

// (channel(0), ..., channel(3)) for the channels kFormat stores, the others as (0, 0, 0, 1) has
// them.
template <int N, TextureFormat kFormat, class Channel>
[[gnu::always_inline]] inline Vec4<Float<N>> by_channel(Channel&& channel) {
    using F = Float<N>;
    if constexpr (channels<kFormat> == 1) {
        return {channel(0), F(0.0f), F(0.0f), F(1.0f)};
    } else {
        return {channel(0), channel(1), channel(2), channel(3)};
    }
}

// Texel values before normalisation: RGBA8 channels as 0..255, R32F as (r, 0, 0, 1), RGBA16F's
// halves widened to float, RGBA32F's floats.
template <int N, TextureFormat kFormat>
inline Vec4<Float<N>> unpack_raw(TexelWords<N, kFormat> texel) {
    using F = Float<N>;
    using I = Int<N>;
    if constexpr (kFormat == TextureFormat::rgba8) {
        const I t = texel.word[0];
        return {to_float(t & I(0xff)), to_float(shift_right_logical(t, 8) & I(0xff)),
                to_float(shift_right_logical(t, 16) & I(0xff)),
                to_float(shift_right_logical(t, 24))};
    } else if constexpr (kFormat == TextureFormat::r32f) {
        return {bit_cast_to_float(texel.word[0]), F(0.0f), F(0.0f), F(1.0f)};
    } else if constexpr (kFormat == TextureFormat::rgba16f) {
        const I rg = texel.word[0], ba = texel.word[1];
        return {float_from_half(rg & I(0xffff)), float_from_half(shift_right_logical(rg, 16)),
                float_from_half(ba & I(0xffff)), float_from_half(shift_right_logical(ba, 16))};
    } else {
        return {bit_cast_to_float(texel.word[0]), bit_cast_to_float(texel.word[1]),
                bit_cast_to_float(texel.word[2]), bit_cast_to_float(texel.word[3])};
    }
}

// Channel c of unpack_raw's result (c below channels<kFormat>), on its own: bilinear_raw unpacks
// and blends one channel at a time, so that its four texels' channels are not all live at once.
template <int N, TextureFormat kFormat>
[[gnu::always_inline]] inline Float<N> unpack_channel(const TexelWords<N, kFormat>& texel, int c) {
    using I = Int<N>;
    if constexpr (kFormat == TextureFormat::rgba8) {
        const I t = texel.word[0];
        return c == 0   ? to_float(t & I(0xff))
               : c == 3 ? to_float(shift_right_logical(t, 24))
                        : to_float(shift_right_logical(t, 8 * c) & I(0xff));
    } else {
        return unpack_raw<N, kFormat>(texel)[c];
    }
}

// The words of the texel at `index` (in texels) of every lane.
template <int N, TextureFormat kFormat>
[[gnu::always_inline]] inline TexelWords<N, kFormat> load_words(const TextureLevel& level,
                                                                Int<N> index) {
    const auto* words = static_cast<const int32_t*>(level.texels);
    TexelWords<N, kFormat> t;
    if constexpr (texel_words<kFormat> == 1) {
        t.word[0] = gather(words, index);
    } else {
        // A texel's words are adjacent: one 64-bit read a lane for each pair.
        gather_pair(words, index * Int<N>(texel_words<kFormat>), t.word[0], t.word[1]);
        if constexpr (texel_words<kFormat> == 4) {
            gather_pair(words, index * Int<N>(4) + Int<N>(2), t.word[2], t.word[3]);
        }
    }
    return t;
}

// The texel at `index` (in texels) of every lane.
template <int N, TextureFormat kFormat>
inline Vec4<Float<N>> load_raw(const TextureLevel& level, Int<N> index) {
    return unpack_raw<N, kFormat>(load_words<N, kFormat>(level, index));
}

template <int N, TextureFormat kFormat>
inline Vec4<Float<N>> finish(const Vec4<Float<N>>& raw) {
    using F = Float<N>;
    if constexpr (kFormat == TextureFormat::rgba8) {
        const F scale(255.0f);
        return {raw.x / scale, raw.y / scale, raw.z / scale, raw.w / scale};
    } else if constexpr (kFormat == TextureFormat::r32f) {
        return {raw.x, F(0.0f), F(0.0f), F(1.0f)};
    } else {
        return raw;
    }
}

template <int N, TextureFormat kFormat>
inline Vec4<Float<N>> nearest_raw(const TextureLevel& level, const Sampler& s,
                                  const Vec2<Float<N>>& uv) {
    const Int<N> x =
        wrap_index(truncate_to_int(floor(clamp_coord(uv.x * Float<N>(float(level.width))))),
                   s.wrap_u, level.width);
    const Int<N> y =
        wrap_index(truncate_to_int(floor(clamp_coord(uv.y * Float<N>(float(level.height))))),
                   s.wrap_v, level.height);
    return load_raw<N, kFormat>(level, y * Int<N>(level.width) + x);
}

// Whether the bilinear footprint's two columns can be read as one 64-bit pair a row: texels of
// one word (two wider texels are no 64-bit read), and no lane wrapping between its columns.
template <int N, TextureFormat kFormat>
[[gnu::always_inline]] inline bool pair_reads(const AxisTaps<N>& tx) {
    if constexpr (texel_words<kFormat> == 1) {
        return all(tx.i1 == tx.i0 + Int<N>(1));
    } else {
        return false;
    }
}

// A bilinear footprint: its four texels' words (t00 and t10 on the first row) and the weights
// of the second column and row.
template <int N, TextureFormat kFormat>
struct BilinearTexels {
    TexelWords<N, kFormat> t00, t10, t01, t11;
    Float<N> frac_x, frac_y;

    // Channel c blended. Lerps rather than four products: a constant neighbourhood gives its
    // value exactly.
    [[gnu::always_inline]] Float<N> channel(int c) const {
        const Float<N> top = lerp_lanes(unpack_channel<N, kFormat>(t00, c),
                                        unpack_channel<N, kFormat>(t10, c), frac_x);
        const Float<N> bottom = lerp_lanes(unpack_channel<N, kFormat>(t01, c),
                                           unpack_channel<N, kFormat>(t11, c), frac_x);
        return lerp_lanes(top, bottom, frac_y);
    }
};

template <int N, TextureFormat kFormat>
[[gnu::always_inline]] inline BilinearTexels<N, kFormat> bilinear_texels(const TextureLevel& level,
                                                                         const Sampler& s,
                                                                         const Vec2<Float<N>>& uv) {
    using I = Int<N>;
    const AxisTaps<N> tx = bilinear_axis(uv.x, s.wrap_u, level.width);
    const AxisTaps<N> ty = bilinear_axis(uv.y, s.wrap_v, level.height);
    static_assert(kMaxImageSize < (1 << 15), "rows and widths multiply as 16-bit numbers");
    const I row0 = multiply_small(ty.i0, I(level.width));
    const I row1 = multiply_small(ty.i1, I(level.width));
    BilinearTexels<N, kFormat> b;
    b.frac_x = tx.frac;
    b.frac_y = ty.frac;
    if (pair_reads<N, kFormat>(tx)) {
        // No lane wraps between its two columns: each row's pair of texels is one 64-bit read.
        const auto* texels = static_cast<const int32_t*>(level.texels);
        gather_pair(texels, row0 + tx.i0, b.t00.word[0], b.t10.word[0]);
        gather_pair(texels, row1 + tx.i0, b.t01.word[0], b.t11.word[0]);
    } else {
        b.t00 = load_words<N, kFormat>(level, row0 + tx.i0);
        b.t10 = load_words<N, kFormat>(level, row0 + tx.i1);
        b.t01 = load_words<N, kFormat>(level, row1 + tx.i0);
        b.t11 = load_words<N, kFormat>(level, row1 + tx.i1);
    }
    return b;
}

template <int N, TextureFormat kFormat>
[[gnu::always_inline]] inline Vec4<Float<N>> bilinear_raw(const TextureLevel& level,
                                                          const Sampler& s,
                                                          const Vec2<Float<N>>& uv) {
    const BilinearTexels<N, kFormat> b = bilinear_texels<N, kFormat>(level, s, uv);
    return by_channel<N, kFormat>([&](int c)
                                      __attribute__((always_inline)) { return b.channel(c); });
}

template <int N, TextureFormat kFormat>
inline Vec4<Float<N>> trilinear_raw(const TextureView& t, int level_count, const Sampler& s,
                                    const Vec2<Float<N>>& uv, Float<N> lambda) {
    using F = Float<N>;
    using I = Int<N>;
    const int last = level_count - 1;
    if (last == 0) return bilinear_raw<N, kFormat>(t.levels[0], s, uv);
    // Magnification (lambda <= 0) and NaN land on level 0 with a zero fraction.
    const F lam = min(max(lambda, F(0.0f)), F(float(last)));
    const F lf = floor(lam);
    const F frac = lam - lf;
    const I l0 = truncate_to_int(lf);
    // A lane with no fraction needs no second level; pointing it at the first saves a fetch.
    const I l1 = select(frac > F(0.0f), min(l0 + I(1), I(last)), l0);
    const int lo = int(reduce_min(lf));
    const int hi = int(reduce_max(to_float(l1)));
    if (hi - lo <= 1 && all(l0 == I(lo))) {
        // The usual group: every lane's first level is lo, and its second lo or lo + 1.
        // (Blended even when every lane's fraction is 0: an R32F texel of -0 or inf reads as
        // the blend makes it.)
        const BilinearTexels<N, kFormat> first = bilinear_texels<N, kFormat>(t.levels[lo], s, uv);
        if (hi == lo) {
            return by_channel<N, kFormat>([&](int c) __attribute__((always_inline)) {
                const F v = first.channel(c);
                return lerp_lanes(v, v, frac);
            });
        }
        // Both levels' texels first, then one channel of both at a time: with 16 registers
        // (AVX2) the two levels' blended colours are not all live at once.
        const BilinearTexels<N, kFormat> second = bilinear_texels<N, kFormat>(t.levels[hi], s, uv);
        const Mask<N> reads_second = l1 == I(hi);
        return by_channel<N, kFormat>([&](int c) __attribute__((always_inline)) {
            const F v0 = first.channel(c);
            return lerp_lanes(v0, select(reads_second, second.channel(c), v0), frac);
        });
    }
    Vec4<F> c0 = empty_colour<N>(), c1 = empty_colour<N>();
    for (int level = lo; level <= hi; ++level) {
        const Mask<N> in0 = l0 == I(level);
        const Mask<N> in1 = l1 == I(level);
        if (none(in0 | in1)) continue;
        const Vec4<F> c = bilinear_raw<N, kFormat>(t.levels[level], s, uv);
        c0 = select(in0, c, c0);
        c1 = select(in1, c, c1);
    }
    for (int c = 0; c < channels<kFormat>; ++c) c0[c] = lerp_lanes(c0[c], c1[c], frac);
    return c0;
}

template <int N, TextureFormat kFormat>
[[gnu::always_inline]] inline Vec4<Float<N>> sample_format(const TextureView& t, int level_count,
                                                           const Sampler& s,
                                                           const Vec2<Float<N>>& uv, Float<N> lod) {
    switch (s.filter) {
        case Filter::nearest:
            return finish<N, kFormat>(nearest_raw<N, kFormat>(t.levels[0], s, uv));
        case Filter::trilinear:
            return finish<N, kFormat>(trilinear_raw<N, kFormat>(t, level_count, s, uv, lod));
        case Filter::bilinear:
        default:
            return finish<N, kFormat>(bilinear_raw<N, kFormat>(t.levels[0], s, uv));
    }
}

// The out-of-line samplers of RGBA16F and RGBA32F (wide_texture_sampling.cpp), which sample_lod
// and fetch call for those formats: n lanes in plain arrays, each lane computed at width 1.
// rgba_out holds 4 * n floats, channel by channel: r of every lane, then g, b and a. A view of
// another format, or without usable levels, reads (0, 0, 0, 1) in every lane.
//
// sample_lod's lanes. `level_count` is how many leading levels the filter may read, as
// sample_lod counts them (1 for nearest and bilinear, usable_levels for trilinear); more than
// the view has usable are not read.
void sample_wide_texels(const TextureView& t, const Sampler& s, int level_count, int n,
                        const float* u, const float* v, const float* lod, float* rgba_out);

// fetch's lanes, `level` clamped to the usable levels and x, y to the level.
void fetch_wide_texels(const TextureView& t, int level, int n, const int32_t* x, const int32_t* y,
                       float* rgba_out);

template <int N>
inline Vec4<Float<N>> load_wide_result(const float* rgba) {
    using F = Float<N>;
    return {F::load(rgba), F::load(rgba + N), F::load(rgba + 2 * N), F::load(rgba + 3 * N)};
}

template <int N>
inline Vec4<Float<N>> sample_wide(const TextureView& t, const Sampler& s, int level_count,
                                  const Vec2<Float<N>>& uv, Float<N> lod) {
    float u[N], v[N], l[N], rgba[4 * N];
    uv.x.store(u);
    uv.y.store(v);
    lod.store(l);
    sample_wide_texels(t, s, level_count, N, u, v, l, rgba);
    return load_wide_result<N>(rgba);
}

template <int N>
inline Vec4<Float<N>> fetch_wide(const TextureView& t, int level, Int<N> x, Int<N> y) {
    int32_t xs[N], ys[N];
    float rgba[4 * N];
    x.store(xs);
    y.store(ys);
    fetch_wide_texels(t, level, N, xs, ys, rgba);
    return load_wide_result<N>(rgba);
}

}  // namespace texture_detail

// OpenGL's scale factor lambda = log2(rho), rho = max(|duv_dx * size|, |duv_dy * size|), size
// being level 0's (width, height): 0 when one texel covers one pixel, 1 at two texels per pixel.
// Zero derivatives give -inf; NaN derivatives may give NaN (sample_lod treats NaN as 0).
template <int N>
inline Float<N> level_of_detail(const TextureView& t, const Vec2<Float<N>>& duv_dx,
                                const Vec2<Float<N>>& duv_dy) {
    using F = Float<N>;
    const F w(float(t.levels[0].width)), h(float(t.levels[0].height));
    const F xu = duv_dx.x * w, xv = duv_dx.y * h;
    const F yu = duv_dy.x * w, yv = duv_dy.y * h;
    // log2 of the longer squared length, halved: the same lambda without a square root.
    return F(0.5f) * simd::log2(max(xu * xu + xv * xv, yu * yu + yv * yv));
}

// Samples with an explicit level of detail: only Filter::trilinear uses `lod` (as lambda; NaN
// reads as 0, +inf as the last level); nearest and bilinear always read level 0.
template <int N>
inline Vec4<Float<N>> sample_lod(const TextureView& t, const Sampler& s, const Vec2<Float<N>>& uv,
                                 Float<N> lod) {
    using namespace texture_detail;
    const int levels = s.filter == Filter::trilinear ? usable_levels_up_to(t, levels_reached(lod))
                                                     : (base_level_usable(t) ? 1 : 0);
    if (levels == 0) return empty_colour<N>();
    if (wide_format(t.format)) return sample_wide<N>(t, s, levels, uv, lod);
    if (t.format == TextureFormat::r32f)
        return sample_format<N, TextureFormat::r32f>(t, levels, s, uv, lod);
    return sample_format<N, TextureFormat::rgba8>(t, levels, s, uv, lod);
}

// Samples with the level of detail derived from the per-pixel derivatives of uv (used by
// Filter::trilinear only; the other filters ignore the derivatives).
template <int N>
inline Vec4<Float<N>> sample(const TextureView& t, const Sampler& s, const Vec2<Float<N>>& uv,
                             const Vec2<Float<N>>& duv_dx, const Vec2<Float<N>>& duv_dy) {
    if (s.filter != Filter::trilinear) return sample_lod(t, s, uv, Float<N>(0.0f));
    return sample_lod(t, s, uv, level_of_detail(t, duv_dx, duv_dy));
}

// One texel of `level` (clamped to the usable levels), x and y clamped to the level; no
// filtering, no wrapping.
template <int N>
inline Vec4<Float<N>> fetch(const TextureView& t, int level, Int<N> x, Int<N> y) {
    using namespace texture_detail;
    const int levels = usable_levels(t);
    if (levels == 0) return empty_colour<N>();
    if (wide_format(t.format)) return fetch_wide<N>(t, level, x, y);
    const TextureLevel& l = t.levels[std::clamp(level, 0, levels - 1)];
    const Int<N> index = clamp_index(y, l.height) * Int<N>(l.width) + clamp_index(x, l.width);
    if (t.format == TextureFormat::r32f)
        return finish<N, TextureFormat::r32f>(load_raw<N, TextureFormat::r32f>(l, index));
    return finish<N, TextureFormat::rgba8>(load_raw<N, TextureFormat::rgba8>(l, index));
}

}  // namespace tessera
