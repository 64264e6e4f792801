// Four doubles at once, for the front end's exact plane equations (kernel/face_shading.h): each
// lane is computed as the same double operation in the same order as scalar code would, so
// results are bit-identical at every ISA (the library builds with -ffp-contract=off: no fused
// multiply-adds). One 256-bit register where AVX2 is on, two 128-bit ones otherwise (SSE2, which
// every x86-64 has, so the width-1 and SSE4 kernels use it). Intrinsics, not the compiler's vector
// extension: GCC 12 widened and narrowed those through the stack.
#pragma once

#include <immintrin.h>

namespace tessera::simd {

namespace detail {

// The first Count (1 to 4) floats at p, the other lanes 0; reads only those floats.
template <int Count>
[[gnu::always_inline]] inline __m128 load_floats(const float* p) {
    static_assert(Count >= 1 && Count <= 4);
    if constexpr (Count == 4) return _mm_loadu_ps(p);
    if constexpr (Count == 1) return _mm_load_ss(p);
    const __m128 two = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(p));
    if constexpr (Count == 2) return two;
    return _mm_movelh_ps(two, _mm_load_ss(p + 2));
}

// Stores the first Count (1 to 4) lanes of f at p; writes only those floats.
template <int Count>
[[gnu::always_inline]] inline void store_floats(float* p, __m128 f) {
    static_assert(Count >= 1 && Count <= 4);
    if constexpr (Count == 4) {
        _mm_storeu_ps(p, f);
    } else if constexpr (Count == 1) {
        _mm_store_ss(p, f);
    } else {
        _mm_storel_pi(reinterpret_cast<__m64*>(p), f);
        if constexpr (Count == 3) _mm_store_ss(p + 2, _mm_movehl_ps(f, f));
    }
}

}  // namespace detail

struct Double4 {
#if defined(__AVX2__)
    __m256d v;

    [[gnu::always_inline]] static Double4 splat(double a) { return {_mm256_set1_pd(a)}; }
    [[gnu::always_inline]] static Double4 set(double a, double b, double c, double d) {
        return {_mm256_setr_pd(a, b, c, d)};
    }
    // Lane L in every lane.
    template <int L>
    [[gnu::always_inline]] Double4 broadcast() const {
        return {_mm256_permute4x64_pd(v, L * 0x55)};
    }
    template <int L>
    [[gnu::always_inline]] double get() const {
        const __m128d half = L < 2 ? _mm256_castpd256_pd128(v) : _mm256_extractf128_pd(v, 1);
        return _mm_cvtsd_f64(L % 2 == 0 ? half : _mm_unpackhi_pd(half, half));
    }
    // The first Count floats at p, widened exactly; the other lanes 0.
    template <int Count = 4>
    [[gnu::always_inline]] static Double4 widen(const float* p) {
        return {_mm256_cvtps_pd(detail::load_floats<Count>(p))};
    }
    // Rounded to float (to nearest, as a float(double) cast); the first Count lanes stored.
    template <int Count = 4>
    [[gnu::always_inline]] void narrow_to(float* p) const {
        detail::store_floats<Count>(p, _mm256_cvtpd_ps(v));
    }
    [[gnu::always_inline]] friend Double4 operator+(Double4 a, Double4 b) {
        return {_mm256_add_pd(a.v, b.v)};
    }
    [[gnu::always_inline]] friend Double4 operator*(Double4 a, Double4 b) {
        return {_mm256_mul_pd(a.v, b.v)};
    }
#else
    __m128d lo, hi;

    [[gnu::always_inline]] static Double4 splat(double a) {
        return {_mm_set1_pd(a), _mm_set1_pd(a)};
    }
    [[gnu::always_inline]] static Double4 set(double a, double b, double c, double d) {
        return {_mm_setr_pd(a, b), _mm_setr_pd(c, d)};
    }
    template <int L>
    [[gnu::always_inline]] Double4 broadcast() const {
        const __m128d half = L < 2 ? lo : hi;
        const __m128d both = L % 2 == 0 ? _mm_unpacklo_pd(half, half) : _mm_unpackhi_pd(half, half);
        return {both, both};
    }
    template <int L>
    [[gnu::always_inline]] double get() const {
        const __m128d half = L < 2 ? lo : hi;
        return _mm_cvtsd_f64(L % 2 == 0 ? half : _mm_unpackhi_pd(half, half));
    }
    template <int Count = 4>
    [[gnu::always_inline]] static Double4 widen(const float* p) {
        const __m128 f = detail::load_floats<Count>(p);
        return {_mm_cvtps_pd(f), _mm_cvtps_pd(_mm_movehl_ps(f, f))};
    }
    template <int Count = 4>
    [[gnu::always_inline]] void narrow_to(float* p) const {
        detail::store_floats<Count>(p, _mm_movelh_ps(_mm_cvtpd_ps(lo), _mm_cvtpd_ps(hi)));
    }
    [[gnu::always_inline]] friend Double4 operator+(Double4 a, Double4 b) {
        return {_mm_add_pd(a.lo, b.lo), _mm_add_pd(a.hi, b.hi)};
    }
    [[gnu::always_inline]] friend Double4 operator*(Double4 a, Double4 b) {
        return {_mm_mul_pd(a.lo, b.lo), _mm_mul_pd(a.hi, b.hi)};
    }
#endif
};

}  // namespace tessera::simd
