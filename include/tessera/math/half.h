// IEEE 754 binary16 ("half") conversions: how RGBA16F colour targets and textures store their
// channels. float -> half rounds to nearest, ties to even; magnitudes from 65520 up become
// infinity; a NaN becomes the quiet NaN 0x7e00 (its sign kept, its payload not). half -> float
// is exact. The lane versions give every lane the bits the scalar ones give, with integer
// operations only (and one float add or subtract of normal numbers), so flushing denormals to
// zero in MXCSR would not change them.
#pragma once

#include <bit>
#include <cstdint>

#include "tessera/simd/lanes.h"

namespace tessera {

namespace half_detail {
inline constexpr uint32_t kSign = 0x80000000u;
inline constexpr uint32_t kFloatInfinity = 0x7f800000u;
inline constexpr uint32_t kHalfOverflow = (127u + 16u) << 23;  // 65536: every float from it up
inline constexpr uint32_t kHalfNormal = 113u << 23;            // 2^-14, the least normal half
inline constexpr uint32_t kSubnormalMagic = 126u << 23;        // 0.5f: 2^-24 is its ulp
inline constexpr uint32_t kRebias = uint32_t(15 - 127) << 23;  // wraps: adds to the exponent
}  // namespace half_detail

inline uint16_t half_from_float(float value) {
    using namespace half_detail;
    uint32_t f = std::bit_cast<uint32_t>(value);
    const uint32_t sign = f & kSign;
    f ^= sign;
    uint32_t h;
    if (f >= kHalfOverflow) {
        h = f > kFloatInfinity ? 0x7e00u : 0x7c00u;
    } else if (f < kHalfNormal) {
        // Added to 0.5, the value is rounded to a multiple of 2^-24 (ties to even) by the
        // float add itself; the low bits are then the half's subnormal mantissa.
        const float rounded = std::bit_cast<float>(f) + std::bit_cast<float>(kSubnormalMagic);
        h = std::bit_cast<uint32_t>(rounded) - kSubnormalMagic;
    } else {
        const uint32_t odd = (f >> 13) & 1u;  // ties to even: round up a tie on an odd mantissa
        h = (f + kRebias + 0xfffu + odd) >> 13;
    }
    return uint16_t(h | (sign >> 16));
}

inline float float_from_half(uint16_t half) {
    using namespace half_detail;
    const uint32_t sign = uint32_t(half & 0x8000u) << 16;
    uint32_t f = uint32_t(half & 0x7fffu) << 13;
    const uint32_t exponent = f & (0x7c00u << 13);
    f += uint32_t(127 - 15) << 23;
    if (exponent == (0x7c00u << 13)) {
        f += uint32_t(128 - 16) << 23;  // infinity or NaN: the float's top exponent
    } else if (exponent == 0) {
        // A subnormal half m * 2^-24 (or zero): 2^-14 * (1 + m / 1024) less 2^-14, exactly.
        f += 1u << 23;
        f = std::bit_cast<uint32_t>(std::bit_cast<float>(f) - std::bit_cast<float>(kHalfNormal));
    }
    return std::bit_cast<float>(f | sign);
}

// The same over lanes: each lane's half in the low 16 bits of its Int.
template <int N>
inline simd::Int<N> half_from_float(simd::Float<N> value) {
    using namespace half_detail;
    using I = simd::Int<N>;
    const I bits = bit_cast_to_int(value);
    const I sign = bits & I(int32_t(kSign));
    const I f = bits ^ sign;  // |value|, as a non-negative int
    const I overflow = select(f > I(int32_t(kFloatInfinity)), I(0x7e00), I(0x7c00));
    const I subnormal = bit_cast_to_int(bit_cast_to_float(f) +
                                        simd::Float<N>(std::bit_cast<float>(kSubnormalMagic))) -
                        I(int32_t(kSubnormalMagic));
    const I odd = shift_right_logical(f, 13) & I(1);
    const I normal = shift_right_logical(f + I(int32_t(kRebias + 0xfffu)) + odd, 13);
    const I h = select(f >= I(int32_t(kHalfOverflow)), overflow,
                       select(f < I(int32_t(kHalfNormal)), subnormal, normal));
    return h | shift_right_logical(sign, 16);
}

template <int N>
inline simd::Float<N> float_from_half(simd::Int<N> half) {
    using namespace half_detail;
    using I = simd::Int<N>;
    const I sign = (half & I(0x8000)) << 16;
    const I shifted = (half & I(0x7fff)) << 13;
    const I exponent = shifted & I(0x7c00 << 13);
    const I f = shifted + I((127 - 15) << 23);
    const I special = f + I((128 - 16) << 23);
    const I subnormal = bit_cast_to_int(bit_cast_to_float(f + I(1 << 23)) -
                                        simd::Float<N>(std::bit_cast<float>(kHalfNormal)));
    const I r =
        select(exponent == I(0x7c00 << 13), special, select(exponent == I(0), subnormal, f));
    return bit_cast_to_float(r | sign);
}

}  // namespace tessera
