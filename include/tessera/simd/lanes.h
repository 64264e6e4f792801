// Entry point of the SIMD layer: every lane width this translation unit's instructions allow,
// and the width the kernels compiled here shade with.
//
// The width follows the compiler's target: 16 (AVX-512F) where __AVX512F__, __AVX2__ and
// __FMA__ are defined, 8 (AVX2+FMA), 4 (SSE4.1), otherwise 1 (plain C++, any x86-64). Widths at
// or below it are all available (an AVX-512 unit also has Float<4> and Float<8>), so code is
// written once over Float<N> and instantiated for any of them. The library itself is built for
// baseline x86-64 and picks kernels at run time (Pipeline::isa); a user's shader gets kernels
// for every ISA through tessera_add_shaders (cmake/TesseraShaders.cmake), or for the flags of
// the unit that draws it otherwise.
#pragma once

#include "tessera/simd/isa.h"
#include "tessera/simd/lane_types.h"
#include "tessera/simd/scalar.h"

#if defined(__AVX512F__) && defined(__AVX2__) && defined(__FMA__)
#define TESSERA_SIMD_WIDTH 16
#define TESSERA_KERNEL_NAMESPACE kernels16
#define TESSERA_KERNEL_ENTRY lanes16
#elif defined(__AVX2__) && defined(__FMA__)
#define TESSERA_SIMD_WIDTH 8
#define TESSERA_KERNEL_NAMESPACE kernels8
#define TESSERA_KERNEL_ENTRY lanes8
#elif defined(__SSE4_1__)
#define TESSERA_SIMD_WIDTH 4
#define TESSERA_KERNEL_NAMESPACE kernels4
#define TESSERA_KERNEL_ENTRY lanes4
#else
#define TESSERA_SIMD_WIDTH 1
#define TESSERA_KERNEL_NAMESPACE kernels1
#define TESSERA_KERNEL_ENTRY lanes1
#endif

#if TESSERA_SIMD_WIDTH >= 4
#include "tessera/simd/sse4.h"
#endif
#if TESSERA_SIMD_WIDTH >= 8
#include "tessera/simd/avx2.h"
#endif
#if TESSERA_SIMD_WIDTH >= 16
#include "tessera/simd/avx512.h"
#endif

namespace tessera::simd {

// The widest lane this translation unit supports; its kernels shade this many fragments at once.
inline constexpr int kWidth = TESSERA_SIMD_WIDTH;
using FloatN = Float<kWidth>;
using IntN = Int<kWidth>;
using MaskN = Mask<kWidth>;

// True for every width this translation unit can instantiate.
template <int N>
inline constexpr bool kWidthAvailable = (N == 1 || N == 4 || N == 8 || N == 16) && N <= kWidth;

// Fetches the cache line at `p` to be written (PREFETCHW where the kernels are AVX2 or wider;
// x86-64 processors without it run it as a no-op), so that a line another core's cache
// also holds is taken over before the stores reach it rather than while they wait; with
// narrower kernels an ordinary prefetch. Never faults.
[[gnu::always_inline]] inline void prefetch_for_write(const void* p) {
#if TESSERA_SIMD_WIDTH >= 8
    asm volatile("prefetchw %0" : : "m"(*static_cast<const char*>(p)));
#else
    __builtin_prefetch(p, 1);
#endif
}

// The nearest integer with ties away from zero (C's round(): 76.5 -> 77, -2.5 -> -3), for
// |a| < 2^31: the rounding of an 8-bit colour store. round_to_int rounds ties to even.
template <int N>
inline Int<N> round_half_away_to_int(Float<N> a) {
    const Int<N> whole = truncate_to_int(a);
    const Float<N> part = a - to_float(whole);  // exact: a and its integer part share a binade
    const Int<N> one(1), zero(0);
    return whole + select(part >= Float<N>(0.5f), one, zero) -
           select(part <= Float<N>(-0.5f), one, zero);
}

// The same for 0 <= a <= 2^23 in two operations, for the colour stores: a + (1/2 - 2^-25) is
// rounded once, up to k + 1 for a tie k + 1/2 (its ulp there is at least 2^-23) and never up to
// an integer from below a tie (a lies at least an ulp of a, more than 2^-25, below it).
template <int N>
inline Int<N> round_half_away_to_int_nonnegative(Float<N> a) {
    return truncate_to_int(a + Float<N>(0.5f - 0x1p-25f));
}

}  // namespace tessera::simd
