// Transcendental functions over lanes: log2, exp2 and pow, built only from the lane operations.
//
// The float overloads run the very same algorithm (through Float<1>), and every lane operation
// is IEEE-exact at every width, so log2(x) gives the same bits for a float as for any lane of a
// Float<N> holding x. That is what lets the reference pipeline and the SIMD pipeline agree.
//
// Accuracy (checked by tests/texture/simd_functions_test.cpp against the double-precision std::
// functions over the whole float range; the worst errors seen there in brackets):
//   log2(x):   |error| <= 1.5e-7 * max(1, |log2 x|) [7.5e-8], and relative error <= 1e-6 near
//              x = 1 where the result is small; exact for powers of two (subnormals included).
//              log2(+0 or -0) = -inf, log2(+inf) = +inf, log2(x < 0 or NaN) = NaN.
//   exp2(x):   relative error <= 1.5e-7 [8.9e-8]; exact for integer x. exp2(x) overflows to
//              +inf from x = 128, gives subnormals below -126 and 0 below about -150;
//              exp2(NaN) = NaN.
//   pow(x, y): exp2(y * log2(x)) for x > 0, so its relative error grows with the size of the
//              result's exponent: <= 2.5e-7 * (1 + |y * log2 x|) [1.5e-7 * (...)], i.e.
//              <= 5e-7 for results between 1/4 and 4 [2.1e-7] and about 3e-5 at the ends of the
//              float range. pow(x, 0) = 1 for every x; pow(0, y > 0) = 0; x < 0 gives NaN.
#pragma once

#include <cstdint>
#include <limits>

#include "tessera/simd/lanes.h"

namespace tessera::simd {

template <int N>
inline Float<N> log2(Float<N> x) {
    using F = Float<N>;
    using I = Int<N>;
    // Subnormals have no implicit leading bit: scale them into the normal range first so the
    // exponent field means what it says.
    const Mask<N> subnormal = x < F(0x1p-126f);
    const F xs = select(subnormal, x * F(0x1p23f), x);
    const I bits = bit_cast_to_int(xs);
    I e = (shift_right_logical(bits, 23) & I(0xff)) - I(127) - select(subnormal, I(23), I(0));
    F m = bit_cast_to_float((bits & I(0x007fffff)) | I(0x3f800000));  // [1, 2)
    // Centre the mantissa on 1 so that |f| <= 0.414 and the series below converges fast.
    const Mask<N> high = m > F(1.41421356f);
    m = select(high, m * F(0.5f), m);
    e = e + select(high, I(1), I(0));
    const F f = m - F(1.0f);  // exact (Sterbenz)
    // ln(1 + f) = 2 atanh(s), s = f / (2 + f), |s| <= 0.1716: the odd series to s^9 leaves a
    // relative truncation error below 3e-9. Keeping the s factor outside keeps the result
    // relatively accurate near x = 1.
    const F s = f / (F(2.0f) + f);
    const F s2 = s * s;
    const F p =
        (((F(1.0f / 9.0f) * s2 + F(1.0f / 7.0f)) * s2 + F(1.0f / 5.0f)) * s2 + F(1.0f / 3.0f)) * s2;
    const F two_log2e = F(2.88539008f);  // 2 / ln 2
    const F log2m = s * two_log2e + (s * two_log2e) * p;
    F r = to_float(e) + log2m;

    const float inf = std::numeric_limits<float>::infinity();
    r = select(x == F(0.0f), F(-inf), r);
    r = select(x == F(inf), F(inf), r);
    r = select(x >= F(0.0f), r, F(std::numeric_limits<float>::quiet_NaN()));  // < 0 and NaN
    return r;
}

template <int N>
inline Float<N> exp2(Float<N> x) {
    using F = Float<N>;
    using I = Int<N>;
    // Anything beyond +-160 is +inf or 0 already; the clamp keeps the exponent arithmetic in
    // range (NaN becomes -160 here and is put back at the end).
    const F xc = min(max(x, F(-160.0f)), F(160.0f));
    const F n = round(xc);
    const F f = xc - n;  // [-0.5, 0.5], exact
    // 2^f = sum (ln 2)^k / k! f^k; the first dropped term is below 6e-9.
    F p = F(1.52527338e-5f);
    p = p * f + F(1.54035304e-4f);
    p = p * f + F(1.33335581e-3f);
    p = p * f + F(9.61812911e-3f);
    p = p * f + F(5.55041087e-2f);
    p = p * f + F(2.40226507e-1f);
    p = p * f + F(6.93147181e-1f);
    p = p * f + F(1.0f);
    // Scale by 2^n in two exact steps so that 2^n itself never needs to be a subnormal or
    // overflow: the last multiplication rounds once, into the subnormals or to inf if need be.
    const I ni = truncate_to_int(n);
    const I n1 = ni >> 1;
    const I n2 = ni - n1;
    const F scale1 = bit_cast_to_float((n1 + I(127)) << 23);
    const F scale2 = bit_cast_to_float((n2 + I(127)) << 23);
    const F r = (p * scale1) * scale2;
    return select(x != x, x, r);
}

// x^y for x > 0 (x = 0 with y > 0 gives 0; x < 0 gives NaN).
template <int N>
inline Float<N> pow(Float<N> x, Float<N> y) {
    const Float<N> r = exp2(y * log2(x));
    return select(y == Float<N>(0.0f), Float<N>(1.0f), r);
}

inline float log2(float x) { return log2(Float<1>(x)).v; }
inline float exp2(float x) { return exp2(Float<1>(x)).v; }
inline float pow(float x, float y) { return pow(Float<1>(x), Float<1>(y)).v; }

}  // namespace tessera::simd
