// Width-8 lanes on AVX2 + FMA: Float<8> is an __m256, Int<8> an __m256i, and Mask<8> an __m256
// whose lanes are all ones (true) or all zeros (false).
//
// Every operation matches scalar.h lane by lane, bit for bit. As in sse4.h, each type also
// exposes its register as `v` and an explicit constructor from it, for the SIMD headers' use.
#pragma once

#include <immintrin.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "tessera/simd/lane_types.h"
#include "tessera/simd/scalar.h"
#include "tessera/simd/sse4.h"  // the reductions finish on the 4-lane halves
#include "tessera/simd/target.h"

// Compiled for sse4.1,avx2,fma whatever the translation unit's flags, so that any program can hold
// these lanes and a library built for baseline x86-64 can choose them at run time; a function that
// uses them must be compiled for the same instructions (kernels, or a TU built with the flags).
TESSERA_TARGET_PUSH("sse4.1,avx2,fma")
// GCC does not apply the pragma to friend functions defined in a class: they say it themselves.
#define TESSERA_LANES_TARGET [[gnu::target("sse4.1,avx2,fma")]]

namespace tessera::simd {

template <>
struct Mask<8> {
    static constexpr int lanes = 8;
    __m256 v = _mm256_setzero_ps();

    Mask() = default;
    explicit Mask(__m256 x) : v(x) {}
    Mask(bool b) : v(_mm256_castsi256_ps(_mm256_set1_epi32(b ? -1 : 0))) {}
    static Mask from_bits(uint32_t bits) {
        const __m256i lane_bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        const __m256i sel = _mm256_and_si256(_mm256_set1_epi32(int32_t(bits)), lane_bit);
        return Mask(_mm256_castsi256_ps(_mm256_cmpeq_epi32(sel, lane_bit)));
    }
    uint32_t bits() const { return uint32_t(_mm256_movemask_ps(v)); }
    bool lane(int i) const { return (bits() >> i) & 1u; }

