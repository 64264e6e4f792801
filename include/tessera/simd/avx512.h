// Width-16 lanes on AVX-512F: Float<16> is an __m512, Int<16> an __m512i, and Mask<16> an
// __mmask16 (one bit per lane, as the compare instructions produce and the masked instructions
// consume).
//
// Only AVX-512F instructions are used: the build passes -mavx512f alone, so the VL/BW/DQ forms
// (e.g. _mm512_xor_ps, _mm512_extractf32x8_ps, fpclass) are not available and the integer or
// 64-bit-lane forms stand in for them.
//
// Every operation matches scalar.h lane by lane, bit for bit. As in sse4.h, Float<16> and Int<16>
// expose their register as `v` with an explicit constructor from it; Mask<16> exposes its
// __mmask16 as `v` and is built from one with from_bits().
#pragma once

#include <immintrin.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "tessera/simd/avx2.h"  // the reductions finish on the 8-lane halves
#include "tessera/simd/lane_types.h"
#include "tessera/simd/scalar.h"
#include "tessera/simd/target.h"

// GCC 12's _mm512_undefined_*(), used inside most AVX-512 intrinsics, trips a false
// -W(maybe-)uninitialized once inlined (GCC PR 105593, fixed in 13). GCC honours the pragma at
// any inlined call site, so covering these wrappers silences it in user code too.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// Compiled for sse4.1,avx2,fma,avx512f whatever the translation unit's flags, so that any program
// can hold these lanes and a library built for baseline x86-64 can choose them at run time; a
// function that uses them must be compiled for the same instructions (kernels, or a TU built with
// the flags).
TESSERA_TARGET_PUSH("sse4.1,avx2,fma,avx512f")
// GCC does not apply the pragma to friend functions defined in a class: they say it themselves.
#define TESSERA_LANES_TARGET [[gnu::target("sse4.1,avx2,fma,avx512f")]]

namespace tessera::simd {

template <>
struct Mask<16> {
    static constexpr int lanes = 16;
    __mmask16 v = 0;

    Mask() = default;
    Mask(bool b) : v(b ? 0xFFFF : 0) {}
    static Mask from_bits(uint32_t bits) {
        Mask m;
        m.v = __mmask16(bits);
        return m;
    }
    uint32_t bits() const { return v; }
    bool lane(int i) const { return (v >> i) & 1u; }

    TESSERA_LANES_TARGET friend Mask operator&(Mask a, Mask b) { return from_bits(a.v & b.v); }
    TESSERA_LANES_TARGET friend Mask operator|(Mask a, Mask b) { return from_bits(a.v | b.v); }
    TESSERA_LANES_TARGET friend Mask operator^(Mask a, Mask b) { return from_bits(a.v ^ b.v); }
    TESSERA_LANES_TARGET friend Mask operator~(Mask a) { return from_bits(~uint32_t(a.v)); }
    TESSERA_LANES_TARGET friend Mask and_not(Mask a, Mask b) {
        return from_bits(~uint32_t(a.v) & b.v);
    }  // ~a & b
    Mask& operator&=(Mask o) { return *this = *this & o; }
    Mask& operator|=(Mask o) { return *this = *this | o; }
};

inline bool any(Mask<16> m) { return m.v != 0; }
inline bool all(Mask<16> m) { return m.v == 0xFFFF; }
inline bool none(Mask<16> m) { return m.v == 0; }
inline int popcount(Mask<16> m) { return std::popcount(m.bits()); }

template <>
struct Int<16> {
    static constexpr int lanes = 16;
    __m512i v;

