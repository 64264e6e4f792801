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
// RGBA8 texels read as channel / 255.0f (exactly to_vec4's values at texel centres); R32F texels
// read as (r, 0, 0, 1).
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

#include "tessera/simd/functions.h"

namespace tessera {

static_assert(std::endian::native == std::endian::little,
              "RGBA8 texels are unpacked from little-endian 32-bit words");

namespace texture_detail {

// |texel-space coordinate| limit: the float below which fractions still exist, and a range in
// which the integer wrap below is exact.
inline constexpr float kCoordLimit = 8388608.0f;  // 2^23

inline bool level_usable(const TextureLevel& level) {
    return level.texels != nullptr && level.width >= 1 && level.height >= 1 &&
           level.width <= kMaxImageSize && level.height <= kMaxImageSize;
}

inline bool format_known(const TextureView& t) {
    return t.format == TextureFormat::rgba8 || t.format == TextureFormat::r32f;
}

// How many levels, from level 0 on, a sampler may read.
inline int usable_levels(const TextureView& t) {
    if (!format_known(t)) return 0;
    const int count = std::min(t.level_count, kMaxMipLevels);
    int n = 0;
    while (n < count && level_usable(t.levels[n])) ++n;
    return n;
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

// Texel values before normalisation, from a texel's 32 bits: RGBA8 channels as 0..255, R32F
// as (r, 0, 0, 1).
template <int N, TextureFormat kFormat>
inline Vec4<Float<N>> unpack_raw(Int<N> t) {
    using F = Float<N>;
    using I = Int<N>;
    if constexpr (kFormat == TextureFormat::rgba8) {
        return {to_float(t & I(0xff)), to_float(shift_right_logical(t, 8) & I(0xff)),
                to_float(shift_right_logical(t, 16) & I(0xff)),
                to_float(shift_right_logical(t, 24))};
    } else {
        return {bit_cast_to_float(t), F(0.0f), F(0.0f), F(1.0f)};
    }
}

template <int N, TextureFormat kFormat>
inline Vec4<Float<N>> load_raw(const TextureLevel& level, Int<N> index) {
    return unpack_raw<N, kFormat>(gather(static_cast<const int32_t*>(level.texels), index));
}

template <int N, TextureFormat kFormat>
inline Vec4<Float<N>> finish(const Vec4<Float<N>>& raw) {
    using F = Float<N>;
    if constexpr (kFormat == TextureFormat::rgba8) {
        const F scale(255.0f);
        return {raw.x / scale, raw.y / scale, raw.z / scale, raw.w / scale};
    } else {
        return {raw.x, F(0.0f), F(0.0f), F(1.0f)};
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

template <int N, TextureFormat kFormat>
[[gnu::always_inline]] inline Vec4<Float<N>> bilinear_raw(const TextureLevel& level,
                                                          const Sampler& s,
                                                          const Vec2<Float<N>>& uv) {
    using I = Int<N>;
    const AxisTaps<N> tx = bilinear_axis(uv.x, s.wrap_u, level.width);
    const AxisTaps<N> ty = bilinear_axis(uv.y, s.wrap_v, level.height);
    const I row0 = ty.i0 * I(level.width);
    const I row1 = ty.i1 * I(level.width);
    Vec4<Float<N>> c00, c10, c01, c11;
    if (all(tx.i1 == tx.i0 + I(1))) {
        // No lane wraps between its two columns: each row's pair of texels is one 64-bit read.
        const auto* texels = static_cast<const int32_t*>(level.texels);
        I t00, t10, t01, t11;
        gather_pair(texels, row0 + tx.i0, t00, t10);
        gather_pair(texels, row1 + tx.i0, t01, t11);
        c00 = unpack_raw<N, kFormat>(t00);
        c10 = unpack_raw<N, kFormat>(t10);
        c01 = unpack_raw<N, kFormat>(t01);
        c11 = unpack_raw<N, kFormat>(t11);
    } else {
        c00 = load_raw<N, kFormat>(level, row0 + tx.i0);
        c10 = load_raw<N, kFormat>(level, row0 + tx.i1);
        c01 = load_raw<N, kFormat>(level, row1 + tx.i0);
        c11 = load_raw<N, kFormat>(level, row1 + tx.i1);
    }
    // Lerps rather than four products: a constant neighbourhood gives its value exactly.
    Vec4<Float<N>> r;
    constexpr int channels = kFormat == TextureFormat::rgba8 ? 4 : 1;
    for (int c = 0; c < channels; ++c) {
        const Float<N> top = lerp_lanes(c00[c], c10[c], tx.frac);
        const Float<N> bottom = lerp_lanes(c01[c], c11[c], tx.frac);
        r[c] = lerp_lanes(top, bottom, ty.frac);
    }
    for (int c = channels; c < 4; ++c) r[c] = c00[c];
    return r;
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
    Vec4<F> c0 = empty_colour<N>(), c1 = empty_colour<N>();
    for (int level = lo; level <= hi; ++level) {
        const Mask<N> in0 = l0 == I(level);
        const Mask<N> in1 = l1 == I(level);
        if (none(in0 | in1)) continue;
        const Vec4<F> c = bilinear_raw<N, kFormat>(t.levels[level], s, uv);
        c0 = select(in0, c, c0);
        c1 = select(in1, c, c1);
    }
    constexpr int channels = kFormat == TextureFormat::rgba8 ? 4 : 1;
    for (int c = 0; c < channels; ++c) c0[c] = lerp_lanes(c0[c], c1[c], frac);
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
    const int levels =
        s.filter == Filter::trilinear ? usable_levels(t) : (base_level_usable(t) ? 1 : 0);
    if (levels == 0) return empty_colour<N>();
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
    const TextureLevel& l = t.levels[std::clamp(level, 0, levels - 1)];
    const Int<N> index = clamp_index(y, l.height) * Int<N>(l.width) + clamp_index(x, l.width);
    if (t.format == TextureFormat::r32f)
        return finish<N, TextureFormat::r32f>(load_raw<N, TextureFormat::r32f>(l, index));
    return finish<N, TextureFormat::rgba8>(load_raw<N, TextureFormat::rgba8>(l, index));
}

}  // namespace tessera
