// The build's ISA as the SIMD layer reports it, and the start-up check's view of this CPU.
#include <gtest/gtest.h>

#include <cstring>

#include "tessera/simd/lanes.h"

namespace tessera::simd {
namespace {

TEST(Isa, BuildIsaMatchesWidth) {
    static_assert(kWidth == TESSERA_SIMD_WIDTH);
    const Isa expected = TESSERA_SIMD_WIDTH >= 16  ? Isa::avx512
                         : TESSERA_SIMD_WIDTH >= 8 ? Isa::avx2
                         : TESSERA_SIMD_WIDTH >= 4 ? Isa::sse4
                                                   : Isa::scalar;
    EXPECT_EQ(build_isa(), expected);
    EXPECT_EQ(FloatN::lanes, kWidth);
    EXPECT_EQ(IntN::lanes, kWidth);
    EXPECT_EQ(MaskN::lanes, kWidth);
}

TEST(Isa, WidthsAtOrBelowTheBuildAreAvailable) {
    EXPECT_TRUE(kWidthAvailable<1>);
    EXPECT_EQ(kWidthAvailable<4>, kWidth >= 4);
    EXPECT_EQ(kWidthAvailable<8>, kWidth >= 8);
    EXPECT_EQ(kWidthAvailable<16>, kWidth >= 16);
    EXPECT_FALSE(kWidthAvailable<2>);
    EXPECT_FALSE(kWidthAvailable<32>);
}

// This binary got past the start-up check, so the CPU runs the build's ISA.
TEST(Isa, CpuSupportsBuildIsa) {
    EXPECT_TRUE(cpu_supports(build_isa()));
    EXPECT_TRUE(cpu_supports(Isa::scalar));
    EXPECT_TRUE(cpu_supports(best_cpu_isa()));
    EXPECT_GE(int(best_cpu_isa()), int(build_isa()));
}

TEST(Isa, NamesAreNonEmptyAndDistinct) {
    const Isa all[] = {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512};
    for (Isa a : all) {
        ASSERT_NE(isa_name(a), nullptr);
        EXPECT_GT(std::strlen(isa_name(a)), 0u);
        for (Isa b : all) {
            if (a != b) {
                EXPECT_STRNE(isa_name(a), isa_name(b));
            }
        }
    }
}

}  // namespace
}  // namespace tessera::simd