    Int() = default;
    Int(int32_t x) : v(_mm512_set1_epi32(x)) {}
    explicit Int(__m512i x) : v(x) {}
    static Int load(const int32_t* p) { return Int(_mm512_loadu_si512(p)); }
    void store(int32_t* p) const { _mm512_storeu_si512(p, v); }
    static Int iota() {
        return Int(_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
    }
    int32_t lane(int i) const {
        alignas(64) int32_t t[16];
        _mm512_store_si512(t, v);
        return t[i];
    }

    TESSERA_LANES_TARGET friend Int operator+(Int a, Int b) {
        return Int(_mm512_add_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator-(Int a, Int b) {
        return Int(_mm512_sub_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator*(Int a, Int b) {
        return Int(_mm512_mullo_epi32(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator-(Int a) {
        return Int(_mm512_sub_epi32(_mm512_setzero_si512(), a.v));
    }
    TESSERA_LANES_TARGET friend Int operator&(Int a, Int b) {
        return Int(_mm512_and_si512(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator|(Int a, Int b) {
        return Int(_mm512_or_si512(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator^(Int a, Int b) {
        return Int(_mm512_xor_si512(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Int operator~(Int a) {
        return Int(_mm512_xor_si512(a.v, _mm512_set1_epi32(-1)));
    }
    // The count goes in a register: GCC's immediate-count forms are macros that need a constant
    // when not optimizing. With a constant n the optimizer still emits the immediate form.
    TESSERA_LANES_TARGET friend Int operator<<(Int a, int n) {
        return Int(_mm512_sll_epi32(a.v, count(n)));
    }
    TESSERA_LANES_TARGET friend Int operator>>(Int a, int n) {
        return Int(_mm512_sra_epi32(a.v, count(n)));
    }
    TESSERA_LANES_TARGET friend Int shift_right_logical(Int a, int n) {
        return Int(_mm512_srl_epi32(a.v, count(n)));
    }
    Int& operator+=(Int o) { return *this = *this + o; }
    Int& operator-=(Int o) { return *this = *this - o; }

    TESSERA_LANES_TARGET friend Mask<16> operator==(Int a, Int b) {
        return Mask<16>::from_bits(_mm512_cmpeq_epi32_mask(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<16> operator!=(Int a, Int b) {
        return Mask<16>::from_bits(_mm512_cmpneq_epi32_mask(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<16> operator<(Int a, Int b) {
        return Mask<16>::from_bits(_mm512_cmplt_epi32_mask(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<16> operator<=(Int a, Int b) {
        return Mask<16>::from_bits(_mm512_cmple_epi32_mask(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<16> operator>(Int a, Int b) {
        return Mask<16>::from_bits(_mm512_cmpgt_epi32_mask(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Mask<16> operator>=(Int a, Int b) {
        return Mask<16>::from_bits(_mm512_cmpge_epi32_mask(a.v, b.v));
    }

  private:
    static __m128i count(int n) { return _mm_cvtsi32_si128(n); }
};

inline Int<16> min(Int<16> a, Int<16> b) { return Int<16>(_mm512_min_epi32(a.v, b.v)); }
inline Int<16> max(Int<16> a, Int<16> b) { return Int<16>(_mm512_max_epi32(a.v, b.v)); }
// As scalar.h's. The 16-bit multiply-add is AVX-512BW, not F: the full product stands in.
inline Int<16> multiply_small(Int<16> a, Int<16> b) { return a * b; }
// blend takes the second source where the mask bit is set.
inline Int<16> select(Mask<16> m, Int<16> a, Int<16> b) {
    return Int<16>(_mm512_mask_blend_epi32(m.v, b.v, a.v));
}
inline Int<16> gather(const int32_t* base, Int<16> index) {
    return Int<16>(_mm512_i32gather_epi32(index.v, base, 4));
}
inline Int<16> gather(const int32_t* base, Int<16> index, Mask<16> m) {
    return Int<16>(_mm512_mask_i32gather_epi32(_mm512_setzero_si512(), m.v, index.v, base, 4));
}
inline void scatter(int32_t* base, Int<16> index, Mask<16> m, Int<16> x) {
    _mm512_mask_i32scatter_epi32(base, m.v, index.v, x.v, 4);
}
// base[index] and base[index + 1] of every lane: one 64-bit element a lane, so half the
// elements of two 32-bit gathers; then the words are sorted into the two results.
[[gnu::always_inline]] inline void gather_pair(const int32_t* base, Int<16> index, Int<16>& first,
                                               Int<16>& second) {
    const __m512i lo = _mm512_i32gather_epi64(_mm512_castsi512_si256(index.v), base, 4);
    const __m512i hi = _mm512_i32gather_epi64(_mm512_extracti64x4_epi64(index.v, 1), base, 4);
    const __m512i even =
        _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
    const __m512i odd = _mm512_add_epi32(even, _mm512_set1_epi32(1));
    first = Int<16>(_mm512_permutex2var_epi32(lo, even, hi));
    second = Int<16>(_mm512_permutex2var_epi32(lo, odd, hi));
}
inline void store_masked(int32_t* p, Mask<16> m, Int<16> x) {
    _mm512_mask_storeu_epi32(p, m.v, x.v);
}

template <>
struct Float<16> {
    static constexpr int lanes = 16;
    __m512 v;

    Float() = default;
    Float(float x) : v(_mm512_set1_ps(x)) {}
    explicit Float(__m512 x) : v(x) {}
    static Float load(const float* p) { return Float(_mm512_loadu_ps(p)); }
    void store(float* p) const { _mm512_storeu_ps(p, v); }
    static Float iota() {
        return Float(_mm512_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f, 8.0f, 9.0f,
                                    10.0f, 11.0f, 12.0f, 13.0f, 14.0f, 15.0f));
    }
    float lane(int i) const {
        alignas(64) float t[16];
        _mm512_store_ps(t, v);
        return t[i];
    }

    TESSERA_LANES_TARGET friend Float operator+(Float a, Float b) {
        return Float(_mm512_add_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Float operator-(Float a, Float b) {
        return Float(_mm512_sub_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Float operator*(Float a, Float b) {
        return Float(_mm512_mul_ps(a.v, b.v));
    }
    TESSERA_LANES_TARGET friend Float operator/(Float a, Float b) {
        return Float(_mm512_div_ps(a.v, b.v));
    }
    // A sign flip, not 0 - a, so that -(+0) is -0 and NaNs keep their payload, as in C++.
    // (_mm512_xor_ps is AVX-512DQ; the integer xor is the same bits.)
    TESSERA_LANES_TARGET friend Float operator-(Float a) {
        return Float(_mm512_castsi512_ps(
            _mm512_xor_si512(_mm512_castps_si512(a.v), _mm512_set1_epi32(INT32_MIN))));
    }
    Float& operator+=(Float o) { return *this = *this + o; }
    Float& operator-=(Float o) { return *this = *this - o; }
    Float& operator*=(Float o) { return *this = *this * o; }
    Float& operator/=(Float o) { return *this = *this / o; }

    // Ordered predicates except != (NEQ_UQ), which is true on NaN as in C++; quiet for == and !=
    // and signaling for the orderings, as C++ and the SSE compares are.
    TESSERA_LANES_TARGET friend Mask<16> operator==(Float a, Float b) {
        return cmp<_CMP_EQ_OQ>(a, b);
    }
    TESSERA_LANES_TARGET friend Mask<16> operator!=(Float a, Float b) {
        return cmp<_CMP_NEQ_UQ>(a, b);
    }
    TESSERA_LANES_TARGET friend Mask<16> operator<(Float a, Float b) {
        return cmp<_CMP_LT_OS>(a, b);
    }
    TESSERA_LANES_TARGET friend Mask<16> operator<=(Float a, Float b) {
        return cmp<_CMP_LE_OS>(a, b);
    }
    TESSERA_LANES_TARGET friend Mask<16> operator>(Float a, Float b) {
        return cmp<_CMP_GT_OS>(a, b);
    }
    TESSERA_LANES_TARGET friend Mask<16> operator>=(Float a, Float b) {
        return cmp<_CMP_GE_OS>(a, b);
    }

  private:
    template <int predicate>
    static Mask<16> cmp(Float a, Float b) {
        return Mask<16>::from_bits(_mm512_cmp_ps_mask(a.v, b.v, predicate));
    }
};

inline Float<16> min(Float<16> a, Float<16> b) { return Float<16>(_mm512_min_ps(a.v, b.v)); }
inline Float<16> max(Float<16> a, Float<16> b) { return Float<16>(_mm512_max_ps(a.v, b.v)); }
inline Float<16> abs(Float<16> a) {
    return Float<16>(_mm512_castsi512_ps(
        _mm512_and_si512(_mm512_castps_si512(a.v), _mm512_set1_epi32(INT32_MAX))));
}
inline Float<16> sqrt(Float<16> a) { return Float<16>(_mm512_sqrt_ps(a.v)); }
// roundscale with scale 0 (imm bits 7:4) is round-to-integer in the given direction.
inline Float<16> floor(Float<16> a) {
    return Float<16>(_mm512_roundscale_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
}
inline Float<16> ceil(Float<16> a) {
    return Float<16>(_mm512_roundscale_ps(a.v, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC));
}
// In the current rounding mode, as nearbyint() at width 1: ties to even under the default MXCSR.
inline Float<16> round(Float<16> a) {
    return Float<16>(_mm512_roundscale_ps(a.v, _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC));
}
inline Float<16> fma(Float<16> a, Float<16> b, Float<16> c) {
    return Float<16>(_mm512_fmadd_ps(a.v, b.v, c.v));
}
inline Float<16> select(Mask<16> m, Float<16> a, Float<16> b) {
    return Float<16>(_mm512_mask_blend_ps(m.v, b.v, a.v));
}
inline Float<16> gather(const float* base, Int<16> index) {
    return Float<16>(_mm512_i32gather_ps(index.v, base, 4));
}
// out[k] = base[index + k] for k = 0..3, in every lane: one 128-bit load a lane, transposed into
// the four results (Zen 5: 14.2 ns for the sixteen lanes, against 21.2 for three 32-bit gathers).
[[gnu::always_inline]] inline void gather_quad(const float* base, Int<16> index,
                                               Float<16> (&out)[4]) {
    alignas(64) int32_t i[16];
    index.store(i);
    const auto rows = [base, &i](int l) {
        __m512 r = _mm512_castps128_ps512(_mm_loadu_ps(base + i[l]));
        r = _mm512_insertf32x4(r, _mm_loadu_ps(base + i[l + 4]), 1);
        r = _mm512_insertf32x4(r, _mm_loadu_ps(base + i[l + 8]), 2);
        return _mm512_insertf32x4(r, _mm_loadu_ps(base + i[l + 12]), 3);
    };
    const __m512 r0 = rows(0), r1 = rows(1), r2 = rows(2), r3 = rows(3);
    const __m512 t0 = _mm512_unpacklo_ps(r0, r1), t1 = _mm512_unpackhi_ps(r0, r1);
    const __m512 t2 = _mm512_unpacklo_ps(r2, r3), t3 = _mm512_unpackhi_ps(r2, r3);
    const auto low = [](__m512 a, __m512 b) {
        return Float<16>(
            _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(a), _mm512_castps_pd(b))));
    };
    const auto high = [](__m512 a, __m512 b) {
        return Float<16>(
            _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(a), _mm512_castps_pd(b))));
    };
    out[0] = low(t0, t2);
    out[1] = high(t0, t2);
    out[2] = low(t1, t3);
    out[3] = high(t1, t3);
}
// Only the lanes of m are read; the others are 0.
inline Float<16> gather(const float* base, Int<16> index, Mask<16> m) {
    return Float<16>(_mm512_mask_i32gather_ps(_mm512_setzero_ps(), m.v, index.v, base, 4));
}
inline void store_masked(float* p, Mask<16> m, Float<16> x) { _mm512_mask_storeu_ps(p, m.v, x.v); }
// |a| < inf is false for both infinities and, being ordered, for NaN (fpclass would need DQ).
inline Mask<16> is_finite(Float<16> a) {
    return Mask<16>::from_bits(_mm512_cmp_ps_mask(abs(a).v, _mm512_set1_ps(INFINITY), _CMP_LT_OQ));
}

// cvt(t)ps2dq already return INT32_MIN for NaN and out-of-range lanes.
inline Int<16> truncate_to_int(Float<16> a) { return Int<16>(_mm512_cvttps_epi32(a.v)); }
inline Int<16> round_to_int(Float<16> a) { return Int<16>(_mm512_cvtps_epi32(a.v)); }
inline Float<16> to_float(Int<16> a) { return Float<16>(_mm512_cvtepi32_ps(a.v)); }
inline Int<16> bit_cast_to_int(Float<16> a) { return Int<16>(_mm512_castps_si512(a.v)); }
inline Float<16> bit_cast_to_float(Int<16> a) { return Float<16>(_mm512_castsi512_ps(a.v)); }

// The upper half comes out through the 64-bit-lane extract, the only AVX-512F form.
inline __m256 detail_upper_half(Float<16> a) {
    return _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(a.v), 1));
}
inline float reduce_min(Float<16> a) {
    return reduce_min(Float<8>(_mm256_min_ps(_mm512_castps512_ps256(a.v), detail_upper_half(a))));
}
inline float reduce_max(Float<16> a) {
    return reduce_max(Float<8>(_mm256_max_ps(_mm512_castps512_ps256(a.v), detail_upper_half(a))));
}

}  // namespace tessera::simd

#undef TESSERA_LANES_TARGET
TESSERA_TARGET_POP()

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
