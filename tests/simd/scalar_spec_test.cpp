// Known answers for the width-1 lanes. The wider lanes are tested against width 1, so this pins
// down that the reference itself has the documented x86 semantics.
#include "simd/lane_check.h"

namespace tessera::simd::test {
namespace {

using F = Float<1>;
using I = Int<1>;
using M = Mask<1>;

const float kNan = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

TEST(ScalarSpec, MinMaxReturnSecondOperandOnNanOrEqual) {
    EXPECT_EQ(min(F(kNan), F(1.0f)).v, 1.0f);
    EXPECT_TRUE(std::isnan(min(F(1.0f), F(kNan)).v));
    EXPECT_EQ(max(F(kNan), F(1.0f)).v, 1.0f);
    EXPECT_TRUE(std::isnan(max(F(1.0f), F(kNan)).v));
    EXPECT_EQ(bits_of(min(F(-0.0f), F(0.0f)).v), bits_of(0.0f));
    EXPECT_EQ(bits_of(min(F(0.0f), F(-0.0f)).v), bits_of(-0.0f));
    EXPECT_EQ(min(I(INT32_MIN), I(INT32_MAX)).v, INT32_MIN);
    EXPECT_EQ(max(I(INT32_MIN), I(INT32_MAX)).v, INT32_MAX);
}

TEST(ScalarSpec, ComparisonsAreOrderedExceptNotEqual) {
    EXPECT_FALSE((F(kNan) == F(kNan)).v);
    EXPECT_TRUE((F(kNan) != F(kNan)).v);
    EXPECT_TRUE((F(kNan) != F(1.0f)).v);
    EXPECT_FALSE((F(kNan) < F(1.0f)).v);
    EXPECT_FALSE((F(kNan) >= F(1.0f)).v);
    EXPECT_TRUE((F(-0.0f) == F(0.0f)).v);
    EXPECT_TRUE((F(-kInf) < F(-FLT_MAX)).v);
}

TEST(ScalarSpec, RoundIsNearestEven) {
    EXPECT_EQ(round(F(0.5f)).v, 0.0f);
    EXPECT_EQ(round(F(1.5f)).v, 2.0f);
    EXPECT_EQ(round(F(2.5f)).v, 2.0f);
    EXPECT_EQ(round(F(-2.5f)).v, -2.0f);
    EXPECT_EQ(round(F(0.49999997f)).v, 0.0f);
    EXPECT_EQ(round(F(8388607.5f)).v, 8388608.0f);
    EXPECT_EQ(bits_of(round(F(-0.4f)).v), bits_of(-0.0f));
    EXPECT_EQ(bits_of(floor(F(-0.0f)).v), bits_of(-0.0f));
    EXPECT_EQ(bits_of(ceil(F(-0.5f)).v), bits_of(-0.0f));
    EXPECT_EQ(floor(F(-0.5f)).v, -1.0f);
}

TEST(ScalarSpec, ConversionsSaturateToIntMin) {
    EXPECT_EQ(truncate_to_int(F(1.9f)).v, 1);
    EXPECT_EQ(truncate_to_int(F(-1.9f)).v, -1);
    EXPECT_EQ(truncate_to_int(F(2147483520.0f)).v, 2147483520);
    EXPECT_EQ(truncate_to_int(F(-2147483648.0f)).v, INT32_MIN);
    EXPECT_EQ(truncate_to_int(F(2147483648.0f)).v, INT32_MIN);
    EXPECT_EQ(truncate_to_int(F(-2147483904.0f)).v, INT32_MIN);
    EXPECT_EQ(truncate_to_int(F(kNan)).v, INT32_MIN);
    EXPECT_EQ(truncate_to_int(F(kInf)).v, INT32_MIN);
    EXPECT_EQ(truncate_to_int(F(-kInf)).v, INT32_MIN);
    EXPECT_EQ(round_to_int(F(2.5f)).v, 2);
    EXPECT_EQ(round_to_int(F(-1.5f)).v, -2);
    EXPECT_EQ(round_to_int(F(2147483648.0f)).v, INT32_MIN);
    EXPECT_EQ(round_to_int(F(kNan)).v, INT32_MIN);
    EXPECT_EQ(to_float(I(16777217)).v, 16777216.0f);
    EXPECT_EQ(to_float(I(INT32_MAX)).v, 2147483648.0f);
    EXPECT_EQ(bit_cast_to_int(F(-0.0f)).v, INT32_MIN);
    EXPECT_EQ(bits_of(bit_cast_to_float(I(0x7f800001)).v), 0x7f800001u);
}

TEST(ScalarSpec, FmaRoundsOnce) {
    const float a = 1.0f + FLT_EPSILON, b = 1.0f - FLT_EPSILON;
    EXPECT_EQ(fma(F(a), F(b), F(-1.0f)).v, -FLT_EPSILON * FLT_EPSILON);
    EXPECT_EQ((F(a) * F(b) + F(-1.0f)).v, 0.0f);  // unfused: the product rounds to 1
}

TEST(ScalarSpec, IsFinite) {
    EXPECT_TRUE(is_finite(F(FLT_MAX)).v);
    EXPECT_TRUE(is_finite(F(float_of(1))).v);
    EXPECT_TRUE(is_finite(F(-0.0f)).v);
    EXPECT_FALSE(is_finite(F(kInf)).v);
    EXPECT_FALSE(is_finite(F(-kInf)).v);
    EXPECT_FALSE(is_finite(F(kNan)).v);
}

TEST(ScalarSpec, IntArithmeticWraps) {
    EXPECT_EQ((I(INT32_MAX) + I(1)).v, INT32_MIN);
    EXPECT_EQ((I(INT32_MIN) - I(1)).v, INT32_MAX);
    EXPECT_EQ((I(INT32_MIN) * I(-1)).v, INT32_MIN);
    EXPECT_EQ((I(65536) * I(65536)).v, 0);
    EXPECT_EQ((-I(INT32_MIN)).v, INT32_MIN);
    EXPECT_EQ((I(-1) << 31).v, INT32_MIN);
    EXPECT_EQ((I(-8) >> 1).v, -4);
    EXPECT_EQ((I(INT32_MIN) >> 31).v, -1);
    EXPECT_EQ(shift_right_logical(I(-1), 28).v, 15);
    EXPECT_EQ(shift_right_logical(I(INT32_MIN), 31).v, 1);
    EXPECT_EQ((~I(0)).v, -1);
}

TEST(ScalarSpec, MaskLaneIsBitZero) {
    EXPECT_FALSE(M::from_bits(2).v);
    EXPECT_TRUE(M::from_bits(3).v);
    EXPECT_EQ(M(true).bits(), 1u);
    EXPECT_FALSE(M().v);
    EXPECT_FALSE(and_not(M(true), M(true)).v);
    EXPECT_TRUE(and_not(M(false), M(true)).v);
    EXPECT_FALSE(and_not(M(true), M(false)).v);
    EXPECT_EQ(popcount(M(true)), 1);
}

TEST(ScalarSpec, GatherAndMaskedStore) {
    const float table[3] = {1.0f, 2.0f, 3.0f};
    EXPECT_EQ(gather(table + 1, I(-1)).v, 1.0f);
    float out = 5.0f;
    store_masked(&out, M(false), F(7.0f));
    EXPECT_EQ(out, 5.0f);
    store_masked(&out, M(true), F(7.0f));
    EXPECT_EQ(out, 7.0f);
}

}  // namespace
}  // namespace tessera::simd::test
