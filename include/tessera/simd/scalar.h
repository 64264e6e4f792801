// Width-1 lanes: plain C++ on one float / int / bool.
//
// This file is also the specification of the lane interface: the SSE4.1 (4), AVX2 (8) and
// AVX-512 (16) types implement exactly the same operations with exactly the same results per
// lane (IEEE-exact arithmetic, x86 semantics for min/max with NaN and for out-of-range
// conversions), and tests/simd checks every operation at every width against this one.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "tessera/simd/lane_types.h"

namespace tessera::simd {

template <>
struct Mask<1> {
    static constexpr int lanes = 1;
    bool v = false;

    Mask() = default;
    Mask(bool b) : v(b) {}
    static Mask from_bits(uint32_t bits) { return Mask(bits & 1u); }
    uint32_t bits() const { return v ? 1u : 0u; }
    bool lane(int) const { return v; }

    friend Mask operator&(Mask a, Mask b) { return a.v && b.v; }
    friend Mask operator|(Mask a, Mask b) { return a.v || b.v; }
    friend Mask operator^(Mask a, Mask b) { return a.v != b.v; }
    friend Mask operator~(Mask a) { return !a.v; }
    friend Mask and_not(Mask a, Mask b) { return !a.v && b.v; }  // ~a & b
    Mask& operator&=(Mask o) { return *this = *this & o; }
    Mask& operator|=(Mask o) { return *this = *this | o; }
};

inline bool any(Mask<1> m) { return m.v; }
inline bool all(Mask<1> m) { return m.v; }
inline bool none(Mask<1> m) { return !m.v; }
inline int popcount(Mask<1> m) { return m.v ? 1 : 0; }

template <>
struct Int<1> {
    static constexpr int lanes = 1;
    int32_t v;

    Int() = default;
    Int(int32_t x) : v(x) {}
    static Int load(const int32_t* p) { return Int(p[0]); }
    void store(int32_t* p) const { p[0] = v; }
    static Int iota() { return Int(0); }
    int32_t lane(int) const { return v; }

    // Arithmetic wraps modulo 2^32, as the vector instructions do.
    friend Int operator+(Int a, Int b) { return wrap(uint32_t(a.v) + uint32_t(b.v)); }
    friend Int operator-(Int a, Int b) { return wrap(uint32_t(a.v) - uint32_t(b.v)); }
    friend Int operator*(Int a, Int b) { return wrap(uint32_t(a.v) * uint32_t(b.v)); }
    friend Int operator-(Int a) { return wrap(0u - uint32_t(a.v)); }
    friend Int operator&(Int a, Int b) { return a.v & b.v; }
    friend Int operator|(Int a, Int b) { return a.v | b.v; }
    friend Int operator^(Int a, Int b) { return a.v ^ b.v; }
    friend Int operator~(Int a) { return ~a.v; }
    // Shifts by a count in [0, 31]: left, arithmetic right, logical right.
    friend Int operator<<(Int a, int n) { return wrap(uint32_t(a.v) << n); }
    friend Int operator>>(Int a, int n) { return a.v >> n; }
    friend Int shift_right_logical(Int a, int n) { return wrap(uint32_t(a.v) >> n); }
    Int& operator+=(Int o) { return *this = *this + o; }
    Int& operator-=(Int o) { return *this = *this - o; }

    friend Mask<1> operator==(Int a, Int b) { return a.v == b.v; }
    friend Mask<1> operator!=(Int a, Int b) { return a.v != b.v; }
    friend Mask<1> operator<(Int a, Int b) { return a.v < b.v; }
    friend Mask<1> operator<=(Int a, Int b) { return a.v <= b.v; }
    friend Mask<1> operator>(Int a, Int b) { return a.v > b.v; }
    friend Mask<1> operator>=(Int a, Int b) { return a.v >= b.v; }

    static Int wrap(uint32_t u) {
        int32_t r;
        std::memcpy(&r, &u, 4);
        return r;
    }
};

inline Int<1> min(Int<1> a, Int<1> b) { return a.v < b.v ? a : b; }
inline Int<1> max(Int<1> a, Int<1> b) { return a.v > b.v ? a : b; }
// a * b for lanes of a and b in [0, 2^15): a texel's row times a level's width. The wider lanes
// multiply 16-bit halves (PMADDWD, a third of PMULLD's latency) where their ISA has it.
inline Int<1> multiply_small(Int<1> a, Int<1> b) { return a * b; }
inline Int<1> select(Mask<1> m, Int<1> a, Int<1> b) { return m.v ? a : b; }
// Loads through memcpy: gathers also read texels stored as other types (Rgba8), which a plain
// int32_t access would not be allowed to alias.
inline int32_t load_unaliased(const int32_t* base, int32_t index) {
    int32_t r;
    std::memcpy(&r, base + index, 4);
    return r;
}
inline Int<1> gather(const int32_t* base, Int<1> index) { return load_unaliased(base, index.v); }
// base[index] and base[index + 1] of every lane (on wider lanes, one 64-bit read a lane).
inline void gather_pair(const int32_t* base, Int<1> index, Int<1>& first, Int<1>& second) {
    first = load_unaliased(base, index.v);
    second = load_unaliased(base, index.v + 1);
}
inline void store_masked(int32_t* p, Mask<1> m, Int<1> x) {
    if (m.v) p[0] = x.v;
}
// Only the lanes of m are read; the others are 0.
inline Int<1> gather(const int32_t* base, Int<1> index, Mask<1> m) {
    return m.v ? load_unaliased(base, index.v) : 0;
}
// base[index] = x for the lanes of m, whose indices must differ (through memcpy, as gathers read).
inline void scatter(int32_t* base, Int<1> index, Mask<1> m, Int<1> x) {
    if (m.v) std::memcpy(base + index.v, &x.v, 4);
}

template <>
struct Float<1> {
    static constexpr int lanes = 1;
    float v;

