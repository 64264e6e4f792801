// Entry point of the SIMD layer: every lane width the build's ISA allows, and the default width
// the pipeline shades with.
//
// The build chooses an ISA at configure time (-DTESSERA_SIMD=auto|scalar|sse4|avx2|avx512), which
// sets TESSERA_SIMD_WIDTH to 1, 4, 8 or 16 and the matching compiler flags. Widths at or below
// the chosen one are all available (an AVX-512 build also has Float<4> and Float<8>), so code
// can be written once over Float<N> and instantiated for any of them.
#pragma once

#include "tessera/simd/isa.h"
#include "tessera/simd/lane_types.h"
#include "tessera/simd/scalar.h"

#ifndef TESSERA_SIMD_WIDTH
#define TESSERA_SIMD_WIDTH 1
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

// The widest lane this build supports; the fast pipeline shades this many fragments at once.
inline constexpr int kWidth = TESSERA_SIMD_WIDTH;
using FloatN = Float<kWidth>;
using IntN = Int<kWidth>;
using MaskN = Mask<kWidth>;

// True for every width this build can instantiate.
template <int N>
inline constexpr bool kWidthAvailable = (N == 1 || N == 4 || N == 8 || N == 16) && N <= kWidth;

}  // namespace tessera::simd
