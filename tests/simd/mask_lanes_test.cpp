// Mask<N> against Mask<1>, lane by lane: every bit pattern at widths 4 and 8 (every pair of
// patterns for the binary operations), thousands of random and notable ones at 16.
#include <bit>
#include <type_traits>

#include "simd/lane_check.h"

namespace tessera::simd::test {
namespace {

template <class W>
class MaskLanes : public ::testing::Test {};
TYPED_TEST_SUITE(MaskLanes, Widths, WidthName);

template <int N>
void mask_interface() {
    using M = Mask<N>;
    static_assert(M::lanes == N);
    static_assert(std::is_trivially_copyable_v<M>);
    static_assert(std::is_convertible_v<bool, M>);
    [[maybe_unused]] M m;
    static_assert(std::is_same_v<decltype(M::from_bits(0u)), M>);
    static_assert(std::is_same_v<decltype(m.bits()), uint32_t>);
    static_assert(std::is_same_v<decltype(m.lane(0)), bool>);
    static_assert(std::is_same_v<decltype(m & m), M>);
    static_assert(std::is_same_v<decltype(m | m), M>);
    static_assert(std::is_same_v<decltype(m ^ m), M>);
    static_assert(std::is_same_v<decltype(~m), M>);
    static_assert(std::is_same_v<decltype(and_not(m, m)), M>);
    static_assert(std::is_same_v<decltype(m &= m), M&>);
    static_assert(std::is_same_v<decltype(m |= m), M&>);
    static_assert(std::is_same_v<decltype(any(m)), bool>);
    static_assert(std::is_same_v<decltype(all(m)), bool>);
    static_assert(std::is_same_v<decltype(none(m)), bool>);
    static_assert(std::is_same_v<decltype(popcount(m)), int>);
}

TYPED_TEST(MaskLanes, InterfaceMatchesScalar) { mask_interface<TypeParam::value>(); }

TYPED_TEST(MaskLanes, DefaultIsAllFalse) {
    constexpr int N = TypeParam::value;
    const Mask<N> m;
    EXPECT_EQ(m.bits(), 0u);
    EXPECT_TRUE(none(m));
}

TYPED_TEST(MaskLanes, BroadcastFromBool) {
    constexpr int N = TypeParam::value;
    const Mask<N> t = true, f = false;
    EXPECT_EQ(t.bits(), (1u << N) - 1);
    EXPECT_EQ(f.bits(), 0u);
    for (int i = 0; i < N; ++i) {
        EXPECT_TRUE(t.lane(i));
        EXPECT_FALSE(f.lane(i));
    }
}

// Lane i is bit i, as at width 1 (which looks at bit 0 only): bits above lane N-1 are ignored.
TYPED_TEST(MaskLanes, FromBitsAndBitsAndLane) {
    constexpr int N = TypeParam::value;
    const uint32_t full = (1u << N) - 1;
    std::mt19937 rng(__LINE__);
    for (uint32_t p : mask_patterns<N>(__LINE__)) {
        for (uint32_t high : {0u, ~full, uint32_t(rng()) & ~full}) {
            const Mask<N> m = Mask<N>::from_bits(p | high);
            ASSERT_EQ(m.bits(), p) << std::hex << (p | high);
            for (int i = 0; i < N; ++i)
                ASSERT_EQ(m.lane(i), Mask<1>::from_bits((p | high) >> i).lane(0)) << i;
        }
    }
}

// All pairs of patterns at widths up to 8; at 16, the notable patterns against each other and
// random pairs.
template <int N>
std::pair<std::vector<Bit>, std::vector<Bit>> pattern_pairs() {
    const auto patterns = mask_patterns<N>(N);
    std::vector<Bit> a, b;
    if (N <= 8) {
        for (uint32_t p : patterns)
            for (uint32_t q : patterns) {
                append_pattern<N>(a, p);
                append_pattern<N>(b, q);
            }
    } else {
        for (size_t i = 0; i < 68; ++i)  // the notable ones come first
            for (size_t j = 0; j < 68; ++j) {
                append_pattern<N>(a, patterns[i]);
                append_pattern<N>(b, patterns[j]);
            }
        std::mt19937 rng(N);
        for (int k = 0; k < 20000; ++k) {
            append_pattern<N>(a, patterns[rng() % patterns.size()]);
            append_pattern<N>(b, patterns[rng() % patterns.size()]);
        }
    }
    return {a, b};
}

TYPED_TEST(MaskLanes, BinaryOperationsOnAllPatternPairs) {
    constexpr int N = TypeParam::value;
    const auto [a, b] = pattern_pairs<N>();
    EXPECT_TRUE(lanes_match<N>([](auto x, auto y) { return x & y; }, a, b)) << "&";
    EXPECT_TRUE(lanes_match<N>([](auto x, auto y) { return x | y; }, a, b)) << "|";
    EXPECT_TRUE(lanes_match<N>([](auto x, auto y) { return x ^ y; }, a, b)) << "^";
    EXPECT_TRUE(lanes_match<N>([](auto x, auto y) { return and_not(x, y); }, a, b)) << "and_not";
    EXPECT_TRUE(lanes_match<N>([](auto x, auto y) { return x &= y; }, a, b)) << "&=";
    EXPECT_TRUE(lanes_match<N>([](auto x, auto y) { return x |= y; }, a, b)) << "|=";
    EXPECT_TRUE(lanes_match<N>([](auto x, auto y) { return ~(x ^ ~y) | and_not(y, x); }, a, b))
        << "mixed";
}

TYPED_TEST(MaskLanes, NotOnAllPatterns) {
    constexpr int N = TypeParam::value;
    std::vector<Bit> a;
    for (uint32_t p : mask_patterns<N>(__LINE__)) append_pattern<N>(a, p);
    EXPECT_TRUE(lanes_match<N>([](auto x) { return ~x; }, a));
    EXPECT_TRUE(lanes_match<N>([](auto x) { return ~~x; }, a));
}

TYPED_TEST(MaskLanes, CompoundAssignmentReturnsSelf) {
    constexpr int N = TypeParam::value;
    Mask<N> m = true;
    EXPECT_EQ(&(m &= Mask<N>(true)), &m);
    EXPECT_EQ(&(m |= Mask<N>(false)), &m);
}

// any/all/none/popcount against the same question asked of each lane at width 1.
TYPED_TEST(MaskLanes, AnyAllNonePopcount) {
    constexpr int N = TypeParam::value;
    for (uint32_t p : mask_patterns<N>(__LINE__)) {
        const Mask<N> m = Mask<N>::from_bits(p);
        bool any1 = false, all1 = true, none1 = true;
        int count1 = 0;
        for (int i = 0; i < N; ++i) {
            const Mask<1> l = Mask<1>::from_bits(p >> i);
            any1 = any1 || any(l);
            all1 = all1 && all(l);
            none1 = none1 && none(l);
            count1 += popcount(l);
        }
        ASSERT_EQ(any(m), any1) << std::hex << p;
        ASSERT_EQ(all(m), all1) << std::hex << p;
        ASSERT_EQ(none(m), none1) << std::hex << p;
        ASSERT_EQ(popcount(m), count1) << std::hex << p;
        ASSERT_EQ(popcount(m), std::popcount(p));
    }
}

// Masks made by comparisons, not by from_bits, must answer the same.
TYPED_TEST(MaskLanes, ReductionsOfComparisonMasks) {
    constexpr int N = TypeParam::value;
    auto [a, b] = make_cases(__LINE__, kRandomRows, floats(), floats());
    for (size_t k = 0; k + N <= a.size(); k += N) {
        const Mask<N> m = Float<N>::load(&a[k]) < Float<N>::load(&b[k]);
        uint32_t expected = 0;
        for (int i = 0; i < N; ++i) expected |= uint32_t((Float<1>(a[k + i]) < b[k + i]).v) << i;
        ASSERT_EQ(m.bits(), expected);
        ASSERT_EQ(popcount(m), std::popcount(expected));
        ASSERT_EQ(any(m), expected != 0);
        ASSERT_EQ(all(m), expected == (1u << N) - 1);
        ASSERT_EQ(none(m), expected == 0);
        ASSERT_EQ(popcount(~m), N - std::popcount(expected));
    }
}

}  // namespace
}  // namespace tessera::simd::test
