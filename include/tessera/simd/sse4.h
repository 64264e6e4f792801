// Width-4 lanes on SSE4.1: Float<4> is an __m128, Int<4> an __m128i, and Mask<4> an __m128 whose
// lanes are all ones (true) or all zeros (false), the form the compare instructions produce and
// blendv consumes.
//
// Every operation matches scalar.h lane by lane, bit for bit. Besides the scalar interface, each
// type exposes its register as `v` and an explicit constructor from it, as Float<1> exposes its
// float; only the SIMD headers are meant to use them.
#pragma once

#include <immintrin.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "tessera/simd/lane_types.h"
#include "tessera/simd/scalar.h"
#include "tessera/simd/target.h"

// Compiled for sse4.1 whatever the translation unit's flags, so that any program can hold these
// lanes and a library built for baseline x86-64 can choose them at run time; a function that uses
// them must be compiled for the same instructions (kernels, or a TU built with the flags).
TESSERA_TARGET_PUSH("sse4.1")
// GCC does not apply the pragma to friend functions defined in a class: they say it themselves.
#define TESSERA_LANES_TARGET [[gnu::target("sse4.1")]]

namespace tessera::simd {

template <>
struct Mask<4> {
    static constexpr int lanes = 4;
    __m128 v = _mm_setzero_ps();

    Mask() = default;
    explicit Mask(__m128 x) : v(x) {}
    Mask(bool b) : v(_mm_castsi128_ps(_mm_set1_epi32(b ? -1 : 0))) {}
    static Mask from_bits(uint32_t bits) {
        // Each lane tests its own bit, so bits above lane 3 are ignored as in Mask<1>.
        const __m128i lane_bit = _mm_setr_epi32(1, 2, 4, 8);
        const __m128i sel = _mm_and_si128(_mm_set1_epi32(int32_t(bits)), lane_bit);
        return Mask(_mm_castsi128_ps(_mm_cmpeq_epi32(sel, lane_bit)));
    }
    uint32_t bits() const { return uint32_t(_mm_movemask_ps(v)); }
    bool lane(int i) const { return (bits() >> i) & 1u; }