    TESSERA_LANES_TARGET friend Mask operator&(Mask a, Mask b) {
        return Mask(_mm256_and_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask operator|(Mask a, Mask b) {
        return Mask(_mm256_or_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask operator^(Mask a, Mask b) {
        return Mask(_mm256_xor_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask operator~(Mask a) {
        return Mask(_mm256_xor_ps(a.v, Mask(true).v));
    }
    TESSERA_LANES_TARGET friend Mask and_not(Mask a, Mask b) {
        return Mask(_mm256_andnot_ps(a.v, b.v));
    }  // ~a & b
    Mask& operator&=(Mask o) { return *this = *this & o; }
    Mask& operator|=(Mask o) { return *this = *this | o; }
};

inline bool any(Mask<8> m) { return m.bits() != 0; }
inline bool all(Mask<8> m) { return m.bits() == 0xFFu; }
inline bool none(Mask<8> m) { return m.bits() == 0; }
inline int popcount(Mask<8> m) { return std::popcount(m.bits()); }

template <>
struct Int<8> {
    static constexpr int lanes = 8;
    __m256i v;

    Int() = default;
    Int(int32_t x) : v(_mm256_set1_epi32(x)) {}
    explicit Int(__m256i x) : v(x) {}
    static Int load(const int32_t* p) {
        return Int(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
    }
    void store(int32_t* p) const { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
    static Int iota() { return Int(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)); }
    int32_t lane(int i) const {
        alignas(32) int32_t t[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(t), v);
        return t[i];
    }

    TESSERA_LANES_TARGET friend Int operator+(Int a, Int b) {
        return Int(_mm256_add_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator-(Int a, Int b) {
        return Int(_mm256_sub_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator*(Int a, Int b) {
        return Int(_mm256_mullo_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator-(Int a) {
        return Int(_mm256_sub_epi32(_mm256_setzero_si256(), a.v));
    }
    TESSERA_LANES_TARGET friend Int operator&(Int a, Int b) {
        return Int(_mm256_and_si256(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator|(Int a, Int b) {
        return Int(_mm256_or_si256(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator^(Int a, Int b) {
        return Int(_mm256_xor_si256(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator~(Int a) {
        return Int(_mm256_xor_si256(a.v, _mm256_set1_epi32(-1)));
    }
    TESSERA_LANES_TARGET friend Int operator<<(Int a, int n) {
        return Int(_mm256_slli_epi32(a.v, n));
    }
    TESSERA_LANES_TARGET friend Int operator>>(Int a, int n) {
        return Int(_mm256_srai_epi32(a.v, n));
    }
    TESSERA_LANES_TARGET friend Int shift_right_logical(Int a, int n) {
        return Int(_mm256_srli_epi32(a.v, n));
    }
    Int& operator+=(Int o) { return *this = *this + o; }
    Int& operator-=(Int o) { return *this = *this - o; }

    // AVX2 has only == and > on integers; the rest are swaps and complements of those.
    TESSERA_LANES_TARGET friend Mask<8> operator==(Int a, Int b) {
        return as_mask(_mm256_cmpeq_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<8> operator!=(Int a, Int b) { return ~(a == b); }
    TESSERA_LANES_TARGET friend Mask<8> operator<(Int a, Int b) {
        return as_mask(_mm256_cmpgt_epi32(b.v, a.v));
    }
    TESSERA_LANES_TARGET friend Mask<8> operator<=(Int a, Int b) { return ~(a > b); }
    TESSERA_LANES_TARGET friend Mask<8> operator>(Int a, Int b) {
        return as_mask(_mm256_cmpgt_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<8> operator>=(Int a, Int b) { return ~(a < b); }

  private:
    static Mask<8> as_mask(__m256i m) { return Mask<8>(_mm256_castsi256_ps(m)); }
};

inline Int<8> min(Int<8> a, Int<8> b) { return Int<8>(_mm256_min_epi32(a.v, b.v)); }
inline Int<8> max(Int<8> a, Int<8> b) { return Int<8>(_mm256_max_epi32(a.v, b.v)); }
// As scalar.h's: the high halves are 0, so each lane's sum of two 16-bit products is a * b.
inline Int<8> multiply_small(Int<8> a, Int<8> b) { return Int<8>(_mm256_madd_epi16(a.v, b.v)); }
inline Int<8> select(Mask<8> m, Int<8> a, Int<8> b) {
    return Int<8>(_mm256_castps_si256(
        _mm256_blendv_ps(_mm256_castsi256_ps(b.v), _mm256_castsi256_ps(a.v), m.v)));
}
inline Int<8> gather(const int32_t* base, Int<8> index) {
    return Int<8>(_mm256_i32gather_epi32(base, index.v, 4));
}
inline Int<8> gather(const int32_t* base, Int<8> index, Mask<8> m) {
    return Int<8>(_mm256_mask_i32gather_epi32(_mm256_setzero_si256(), base, index.v,
                                              _mm256_castps_si256(m.v), 4));
}
// AVX2 has no scatter: the active lanes one by one.
inline void scatter(int32_t* base, Int<8> index, Mask<8> m, Int<8> x) {
    alignas(32) int32_t i[8], v[8];
    index.store(i);
    x.store(v);
    for (uint32_t b = m.bits(); b != 0; b &= b - 1) {
        const int l = std::countr_zero(b);
        std::memcpy(base + i[l], &v[l], 4);
    }
}
// base[index] and base[index + 1] of every lane: one 64-bit element a lane, so half the
// elements of two 32-bit gathers; then the words are sorted into the two results. (Eight 64-bit
// loads were faster in a loop of nothing but pairs, and 4% slower on the demo's frame.)
[[gnu::always_inline]] inline void gather_pair(const int32_t* base, Int<8> index, Int<8>& first,
                                               Int<8>& second) {
    const auto* b = reinterpret_cast<const long long*>(base);
    const __m256i lo = _mm256_i32gather_epi64(b, _mm256_castsi256_si128(index.v), 4);
    const __m256i hi = _mm256_i32gather_epi64(b, _mm256_extracti128_si256(index.v, 1), 4);
    const __m256i order = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
    const __m256i a = _mm256_permutevar8x32_epi32(lo, order);  // firsts 0-3, seconds 0-3
    const __m256i c = _mm256_permutevar8x32_epi32(hi, order);  // firsts 4-7, seconds 4-7
    first = Int<8>(_mm256_permute2x128_si256(a, c, 0x20));
    second = Int<8>(_mm256_permute2x128_si256(a, c, 0x31));
}
inline void store_masked(int32_t* p, Mask<8> m, Int<8> x) {
    _mm256_maskstore_epi32(p, _mm256_castps_si256(m.v), x.v);
}

template <>
struct Float<8> {
    static constexpr int lanes = 8;
    __m256 v;

    Float() = default;
    Float(float x) : v(_mm256_set1_ps(x)) {}
    explicit Float(__m256 x) : v(x) {}
    static Float load(const float* p) { return Float(_mm256_loadu_ps(p)); }
    void store(float* p) const { _mm256_storeu_ps(p, v); }
    static Float iota() {
        return Float(_mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f));
    }
    float lane(int i) const {
        alignas(32) float t[8];
        _mm256_store_ps(t, v);
        return t[i];
    }

    TESSERA_LANES_TARGET friend Float operator+(Float a, Float b) {
        return Float(_mm256_add_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Float operator-(Float a, Float b) {
        return Float(_mm256_sub_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Float operator*(Float a, Float b) {
        return Float(_mm256_mul_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Float operator/(Float a, Float b) {
        return Float(_mm256_div_ps(a.v, b.v));
    }
    // A sign flip, not 0 - a, so that -(+0) is -0 and NaNs keep their payload, as in C++.
    TESSERA_LANES_TARGET friend Float operator-(Float a) {
        return Float(_mm256_xor_ps(a.v, _mm256_set1_ps(-0.0f)));
    }
    Float& operator+=(Float o) { return *this = *this + o; }
    Float& operator-=(Float o) { return *this = *this - o; }
    Float& operator*=(Float o) { return *this = *this * o; }
    Float& operator/=(Float o) { return *this = *this / o; }

    // Ordered predicates except != (NEQ_UQ), which is true on NaN as in C++; quiet for == and !=
    // and signaling for the orderings, as C++ and the SSE compares are.
    TESSERA_LANES_TARGET friend Mask<8> operator==(Float a, Float b) {
        return cmp<_CMP_EQ_OQ>(a, b);
    }
    TESSERA_LANES_TARGET friend Mask<8> operator!=(Float a, Float b) {
        return cmp<_CMP_NEQ_UQ>(a, b);
    }
    TESSERA_LANES_TARGET friend Mask<8> operator<(Float a, Float b) {
        return cmp<_CMP_LT_OS>(a, b);
    }
    TESSERA_LANES_TARGET friend Mask<8> operator<=(Float a, Float b) {
        return cmp<_CMP_LE_OS>(a, b);
    }
    TESSERA_LANES_TARGET friend Mask<8> operator>(Float a, Float b) {
        return cmp<_CMP_GT_OS>(a, b);
    }
    TESSERA_LANES_TARGET friend Mask<8> operator>=(Float a, Float b) {
        return cmp<_CMP_GE_OS>(a, b);
    }

  private:
    template <int predicate>
    static Mask<8> cmp(Float a, Float b) {
        return Mask<8>(_mm256_cmp_ps(a.v, b.v, predicate));
    }
};

inline Float<8> min(Float<8> a, Float<8> b) { return Float<8>(_mm256_min_ps(a.v, b.v)); }
inline Float<8> max(Float<8> a, Float<8> b) { return Float<8>(_mm256_max_ps(a.v, b.v)); }
inline Float<8> abs(Float<8> a) { return Float<8>(_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)); }
inline Float<8> sqrt(Float<8> a) { return Float<8>(_mm256_sqrt_ps(a.v)); }
inline Float<8> floor(Float<8> a) {
    return Float<8>(_mm256_round_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
}
inline Float<8> ceil(Float<8> a) {
    return Float<8>(_mm256_round_ps(a.v, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC));
}
// In the current rounding mode, as nearbyint() at width 1: ties to even under the default MXCSR.
inline Float<8> round(Float<8> a) {
    return Float<8>(_mm256_round_ps(a.v, _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC));
}
inline Float<8> fma(Float<8> a, Float<8> b, Float<8> c) {
#ifdef __FMA__
    return Float<8>(_mm256_fmadd_ps(a.v, b.v, c.v));
#else
    // Only reachable when built with -mavx2 but without -mfma: slow, but still one rounding.
    alignas(32) float x[8], y[8], z[8];
    a.store(x);
    b.store(y);
    c.store(z);
    for (int i = 0; i < 8; ++i) x[i] = std::fma(x[i], y[i], z[i]);
    return Float<8>::load(x);
#endif
}
inline Float<8> select(Mask<8> m, Float<8> a, Float<8> b) {
    return Float<8>(_mm256_blendv_ps(b.v, a.v, m.v));
}
inline Float<8> gather(const float* base, Int<8> index) {
    return Float<8>(_mm256_i32gather_ps(base, index.v, 4));
}
// out[k] = base[index + k] for k = 0..3, in every lane: one 128-bit load a lane, transposed into
// the four results (Zen 5: 4.1 ns for the eight lanes, against 9.5 for three 32-bit gathers).
[[gnu::always_inline]] inline void gather_quad(const float* base, Int<8> index,
                                               Float<8> (&out)[4]) {
    alignas(32) int32_t i[8];
    index.store(i);
    const auto rows = [base, &i](int l) {
        return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(base + i[l])),
                                    _mm_loadu_ps(base + i[l + 4]), 1);
    };
    const __m256 r0 = rows(0), r1 = rows(1), r2 = rows(2), r3 = rows(3);
    const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);
    const __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
    const auto low = [](__m256 a, __m256 b) {
        return Float<8>(
            _mm256_castpd_ps(_mm256_unpacklo_pd(_mm256_castps_pd(a), _mm256_castps_pd(b))));
    };
    const auto high = [](__m256 a, __m256 b) {
        return Float<8>(
            _mm256_castpd_ps(_mm256_unpackhi_pd(_mm256_castps_pd(a), _mm256_castps_pd(b))));
    };
    out[0] = low(t0, t2);
    out[1] = high(t0, t2);
    out[2] = low(t1, t3);
    out[3] = high(t1, t3);
}
// Only the lanes of m are read; the others are 0.
inline Float<8> gather(const float* base, Int<8> index, Mask<8> m) {
    return Float<8>(_mm256_mask_i32gather_ps(_mm256_setzero_ps(), base, index.v, m.v, 4));
}
inline void store_masked(float* p, Mask<8> m, Float<8> x) {
    _mm256_maskstore_ps(p, _mm256_castps_si256(m.v), x.v);
}
// |a| < inf is false for both infinities and, being ordered, for NaN.
inline Mask<8> is_finite(Float<8> a) {
    return Mask<8>(_mm256_cmp_ps(abs(a).v, _mm256_set1_ps(INFINITY), _CMP_LT_OQ));
}

// cvt(t)ps2dq already return INT32_MIN for NaN and out-of-range lanes.
inline Int<8> truncate_to_int(Float<8> a) { return Int<8>(_mm256_cvttps_epi32(a.v)); }
inline Int<8> round_to_int(Float<8> a) { return Int<8>(_mm256_cvtps_epi32(a.v)); }
inline Float<8> to_float(Int<8> a) { return Float<8>(_mm256_cvtepi32_ps(a.v)); }
inline Int<8> bit_cast_to_int(Float<8> a) { return Int<8>(_mm256_castps_si256(a.v)); }
inline Float<8> bit_cast_to_float(Int<8> a) { return Float<8>(_mm256_castsi256_ps(a.v)); }

inline float reduce_min(Float<8> a) {
    return reduce_min(
        Float<4>(_mm_min_ps(_mm256_castps256_ps128(a.v), _mm256_extractf128_ps(a.v, 1))));
}
inline float reduce_max(Float<8> a) {
    return reduce_max(
        Float<4>(_mm_max_ps(_mm256_castps256_ps128(a.v), _mm256_extractf128_ps(a.v, 1))));
}

}  // namespace tessera::simd

#undef TESSERA_LANES_TARGET
TESSERA_TARGET_POP()
