// A slow reference for IEEE binary16 ("half"), written from the definition and independent of
// tessera/math/half.h: a half's value decoded with ldexp, and float -> half as the nearest value
// in the sorted table of every finite half (ties to the even one, 65536 standing for infinity),
// compared in double, where the midpoint of two neighbouring halves is exact.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace tessera::test {

inline bool half_is_nan(uint16_t h) { return (h & 0x7c00u) == 0x7c00u && (h & 0x03ffu) != 0; }

// The value of a half that is not a NaN, from its fields.
inline double ref_half_value(uint16_t h) {
    const int exponent = (h >> 10) & 0x1f;
    const int mantissa = h & 0x3ff;
    const double sign = (h & 0x8000u) ? -1.0 : 1.0;
    if (exponent == 0x1f) return sign * std::numeric_limits<double>::infinity();
    if (exponent == 0) return sign * std::ldexp(double(mantissa), -24);
    return sign * std::ldexp(double(1024 + mantissa), exponent - 25);
}

// Every non-negative finite half by increasing value (its bits increase with it), then 65536:
// the next value an unbounded exponent would have, which rounds to infinity (bits 0x7c00).
struct HalfTable {
    std::vector<double> values;
    HalfTable() {
        for (uint32_t h = 0; h <= 0x7bffu; ++h) values.push_back(ref_half_value(uint16_t(h)));
        values.push_back(65536.0);
    }
};

inline const HalfTable& half_table() {
    static const HalfTable table;
    return table;
}

// Round to nearest, ties to even, of a float to a half; a NaN becomes the quiet NaN 0x7e00 with
// its sign, as half.h specifies.
inline uint16_t ref_half_from_float(float f) {
    const uint16_t sign = std::signbit(f) ? 0x8000u : 0u;
    if (std::isnan(f)) return uint16_t(sign | 0x7e00u);
    const double a = std::fabs(double(f));
    const std::vector<double>& v = half_table().values;
    if (a >= v.back()) return uint16_t(sign | 0x7c00u);
    // v[hi - 1] <= a < v[hi]
    const size_t hi = size_t(std::upper_bound(v.begin(), v.end(), a) - v.begin());
    const size_t lo = hi - 1;
    const double mid = (v[lo] + v[hi]) / 2.0;  // exact: one bit more than a half has
    size_t nearest;
    if (a < mid)
        nearest = lo;
    else if (a > mid)
        nearest = hi;
    else
        nearest = (lo % 2 == 0) ? lo : hi;  // the even mantissa (the bits are the index)
    return uint16_t(sign | uint16_t(nearest));
}

}  // namespace tessera::test