    TESSERA_LANES_TARGET friend Mask operator&(Mask a, Mask b) {
        return Mask(_mm_and_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask operator|(Mask a, Mask b) { return Mask(_mm_or_ps(a.v, b.v)); }
    TESSERA_LANES_TARGET friend Mask operator^(Mask a, Mask b) {
        return Mask(_mm_xor_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask operator~(Mask a) {
        return Mask(_mm_xor_ps(a.v, Mask(true).v));
    }
    TESSERA_LANES_TARGET friend Mask and_not(Mask a, Mask b) {
        return Mask(_mm_andnot_ps(a.v, b.v));
    }  // ~a & b
    Mask& operator&=(Mask o) { return *this = *this & o; }
    Mask& operator|=(Mask o) { return *this = *this | o; }
};

inline bool any(Mask<4> m) { return m.bits() != 0; }
inline bool all(Mask<4> m) { return m.bits() == 0xFu; }
inline bool none(Mask<4> m) { return m.bits() == 0; }
inline int popcount(Mask<4> m) { return std::popcount(m.bits()); }

template <>
struct Int<4> {
    static constexpr int lanes = 4;
    __m128i v;

    Int() = default;
    Int(int32_t x) : v(_mm_set1_epi32(x)) {}
    explicit Int(__m128i x) : v(x) {}
    static Int load(const int32_t* p) {
        return Int(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
    }
    void store(int32_t* p) const { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
    static Int iota() { return Int(_mm_setr_epi32(0, 1, 2, 3)); }
    int32_t lane(int i) const {
        alignas(16) int32_t t[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(t), v);
        return t[i];
    }

    TESSERA_LANES_TARGET friend Int operator+(Int a, Int b) { return Int(_mm_add_epi32(a.v, b.v)); }
    TESSERA_LANES_TARGET friend Int operator-(Int a, Int b) { return Int(_mm_sub_epi32(a.v, b.v)); }
    TESSERA_LANES_TARGET friend Int operator*(Int a, Int b) {
        return Int(_mm_mullo_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator-(Int a) {
        return Int(_mm_sub_epi32(_mm_setzero_si128(), a.v));
    }
    TESSERA_LANES_TARGET friend Int operator&(Int a, Int b) { return Int(_mm_and_si128(a.v, b.v)); }
    TESSERA_LANES_TARGET friend Int operator|(Int a, Int b) { return Int(_mm_or_si128(a.v, b.v)); }
    TESSERA_LANES_TARGET friend Int operator^(Int a, Int b) { return Int(_mm_xor_si128(a.v, b.v)); }
    TESSERA_LANES_TARGET friend Int operator~(Int a) {
        return Int(_mm_xor_si128(a.v, _mm_set1_epi32(-1)));
    }
    TESSERA_LANES_TARGET friend Int operator<<(Int a, int n) { return Int(_mm_slli_epi32(a.v, n)); }
    TESSERA_LANES_TARGET friend Int operator>>(Int a, int n) { return Int(_mm_srai_epi32(a.v, n)); }
    TESSERA_LANES_TARGET friend Int shift_right_logical(Int a, int n) {
        return Int(_mm_srli_epi32(a.v, n));
    }
    Int& operator+=(Int o) { return *this = *this + o; }
    Int& operator-=(Int o) { return *this = *this - o; }

    // SSE has only == and > on integers; the rest are swaps and complements of those.
    TESSERA_LANES_TARGET friend Mask<4> operator==(Int a, Int b) {
        return as_mask(_mm_cmpeq_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<4> operator!=(Int a, Int b) { return ~(a == b); }
    TESSERA_LANES_TARGET friend Mask<4> operator<(Int a, Int b) {
        return as_mask(_mm_cmpgt_epi32(b.v, a.v));
    }
    TESSERA_LANES_TARGET friend Mask<4> operator<=(Int a, Int b) { return ~(a > b); }
    TESSERA_LANES_TARGET friend Mask<4> operator>(Int a, Int b) {
        return as_mask(_mm_cmpgt_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<4> operator>=(Int a, Int b) { return ~(a < b); }

  private:
    static Mask<4> as_mask(__m128i m) { return Mask<4>(_mm_castsi128_ps(m)); }
};

inline Int<4> min(Int<4> a, Int<4> b) { return Int<4>(_mm_min_epi32(a.v, b.v)); }
inline Int<4> max(Int<4> a, Int<4> b) { return Int<4>(_mm_max_epi32(a.v, b.v)); }
// As scalar.h's: the high halves are 0, so each lane's sum of two 16-bit products is a * b.
inline Int<4> multiply_small(Int<4> a, Int<4> b) { return Int<4>(_mm_madd_epi16(a.v, b.v)); }
inline Int<4> select(Mask<4> m, Int<4> a, Int<4> b) {
    return Int<4>(
        _mm_castps_si128(_mm_blendv_ps(_mm_castsi128_ps(b.v), _mm_castsi128_ps(a.v), m.v)));
}
// SSE4.1 has no gather, and four scalar loads are no slower than a 4-wide hardware gather.
inline Int<4> gather(const int32_t* base, Int<4> index) {
    alignas(16) int32_t i[4];
    index.store(i);
    return Int<4>(_mm_setr_epi32(load_unaliased(base, i[0]), load_unaliased(base, i[1]),
                                 load_unaliased(base, i[2]), load_unaliased(base, i[3])));
}
inline Int<4> gather(const int32_t* base, Int<4> index, Mask<4> m) {
    alignas(16) int32_t i[4], r[4] = {};
    index.store(i);
    for (uint32_t b = m.bits(); b != 0; b &= b - 1) {
        const int l = std::countr_zero(b);
        r[l] = load_unaliased(base, i[l]);
    }
    return Int<4>::load(r);
}
inline void scatter(int32_t* base, Int<4> index, Mask<4> m, Int<4> x) {
    alignas(16) int32_t i[4], v[4];
    index.store(i);
    x.store(v);
    for (uint32_t b = m.bits(); b != 0; b &= b - 1) {
        const int l = std::countr_zero(b);
        std::memcpy(base + i[l], &v[l], 4);
    }
}
// base[index] and base[index + 1] of every lane: one 64-bit load a lane.
[[gnu::always_inline]] inline void gather_pair(const int32_t* base, Int<4> index, Int<4>& first,
                                               Int<4>& second) {
    alignas(16) int32_t i[4];
    index.store(i);
    const __m128i lo =
        _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(base + i[0])),
                           _mm_loadl_epi64(reinterpret_cast<const __m128i*>(base + i[1])));
    const __m128i hi =
        _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(base + i[2])),
                           _mm_loadl_epi64(reinterpret_cast<const __m128i*>(base + i[3])));
    first = Int<4>(_mm_castps_si128(
        _mm_shuffle_ps(_mm_castsi128_ps(lo), _mm_castsi128_ps(hi), _MM_SHUFFLE(2, 0, 2, 0))));
    second = Int<4>(_mm_castps_si128(
        _mm_shuffle_ps(_mm_castsi128_ps(lo), _mm_castsi128_ps(hi), _MM_SHUFFLE(3, 1, 3, 1))));
}
inline void store_masked(int32_t* p, Mask<4> m, Int<4> x) {
#ifdef __AVX2__
    _mm_maskstore_epi32(p, _mm_castps_si128(m.v), x.v);
#else
    // No masked store before AVX (maskmovdqu bypasses the cache), so store the active lanes one
    // by one: inactive lanes must not be touched, not even rewritten with their own value.
    alignas(16) int32_t t[4];
    x.store(t);
    for (uint32_t b = m.bits(); b != 0; b &= b - 1) {
        const int i = std::countr_zero(b);
        p[i] = t[i];
    }
#endif
}

template <>
struct Float<4> {
    static constexpr int lanes = 4;
    __m128 v;

    Float() = default;
    Float(float x) : v(_mm_set1_ps(x)) {}
    explicit Float(__m128 x) : v(x) {}
    static Float load(const float* p) { return Float(_mm_loadu_ps(p)); }
    void store(float* p) const { _mm_storeu_ps(p, v); }
    static Float iota() { return Float(_mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f)); }
    float lane(int i) const {
        alignas(16) float t[4];
        _mm_store_ps(t, v);
        return t[i];
    }

    TESSERA_LANES_TARGET friend Float operator+(Float a, Float b) {
        return Float(_mm_add_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Float operator-(Float a, Float b) {
        return Float(_mm_sub_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Float operator*(Float a, Float b) {
        return Float(_mm_mul_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Float operator/(Float a, Float b) {
        return Float(_mm_div_ps(a.v, b.v));
    }
    // A sign flip, not 0 - a, so that -(+0) is -0 and NaNs keep their payload, as in C++.
    TESSERA_LANES_TARGET friend Float operator-(Float a) {
        return Float(_mm_xor_ps(a.v, _mm_set1_ps(-0.0f)));
    }
    Float& operator+=(Float o) { return *this = *this + o; }
    Float& operator-=(Float o) { return *this = *this - o; }
    Float& operator*=(Float o) { return *this = *this * o; }
    Float& operator/=(Float o) { return *this = *this / o; }

    // cmpneq is the unordered predicate, hence true on NaN; the others are ordered.
    TESSERA_LANES_TARGET friend Mask<4> operator==(Float a, Float b) {
        return Mask<4>(_mm_cmpeq_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<4> operator!=(Float a, Float b) {
        return Mask<4>(_mm_cmpneq_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<4> operator<(Float a, Float b) {
        return Mask<4>(_mm_cmplt_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<4> operator<=(Float a, Float b) {
        return Mask<4>(_mm_cmple_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<4> operator>(Float a, Float b) {
        return Mask<4>(_mm_cmpgt_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<4> operator>=(Float a, Float b) {
        return Mask<4>(_mm_cmpge_ps(a.v, b.v));
    }
};

inline Float<4> min(Float<4> a, Float<4> b) { return Float<4>(_mm_min_ps(a.v, b.v)); }
inline Float<4> max(Float<4> a, Float<4> b) { return Float<4>(_mm_max_ps(a.v, b.v)); }
inline Float<4> abs(Float<4> a) { return Float<4>(_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)); }
inline Float<4> sqrt(Float<4> a) { return Float<4>(_mm_sqrt_ps(a.v)); }
inline Float<4> floor(Float<4> a) {
    return Float<4>(_mm_round_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
}
inline Float<4> ceil(Float<4> a) {
    return Float<4>(_mm_round_ps(a.v, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC));
}
// In the current rounding mode, as nearbyint() at width 1: ties to even under the default MXCSR.
inline Float<4> round(Float<4> a) {
    return Float<4>(_mm_round_ps(a.v, _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC));
}
inline Float<4> fma(Float<4> a, Float<4> b, Float<4> c) {
#ifdef __FMA__
    return Float<4>(_mm_fmadd_ps(a.v, b.v, c.v));
#else
    // Without FMA hardware only libm's fma rounds once; slow, but the result must be exact.
    alignas(16) float x[4], y[4], z[4];
    a.store(x);
    b.store(y);
    c.store(z);
    for (int i = 0; i < 4; ++i) x[i] = std::fma(x[i], y[i], z[i]);
    return Float<4>::load(x);
#endif
}
inline Float<4> select(Mask<4> m, Float<4> a, Float<4> b) {
    return Float<4>(_mm_blendv_ps(b.v, a.v, m.v));
}
inline Float<4> gather(const float* base, Int<4> index) {
    alignas(16) int32_t i[4];
    index.store(i);
    return Float<4>(_mm_setr_ps(base[i[0]], base[i[1]], base[i[2]], base[i[3]]));
}
// out[k] = base[index + k] for k = 0..3, in every lane: one 128-bit load a lane, transposed.
[[gnu::always_inline]] inline void gather_quad(const float* base, Int<4> index,
                                               Float<4> (&out)[4]) {
    alignas(16) int32_t i[4];
    index.store(i);
    __m128 r0 = _mm_loadu_ps(base + i[0]), r1 = _mm_loadu_ps(base + i[1]);
    __m128 r2 = _mm_loadu_ps(base + i[2]), r3 = _mm_loadu_ps(base + i[3]);
    _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
    out[0] = Float<4>(r0);
    out[1] = Float<4>(r1);
    out[2] = Float<4>(r2);
    out[3] = Float<4>(r3);
}
// Only the lanes of m are read; the others are 0.
inline Float<4> gather(const float* base, Int<4> index, Mask<4> m) {
    alignas(16) int32_t i[4];
    alignas(16) float v[4] = {};
    index.store(i);
    for (uint32_t b = m.bits(); b != 0; b &= b - 1)
        v[std::countr_zero(b)] = base[i[std::countr_zero(b)]];
    return Float<4>::load(v);
}
inline void store_masked(float* p, Mask<4> m, Float<4> x) {
#ifdef __AVX__
    _mm_maskstore_ps(p, _mm_castps_si128(m.v), x.v);
#else
    alignas(16) float t[4];
    x.store(t);
    for (uint32_t b = m.bits(); b != 0; b &= b - 1) {
        const int i = std::countr_zero(b);
        p[i] = t[i];
    }
#endif
}
// |a| < inf is false for both infinities and, being ordered, for NaN.
inline Mask<4> is_finite(Float<4> a) {
    return Mask<4>(_mm_cmplt_ps(abs(a).v, _mm_set1_ps(INFINITY)));
}

// cvt(t)ps2dq already return INT32_MIN for NaN and out-of-range lanes.
inline Int<4> truncate_to_int(Float<4> a) { return Int<4>(_mm_cvttps_epi32(a.v)); }
inline Int<4> round_to_int(Float<4> a) { return Int<4>(_mm_cvtps_epi32(a.v)); }
inline Float<4> to_float(Int<4> a) { return Float<4>(_mm_cvtepi32_ps(a.v)); }
inline Int<4> bit_cast_to_int(Float<4> a) { return Int<4>(_mm_castps_si128(a.v)); }
inline Float<4> bit_cast_to_float(Int<4> a) { return Float<4>(_mm_castsi128_ps(a.v)); }

inline float reduce_min(Float<4> a) {
    const __m128 m = _mm_min_ps(a.v, _mm_movehl_ps(a.v, a.v));
    return _mm_cvtss_f32(_mm_min_ss(m, _mm_shuffle_ps(m, m, 1)));
}
inline float reduce_max(Float<4> a) {
    const __m128 m = _mm_max_ps(a.v, _mm_movehl_ps(a.v, a.v));
    return _mm_cvtss_f32(_mm_max_ss(m, _mm_shuffle_ps(m, m, 1)));
}

}  // namespace tessera::simd

#undef TESSERA_LANES_TARGET
TESSERA_TARGET_POP()
