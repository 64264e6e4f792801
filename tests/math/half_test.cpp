// IEEE binary16 conversions (math/half.h) against the slow reference of math/half_reference.h,
// then every lane width against the scalar functions, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "math/half_reference.h"
#include "tessera/math/half.h"

namespace tessera {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

using test::half_is_nan;
using test::half_table;
using test::ref_half_from_float;
using test::ref_half_value;

std::string hex(uint32_t bits) {
    char text[16];
    std::snprintf(text, sizeof(text), "0x%x", bits);
    return text;
}

void expect_converts(float f, uint16_t expected, const char* what) {
    EXPECT_EQ(half_from_float(f), expected)
        << what << ": " << f << " (" << hex(std::bit_cast<uint32_t>(f)) << ")";
    EXPECT_EQ(ref_half_from_float(f), expected) << what << " (the reference itself)";
}

TEST(HalfReference, KnowsItsTable) {
    // The reference's own anchors, from the binary16 definition.
    EXPECT_EQ(ref_half_value(0x3c00), 1.0);
    EXPECT_EQ(ref_half_value(0x7bff), 65504.0);
    EXPECT_EQ(ref_half_value(0x0001), std::ldexp(1.0, -24));
    EXPECT_EQ(ref_half_value(0x0400), std::ldexp(1.0, -14));
    EXPECT_EQ(ref_half_value(0xc000), -2.0);
    EXPECT_TRUE(std::is_sorted(half_table().values.begin(), half_table().values.end()));
}

TEST(Half, EveryHalfWidensExactlyAndRoundTrips) {
    for (uint32_t bits = 0; bits <= 0xffffu; ++bits) {
        const uint16_t h = uint16_t(bits);
        const float f = float_from_half(h);
        if (half_is_nan(h)) {
            ASSERT_TRUE(std::isnan(f)) << hex(bits);
            EXPECT_EQ(std::signbit(f), (h & 0x8000u) != 0) << hex(bits);
            const uint16_t back = half_from_float(f);
            EXPECT_TRUE(half_is_nan(back)) << hex(bits) << " -> " << hex(back);
            EXPECT_EQ(back & 0x8000u, h & 0x8000u) << hex(bits);
            continue;
        }
        ASSERT_EQ(double(f), ref_half_value(h)) << hex(bits);
        EXPECT_EQ(std::signbit(f), (h & 0x8000u) != 0) << hex(bits);  // -0 stays -0
        ASSERT_EQ(half_from_float(f), h) << hex(bits);
    }
}

TEST(Half, BoundaryValues) {
    const float two24 = std::ldexp(1.0f, -24), two25 = std::ldexp(1.0f, -25);
    const float two14 = std::ldexp(1.0f, -14);
    expect_converts(65504.0f, 0x7bff, "the largest half");
    expect_converts(std::nextafter(65520.0f, 0.0f), 0x7bff, "just below the overflow tie");
    expect_converts(65520.0f, 0x7c00, "the overflow tie (rounds to the even infinity)");
    expect_converts(65536.0f, 0x7c00, "2^16");
    expect_converts(-65520.0f, 0xfc00, "the negative overflow tie");
    expect_converts(1e10f, 0x7c00, "1e10");
    expect_converts(FLT_MAX, 0x7c00, "FLT_MAX");
    expect_converts(kInf, 0x7c00, "inf");
    expect_converts(-kInf, 0xfc00, "-inf");
    expect_converts(two24, 0x0001, "2^-24, the least subnormal");
    expect_converts(two25, 0x0000, "2^-25, a tie to zero");
    expect_converts(-two25, 0x8000, "-2^-25, a tie to -0");
    expect_converts(std::nextafter(two25, 1.0f), 0x0001, "just above 2^-25");
    expect_converts(std::nextafter(two25, 0.0f), 0x0000, "just below 2^-25");
    expect_converts(3.0f * two25, 0x0002, "3 * 2^-25, a tie to 2 * 2^-24");
    expect_converts(5.0f * two25, 0x0002, "5 * 2^-25, a tie to 2 * 2^-24");
    expect_converts(7.0f * two25, 0x0004, "7 * 2^-25, a tie to 4 * 2^-24");
    expect_converts(1023.0f * two24, 0x03ff, "the largest subnormal");
    expect_converts(two14 - two25, 0x0400, "the tie between the subnormals and the normals");
    expect_converts(std::nextafter(two14 - two25, 0.0f), 0x03ff, "just below that tie");
    expect_converts(two14, 0x0400, "2^-14, the least normal");
    expect_converts(0.0f, 0x0000, "0");
    expect_converts(-0.0f, 0x8000, "-0");
    expect_converts(std::numeric_limits<float>::denorm_min(), 0x0000, "the least float");
    expect_converts(-std::numeric_limits<float>::denorm_min(), 0x8000, "-the least float");
    expect_converts(FLT_MIN, 0x0000, "FLT_MIN");
    expect_converts(1.0f, 0x3c00, "1");
    expect_converts(1.0f + std::ldexp(1.0f, -11), 0x3c00, "1 + 2^-11, a tie to 1");
    expect_converts(1.0f + 3.0f * std::ldexp(1.0f, -11), 0x3c02, "1 + 3 * 2^-11, a tie up");
    expect_converts(std::nextafter(1.0f + std::ldexp(1.0f, -11), 2.0f), 0x3c01, "above a tie");
    expect_converts(-2.0f, 0xc000, "-2");
    expect_converts(0.1f, 0x2e66, "0.1");
    expect_converts(2047.5f, 0x6800, "2047.5 rounds up to 2048 (a carry into the exponent)");
    expect_converts(std::numeric_limits<float>::quiet_NaN(), 0x7e00, "NaN");
    expect_converts(-std::numeric_limits<float>::quiet_NaN(), 0xfe00, "-NaN");
    expect_converts(std::bit_cast<float>(0x7f800001u), 0x7e00, "a signalling NaN");
    expect_converts(std::bit_cast<float>(0xffffffffu), 0xfe00, "a negative NaN, all payload");
}

// Floats around every half: the half itself, its neighbouring floats, the midpoint to the next
// half and the floats either side of it, each with both signs.
std::vector<float> floats_around_every_half() {
    std::vector<float> out;
    const std::vector<double>& v = half_table().values;
    for (size_t i = 0; i + 1 < v.size(); ++i) {
        const float value = float(v[i]);
        const float mid = float((v[i] + v[i + 1]) / 2.0);  // exact in float too
        for (float f : {value, std::nextafter(value, kInf), std::nextafter(value, 0.0f), mid,
                        std::nextafter(mid, kInf), std::nextafter(mid, 0.0f)}) {
            out.push_back(f);
            out.push_back(-f);
        }
    }
    return out;
}

// Random bit patterns (every exponent, NaNs, infinities), and random values near the halves'
// range with random mantissas.
std::vector<float> random_floats(uint32_t seed, int count) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<uint32_t> bits;
    std::uniform_int_distribution<int> exponent(-30, 17);
    std::vector<float> out;
    for (int i = 0; i < count; ++i) {
        out.push_back(std::bit_cast<float>(bits(rng)));
        const float m = std::bit_cast<float>((bits(rng) & 0x807fffffu) | 0x3f800000u);  // +-[1, 2)
        out.push_back(std::ldexp(m, exponent(rng)));
    }
    return out;
}

