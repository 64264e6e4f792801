// Pixel groups: the footprint of one lane register on the screen, and masked loads and stores
// of a group from row-by-row images.
//
// N lanes cover `width x height` pixels: 1x1, 4x1, 8x1, 8x2 for N = 1, 4, 8, 16. A group never
// straddles an 8x8 block, so lane l is pixel (l % width, l / width) of the group and its bit in
// a block's 64-bit coverage mask is (gy + l / width) * 8 + gx + l % width: the group's bits are
// contiguous in the mask for every width. Inactive lanes are neither read nor written, so a
// group at the border of an image never touches memory outside it.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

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

// Up to N pixels of one 8x8 block in any arrangement, one per lane: lane l holds the index
// (row * 8 + column) of the l-th set bit of a block mask, for the first `count` lanes; lanes
// from `count` on repeat lane 0's pixel (a pixel of the same face). The few pixels of a small
// face are shaded in one register this way.
template <int N>
struct PixelLanes {
    Int<N> bit;
    int count;
};

// The pixels of a block mask with between 1 and N bits set, in mask order.
template <int N>
inline PixelLanes<N> pixel_lanes(uint64_t bits) {
    alignas(64) int32_t bit[N] = {};
    int count = 0;
    for (; bits != 0; bits &= bits - 1) bit[count++] = std::countr_zero(bits);
    for (int l = count; l < N; ++l) bit[l] = bit[0];
    return {Int<N>::load(bit), count};
}

// At 4 and 8 lanes: each pixel's index as a byte of one 64-bit register (lane 0's repeated
// past `count`), widened to lanes; no round trip through memory, whose store-to-load forwarding
// fails for a vector load of scalar stores (a small face's queueing waited on it: 16% of its
// samples at 8 lanes).
inline uint64_t pixel_index_bytes(uint64_t bits, int& count) {
    uint64_t packed = uint64_t(std::countr_zero(bits)) * 0x0101010101010101ull;
    count = 0;
    for (uint64_t b = bits; b != 0; b &= b - 1, ++count) {
        const int shift = 8 * count;
        packed = (packed & ~(uint64_t(0xFF) << shift)) | (uint64_t(std::countr_zero(b)) << shift);
    }
    return packed;
}

#if TESSERA_SIMD_WIDTH >= 4
template <>
inline PixelLanes<4> pixel_lanes(uint64_t bits) {
    int count;
    const uint64_t packed = pixel_index_bytes(bits, count);
    return {Int<4>(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(int32_t(uint32_t(packed))))), count};
}
#endif

#if TESSERA_SIMD_WIDTH >= 8
template <>
inline PixelLanes<8> pixel_lanes(uint64_t bits) {
    int count;
    const uint64_t packed = pixel_index_bytes(bits, count);
    return {Int<8>(_mm256_cvtepu8_epi32(_mm_cvtsi64_si128(int64_t(packed)))), count};
}
#endif

#if TESSERA_SIMD_WIDTH >= 16
// GCC 12's false -Wuninitialized inside AVX-512 intrinsics, as in avx512.h.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// Each quarter of the mask's bits compressed into lanes, and appended after the lanes so far:
// no round trip through memory, whose store-to-load forwarding fails for a vector load of
// scalar stores.
template <>
inline PixelLanes<16> pixel_lanes(uint64_t bits) {
    const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    __m512i lanes = _mm512_setzero_si512();
    int count = 0;
    for (int quarter = 0; quarter < 4; ++quarter) {
        const uint32_t m = uint32_t(bits >> (16 * quarter)) & 0xFFFFu;
        const __m512i set = _mm512_maskz_compress_epi32(
            __mmask16(m), _mm512_add_epi32(iota, _mm512_set1_epi32(16 * quarter)));
        lanes = _mm512_mask_expand_epi32(lanes, __mmask16(0xFFFFu << count), set);
        count += std::popcount(m);
    }
    const __m512i first = _mm512_permutexvar_epi32(_mm512_setzero_si512(), lanes);
    lanes = _mm512_mask_mov_epi32(lanes, __mmask16(0xFFFFu << count), first);
    return {Int<16>(lanes), count};
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

}  // namespace tessera::simd