    Float() = default;
    Float(float x) : v(x) {}
    static Float load(const float* p) { return Float(p[0]); }
    void store(float* p) const { p[0] = v; }
    static Float iota() { return Float(0.0f); }
    float lane(int) const { return v; }

    friend Float operator+(Float a, Float b) { return a.v + b.v; }
    friend Float operator-(Float a, Float b) { return a.v - b.v; }
    friend Float operator*(Float a, Float b) { return a.v * b.v; }
    friend Float operator/(Float a, Float b) { return a.v / b.v; }
    friend Float operator-(Float a) { return -a.v; }
    Float& operator+=(Float o) { return *this = *this + o; }
    Float& operator-=(Float o) { return *this = *this - o; }
    Float& operator*=(Float o) { return *this = *this * o; }
    Float& operator/=(Float o) { return *this = *this / o; }

    // Ordered comparisons: false when either side is NaN, except != which is then true.
    friend Mask<1> operator==(Float a, Float b) { return a.v == b.v; }
    friend Mask<1> operator!=(Float a, Float b) { return a.v != b.v; }
    friend Mask<1> operator<(Float a, Float b) { return a.v < b.v; }
    friend Mask<1> operator<=(Float a, Float b) { return a.v <= b.v; }
    friend Mask<1> operator>(Float a, Float b) { return a.v > b.v; }
    friend Mask<1> operator>=(Float a, Float b) { return a.v >= b.v; }
};

// x86 minps/maxps semantics: when either input is NaN the second one is returned.
inline Float<1> min(Float<1> a, Float<1> b) { return a.v < b.v ? a : b; }
inline Float<1> max(Float<1> a, Float<1> b) { return a.v > b.v ? a : b; }
inline Float<1> abs(Float<1> a) { return std::fabs(a.v); }
inline Float<1> sqrt(Float<1> a) { return std::sqrt(a.v); }
inline Float<1> floor(Float<1> a) { return std::floor(a.v); }
inline Float<1> ceil(Float<1> a) { return std::ceil(a.v); }
inline Float<1> round(Float<1> a) { return std::nearbyint(a.v); }  // to nearest, ties to even
inline Float<1> fma(Float<1> a, Float<1> b, Float<1> c) { return std::fma(a.v, b.v, c.v); }
inline Float<1> select(Mask<1> m, Float<1> a, Float<1> b) { return m.v ? a : b; }
inline Float<1> gather(const float* base, Int<1> index) { return base[index.v]; }
// out[k] = base[index + k] for k = 0..3 (on wider lanes, one 128-bit read a lane).
inline void gather_quad(const float* base, Int<1> index, Float<1> (&out)[4]) {
    for (int k = 0; k < 4; ++k) out[k] = base[index.v + k];
}
// Only the lanes of m are read; the others are 0.
inline Float<1> gather(const float* base, Int<1> index, Mask<1> m) {
    return m.v ? base[index.v] : 0.0f;
}
inline void store_masked(float* p, Mask<1> m, Float<1> x) {
    if (m.v) p[0] = x.v;
}
inline Mask<1> is_finite(Float<1> a) { return std::isfinite(a.v); }

// Conversions. Out of range and NaN give INT32_MIN, as cvt(t)ps2dq does.
inline int32_t detail_float_to_int(float f) {
    if (!(f >= -2147483648.0f && f < 2147483648.0f)) return INT32_MIN;
    return int32_t(f);
}
inline Int<1> truncate_to_int(Float<1> a) { return detail_float_to_int(a.v); }
inline Int<1> round_to_int(Float<1> a) { return detail_float_to_int(std::nearbyint(a.v)); }
inline Float<1> to_float(Int<1> a) { return float(a.v); }
inline Int<1> bit_cast_to_int(Float<1> a) {
    int32_t r;
    std::memcpy(&r, &a.v, 4);
    return r;
}
inline Float<1> bit_cast_to_float(Int<1> a) {
    float r;
    std::memcpy(&r, &a.v, 4);
    return r;
}

// The smallest / largest lane. Undefined if a lane is NaN; when the result is zero and the lanes
// hold both +0 and -0, either zero may come back (the wider types reduce in a tree).
inline float reduce_min(Float<1> a) { return a.v; }
inline float reduce_max(Float<1> a) { return a.v; }

}  // namespace tessera::simd