TEST(Half, AgreesWithTheReferenceAroundEveryHalf) {
    int failures = 0;
    for (float f : floats_around_every_half()) {
        const uint16_t expected = ref_half_from_float(f);
        if (half_from_float(f) != expected && ++failures <= 10) {
            ADD_FAILURE() << f << " (" << hex(std::bit_cast<uint32_t>(f))
                          << "): " << hex(half_from_float(f)) << " instead of " << hex(expected);
        }
    }
    EXPECT_EQ(failures, 0);
}

TEST(Half, AgreesWithTheReferenceOnRandomFloats) {
    int failures = 0;
    for (float f : random_floats(2024, 1 << 20)) {
        const uint16_t expected = ref_half_from_float(f);
        if (half_from_float(f) != expected && ++failures <= 10) {
            ADD_FAILURE() << f << " (" << hex(std::bit_cast<uint32_t>(f))
                          << "): " << hex(half_from_float(f)) << " instead of " << hex(expected);
        }
    }
    EXPECT_EQ(failures, 0);
}

// The lane versions against the scalar ones: every lane the same bits, at every width.
template <int N>
void check_lanes_against_scalar() {
    if constexpr (!simd::kWidthAvailable<N>) {
        GTEST_SKIP() << "width " << N << " is not available in this build (TESSERA_SIMD_WIDTH "
                     << simd::kWidth << ")";
    } else {
        using F = simd::Float<N>;
        using I = simd::Int<N>;
        // Every half widened; the lanes of a group hold different halves.
        for (uint32_t base = 0; base <= 0xffffu; base += N) {
            int32_t in[N];
            for (int l = 0; l < N; ++l) in[l] = int32_t((base + uint32_t(l) * 4099u) & 0xffffu);
            const F wide = float_from_half(I::load(in));
            for (int l = 0; l < N; ++l) {
                ASSERT_EQ(std::bit_cast<uint32_t>(wide.lane(l)),
                          std::bit_cast<uint32_t>(float_from_half(uint16_t(in[l]))))
                    << "float_from_half<" << N << "> of " << hex(uint32_t(in[l]));
            }
        }
        // Floats narrowed: every half's float, the floats around the halves, random ones, and
        // the boundaries.
        std::vector<float> inputs;
        for (uint32_t h = 0; h <= 0xffffu; ++h) inputs.push_back(float_from_half(uint16_t(h)));
        for (float f : floats_around_every_half()) inputs.push_back(f);
        for (float f : random_floats(7 + N, 1 << 18)) inputs.push_back(f);
        for (float f : {65520.0f, std::nextafter(65520.0f, 0.0f), std::ldexp(1.0f, -25), kInf,
                        -kInf, std::numeric_limits<float>::quiet_NaN(), FLT_MAX, -FLT_MAX,
                        std::numeric_limits<float>::denorm_min(), -0.0f})
            inputs.push_back(f);
        while (inputs.size() % N != 0) inputs.push_back(0.0f);
        for (size_t base = 0; base < inputs.size(); base += N) {
            const I narrow = half_from_float(F::load(&inputs[base]));
            for (int l = 0; l < N; ++l) {
                const float f = inputs[base + size_t(l)];
                ASSERT_EQ(uint32_t(narrow.lane(l)), uint32_t(half_from_float(f)))
                    << "half_from_float<" << N << "> of " << f << " ("
                    << hex(std::bit_cast<uint32_t>(f)) << ")";
            }
        }
    }
}

TEST(HalfLanes, Width1MatchesScalar) { check_lanes_against_scalar<1>(); }
TEST(HalfLanes, Width4MatchesScalar) { check_lanes_against_scalar<4>(); }
TEST(HalfLanes, Width8MatchesScalar) { check_lanes_against_scalar<8>(); }
TEST(HalfLanes, Width16MatchesScalar) { check_lanes_against_scalar<16>(); }

}  // namespace
}  // namespace tessera
