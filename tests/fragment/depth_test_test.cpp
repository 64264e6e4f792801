// The fragment stage's depth test (DepthTest in include/tessera/kernel/fragment_stage.h): for every
// function and every lane width, lane for lane the IEEE comparison the function names, checked
// against the C++ operators (reference's depth_test_passes) on values that include NaN, both
// zeros, infinities and equal pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "tessera/kernel/fragment_stage.h"
#include "tessera/reference.h"

namespace tessera::detail {
namespace {

const std::vector<float>& values() {
    static const std::vector<float> v = {0.0f,
                                         -0.0f,
                                         0.25f,
                                         0.5f,
                                         1.0f,
                                         std::nextafter(0.5f, 1.0f),
                                         std::numeric_limits<float>::infinity(),
                                         -std::numeric_limits<float>::infinity(),
                                         std::numeric_limits<float>::quiet_NaN(),
                                         std::numeric_limits<float>::denorm_min()};
    return v;
}

template <int N, DepthMode M>
void expect_matches(DepthFunc f) {
    const DepthTest<N> test(f);
    const std::vector<float>& v = values();
    // Every (fragment, stored) pair, N at a time.
    std::vector<float> frag, stored;
    for (float a : v)
        for (float b : v) frag.push_back(a), stored.push_back(b);
    while (frag.size() % N) frag.push_back(0.0f), stored.push_back(1.0f);
    for (size_t i = 0; i < frag.size(); i += N) {
        const Mask<N> pass =
            test.template passes<M>(Float<N>::load(&frag[i]), Float<N>::load(&stored[i]));
        const uint32_t bits = pass.bits();
        for (int l = 0; l < N; ++l) {
            const bool expected = depth_test_passes(f, frag[i + l], stored[i + l]);
            EXPECT_EQ((bits >> l) & 1u, uint32_t(expected))
                << "function " << int(f) << " fragment " << frag[i + l] << " stored "
                << stored[i + l] << " width " << N;
        }
    }
}

template <int N>
void expect_all_functions() {
    for (DepthFunc f :
         {DepthFunc::never, DepthFunc::less, DepthFunc::lequal, DepthFunc::equal,
          DepthFunc::greater, DepthFunc::gequal, DepthFunc::notequal, DepthFunc::always})
        expect_matches<N, DepthMode::any>(f);
    expect_matches<N, DepthMode::less>(DepthFunc::less);
}

TEST(DepthTest, EveryFunctionIsItsComparisonLaneForLane) {
    expect_all_functions<1>();
#if TESSERA_SIMD_WIDTH >= 4
    expect_all_functions<4>();
#endif
#if TESSERA_SIMD_WIDTH >= 8
    expect_all_functions<8>();
#endif
#if TESSERA_SIMD_WIDTH >= 16
    expect_all_functions<16>();
#endif
}

}  // namespace
}  // namespace tessera::detail
