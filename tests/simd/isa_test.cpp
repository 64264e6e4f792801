// The lane width a translation unit gets from its compiler flags, and the CPU's ISAs as the
// library reports them.
#include <gtest/gtest.h>

#include <cstring>

#include "tessera/simd/lanes.h"

namespace tessera::simd {
namespace {

TEST(Isa, WidthFollowsTheCompilersTarget) {
#if defined(__AVX512F__)
    EXPECT_EQ(kWidth, 16);
#elif defined(__AVX2__)
    EXPECT_EQ(kWidth, 8);
#elif defined(__SSE4_1__)
    EXPECT_EQ(kWidth, 4);
#else
    EXPECT_EQ(kWidth, 1);
#endif
    EXPECT_EQ(FloatN::lanes, kWidth);
    EXPECT_EQ(IntN::lanes, kWidth);
    EXPECT_EQ(MaskN::lanes, kWidth);
}

TEST(Isa, WidthsAtOrBelowTheUnitsAreAvailable) {
    EXPECT_TRUE(kWidthAvailable<1>);
    EXPECT_EQ(kWidthAvailable<4>, kWidth >= 4);
    EXPECT_EQ(kWidthAvailable<8>, kWidth >= 8);
    EXPECT_EQ(kWidthAvailable<16>, kWidth >= 16);
    EXPECT_FALSE(kWidthAvailable<2>);
    EXPECT_FALSE(kWidthAvailable<32>);
}

// This test runs, so the CPU executes what the unit was compiled for.
TEST(Isa, CpuSupportsThisUnitsIsa) {
    const Isa unit = kWidth >= 16  ? Isa::avx512
                     : kWidth >= 8 ? Isa::avx2
                     : kWidth >= 4 ? Isa::sse4
                                   : Isa::scalar;
    EXPECT_TRUE(cpu_supports(unit));
    EXPECT_TRUE(cpu_supports(Isa::scalar));
    EXPECT_TRUE(cpu_supports(best_cpu_isa()));
    EXPECT_GE(int(best_cpu_isa()), int(unit));
    EXPECT_EQ(isa_lanes(unit), kWidth);
}

TEST(Isa, NamesAreDistinctAndParseBack) {
    const Isa all[] = {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512};
    for (Isa a : all) {
        ASSERT_NE(isa_name(a), nullptr);
        Isa parsed = Isa::scalar;
        EXPECT_TRUE(parse_isa(isa_name(a), parsed));
        EXPECT_EQ(parsed, a);
        for (Isa b : all) {
            if (a != b) {
                EXPECT_STRNE(isa_name(a), isa_name(b));
            }
        }
    }
    Isa untouched = Isa::avx2;
    EXPECT_FALSE(parse_isa("avx", untouched));
    EXPECT_FALSE(parse_isa("", untouched));
    EXPECT_FALSE(parse_isa("AVX2", untouched));
    EXPECT_EQ(untouched, Isa::avx2);
}

}  // namespace
}  // namespace tessera::simd
