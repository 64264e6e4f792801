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

// Up to N pixels of one 8x8 block in any arrangement, one per lane: lane l is pixel
// (column[l], row[l]) of the block, for the first `count` lanes. A face that covers only a few
// pixels of a block, spread over several pixel groups, is shaded in one register this way.
// Lanes from `count` on repeat lane 0's pixel (a position inside the face), and are neither
// read nor written.
template <int N>
struct PackedPixels {
    int count = 0;
    alignas(64) float column[N], row[N];
    int offset[N];  // row * 8 + column: the pixel's bit in the block's coverage mask
};

// The pixels of a block mask with between 1 and N bits set, in mask order.
template <int N>
inline PackedPixels<N> pack_pixels(uint64_t bits) {
    PackedPixels<N> p;
    for (; bits != 0; bits &= bits - 1) {
        const int bit = std::countr_zero(bits);
        p.column[p.count] = float(bit % 8), p.row[p.count] = float(bit / 8);
        p.offset[p.count++] = bit;
    }
    for (int l = p.count; l < N; ++l)
        p.column[l] = p.column[0], p.row[l] = p.row[0], p.offset[l] = p.offset[0];
    return p;
}

// Loads the lanes of m from the block whose top-left pixel is at `block`, rows `stride`
// elements apart; other lanes read as 0.
template <int N, class T>
inline auto load_packed(const T* block, ptrdiff_t stride, const PackedPixels<N>& p, Mask<N> m) {
    alignas(64) T v[N] = {};
    for (uint32_t bits = m.bits(); bits != 0; bits &= bits - 1) {
        const int l = std::countr_zero(bits);
        std::memcpy(&v[l], block + (p.offset[l] / 8) * stride + p.offset[l] % 8, sizeof(T));
    }
    if constexpr (std::is_same_v<T, float>)
        return Float<N>::load(v);
    else
        return Int<N>::load(v);
}
// Stores the lanes of m of x to their pixels (through memcpy: colour targets hold Rgba8).
template <int N, class T, class V>
inline void store_packed(T* block, ptrdiff_t stride, const PackedPixels<N>& p, Mask<N> m, V x) {
    alignas(64) T v[N];
    x.store(v);
    for (uint32_t bits = m.bits(); bits != 0; bits &= bits - 1) {
        const int l = std::countr_zero(bits);
        std::memcpy(block + (p.offset[l] / 8) * stride + p.offset[l] % 8, &v[l], sizeof(T));
    }
}

}  // namespace tessera::simd
