// Pixel groups: the footprint of one lane register on the screen, and masked loads and stores
// of a group from row-by-row images.
//
// N lanes cover `width x height` pixels: 1x1, 4x1, 8x1, 8x2 for N = 1, 4, 8, 16. A group never
// straddles an 8x8 block, so lane l is pixel (l % width, l / width) of the group and its bit in
// a block's 64-bit coverage mask is (gy + l / width) * 8 + gx + l % width: the group's bits are
// contiguous in the mask for every width. Inactive lanes are neither read nor written, so a
// group at the border of an image never touches memory outside it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "tessera/simd/lanes.h"

namespace tessera::simd {

template <int N>
struct PixelGroup {
    static constexpr int width = N == 16 ? 8 : N;
    static constexpr int height = N == 16 ? 2 : 1;
    static_assert(width * height == N && width <= 8);
};

// Loads the group whose top-left pixel is at p, rows `stride` elements apart; inactive lanes
// read as 0.
template <int N>
Float<N> load_group(const float* p, ptrdiff_t stride, Mask<N> m);
template <int N>
Int<N> load_group(const int32_t* p, ptrdiff_t stride, Mask<N> m);
// Stores the active lanes of x into the group at p.
template <int N>
void store_group(float* p, ptrdiff_t stride, Mask<N> m, Float<N> x);
template <int N>
void store_group(int32_t* p, ptrdiff_t stride, Mask<N> m, Int<N> x);

template <>
inline Float<1> load_group(const float* p, ptrdiff_t, Mask<1> m) {
    return m.v ? p[0] : 0.0f;
}
template <>
inline Int<1> load_group(const int32_t* p, ptrdiff_t, Mask<1> m) {
    return m.v ? load_unaliased(p, 0) : 0;
}
template <>
inline void store_group(float* p, ptrdiff_t, Mask<1> m, Float<1> x) {
    store_masked(p, m, x);
}
template <>
inline void store_group(int32_t* p, ptrdiff_t, Mask<1> m, Int<1> x) {
    if (m.v) std::memcpy(p, &x.v, 4);  // the image may store Rgba8, not int32_t
}

#if TESSERA_SIMD_WIDTH >= 4
template <>
inline Float<4> load_group(const float* p, ptrdiff_t, Mask<4> m) {
#ifdef __AVX__
    return Float<4>(_mm_maskload_ps(p, _mm_castps_si128(m.v)));
#else
    alignas(16) float t[4] = {};
    const uint32_t bits = m.bits();
    for (int i = 0; i < 4; ++i)
        if (bits & (1u << i)) t[i] = p[i];
    return Float<4>::load(t);
#endif
}
template <>
inline Int<4> load_group(const int32_t* p, ptrdiff_t, Mask<4> m) {
#ifdef __AVX2__
    return Int<4>(_mm_maskload_epi32(p, _mm_castps_si128(m.v)));
#else
    alignas(16) int32_t t[4] = {};
    const uint32_t bits = m.bits();
    for (int i = 0; i < 4; ++i)
        if (bits & (1u << i)) t[i] = load_unaliased(p, i);
    return Int<4>::load(t);
#endif
}
template <>
inline void store_group(float* p, ptrdiff_t, Mask<4> m, Float<4> x) {
    store_masked(p, m, x);
}
template <>
inline void store_group(int32_t* p, ptrdiff_t, Mask<4> m, Int<4> x) {
    store_masked(p, m, x);
}
#endif

#if TESSERA_SIMD_WIDTH >= 8
template <>
inline Float<8> load_group(const float* p, ptrdiff_t, Mask<8> m) {
    return Float<8>(_mm256_maskload_ps(p, _mm256_castps_si256(m.v)));
}
template <>
inline Int<8> load_group(const int32_t* p, ptrdiff_t, Mask<8> m) {
    return Int<8>(_mm256_maskload_epi32(p, _mm256_castps_si256(m.v)));
}
template <>
inline void store_group(float* p, ptrdiff_t, Mask<8> m, Float<8> x) {
    store_masked(p, m, x);
}
template <>
inline void store_group(int32_t* p, ptrdiff_t, Mask<8> m, Int<8> x) {
    store_masked(p, m, x);
}
#endif

#if TESSERA_SIMD_WIDTH >= 16
// Lanes 0-7 are the first row and lanes 8-15 the second: the second row is addressed 8
// elements early so that its lanes keep their positions in the register.
template <>
inline Float<16> load_group(const float* p, ptrdiff_t stride, Mask<16> m) {
    const __m512 top = _mm512_maskz_loadu_ps(__mmask16(m.v & 0x00FF), p);
    return Float<16>(_mm512_mask_loadu_ps(top, __mmask16(m.v & 0xFF00), p + stride - 8));
}
template <>
inline Int<16> load_group(const int32_t* p, ptrdiff_t stride, Mask<16> m) {
    const __m512i top = _mm512_maskz_loadu_epi32(__mmask16(m.v & 0x00FF), p);
    return Int<16>(_mm512_mask_loadu_epi32(top, __mmask16(m.v & 0xFF00), p + stride - 8));
}
template <>
inline void store_group(float* p, ptrdiff_t stride, Mask<16> m, Float<16> x) {
    _mm512_mask_storeu_ps(p, __mmask16(m.v & 0x00FF), x.v);
    _mm512_mask_storeu_ps(p + stride - 8, __mmask16(m.v & 0xFF00), x.v);
}
template <>
inline void store_group(int32_t* p, ptrdiff_t stride, Mask<16> m, Int<16> x) {
    _mm512_mask_storeu_epi32(p, __mmask16(m.v & 0x00FF), x.v);
    _mm512_mask_storeu_epi32(p + stride - 8, __mmask16(m.v & 0xFF00), x.v);
}
#endif

}  // namespace tessera::simd
