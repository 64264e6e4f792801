// Int<N> against Int<1>, lane by lane, for every operation of the lane interface.
#include <type_traits>

#include "simd/lane_check.h"

namespace tessera::simd::test {
namespace {

template <class W>
class IntLanes : public ::testing::Test {};
TYPED_TEST_SUITE(IntLanes, Widths, WidthName);

#define EXPECT_LANES(op, ...) \
    EXPECT_TRUE(lanes_match<TypeParam::value>(op, make_cases(__LINE__, kRandomRows, __VA_ARGS__)))

template <int N>
void int_interface() {
    using I = Int<N>;
    using M = Mask<N>;
    static_assert(I::lanes == N);
    static_assert(sizeof(I) == 4 * N);
    static_assert(std::is_trivially_copyable_v<I>);
    static_assert(std::is_trivially_default_constructible_v<I>);
    static_assert(std::is_convertible_v<int32_t, I>);
    [[maybe_unused]] I a{};
    [[maybe_unused]] const int32_t* cp = nullptr;
    [[maybe_unused]] int32_t* p = nullptr;
    static_assert(std::is_same_v<decltype(I::load(cp)), I>);
    static_assert(std::is_same_v<decltype(a.store(p)), void>);
    static_assert(std::is_same_v<decltype(I::iota()), I>);
    static_assert(std::is_same_v<decltype(a.lane(0)), int32_t>);
    static_assert(std::is_same_v<decltype(a + a), I>);
    static_assert(std::is_same_v<decltype(a - a), I>);
    static_assert(std::is_same_v<decltype(a * a), I>);
    static_assert(std::is_same_v<decltype(multiply_small(a, a)), I>);
    static_assert(std::is_same_v<decltype(-a), I>);
    static_assert(std::is_same_v<decltype(a & a), I>);
    static_assert(std::is_same_v<decltype(a | a), I>);
    static_assert(std::is_same_v<decltype(a ^ a), I>);
    static_assert(std::is_same_v<decltype(~a), I>);
    static_assert(std::is_same_v<decltype(a << 1), I>);
    static_assert(std::is_same_v<decltype(a >> 1), I>);
    static_assert(std::is_same_v<decltype(shift_right_logical(a, 1)), I>);
    static_assert(std::is_same_v<decltype(a += a), I&>);
    static_assert(std::is_same_v<decltype(a -= a), I&>);
    static_assert(std::is_same_v<decltype(a == a), M>);
    static_assert(std::is_same_v<decltype(a != a), M>);
    static_assert(std::is_same_v<decltype(a < a), M>);
    static_assert(std::is_same_v<decltype(a <= a), M>);
    static_assert(std::is_same_v<decltype(a > a), M>);
    static_assert(std::is_same_v<decltype(a >= a), M>);
    static_assert(std::is_same_v<decltype(min(a, a)), I>);
    static_assert(std::is_same_v<decltype(max(a, a)), I>);
    static_assert(std::is_same_v<decltype(select(M(), a, a)), I>);
    static_assert(std::is_same_v<decltype(gather(cp, a)), I>);
    static_assert(std::is_same_v<decltype(store_masked(p, M(), a)), void>);
    static_assert(std::is_same_v<decltype(a + 1), I>);
    static_assert(std::is_same_v<decltype(a < 0), M>);
}

TYPED_TEST(IntLanes, InterfaceMatchesScalar) { int_interface<TypeParam::value>(); }

TYPED_TEST(IntLanes, BroadcastFillsEveryLane) {
    constexpr int N = TypeParam::value;
    const auto [values] = make_cases(__LINE__, kRandomRows, ints());
    for (int32_t x : values) {
        const Int<N> implicit = x;
        const Int<N> direct(x);
        for (int i = 0; i < N; ++i) {
            ASSERT_EQ(implicit.lane(i), x) << i;
            ASSERT_EQ(direct.lane(i), x) << i;
        }
    }
}

TYPED_TEST(IntLanes, IotaHoldsLaneIndex) {
    constexpr int N = TypeParam::value;
    const Int<N> v = Int<N>::iota();
    for (int i = 0; i < N; ++i) EXPECT_EQ(v.lane(i), i);
}

TYPED_TEST(IntLanes, Add) {
    EXPECT_LANES([](auto a, auto b) { return a + b; }, ints(), ints());
}
TYPED_TEST(IntLanes, Subtract) {
    EXPECT_LANES([](auto a, auto b) { return a - b; }, ints(), ints());
}
TYPED_TEST(IntLanes, MultiplyKeepsLow32Bits) {
    EXPECT_LANES([](auto a, auto b) { return a * b; }, ints(), ints());
}
TYPED_TEST(IntLanes, MultiplySmallIsTheProductBelow2To15) {
    EXPECT_LANES([](auto a, auto b) { return multiply_small(a, b); }, indices(0, 1 << 15),
                 indices(0, 1 << 15));
}
TYPED_TEST(IntLanes, Negate) {
    EXPECT_LANES([](auto a) { return -a; }, ints());
}
TYPED_TEST(IntLanes, And) {
    EXPECT_LANES([](auto a, auto b) { return a & b; }, ints(), ints());
}
TYPED_TEST(IntLanes, Or) {
    EXPECT_LANES([](auto a, auto b) { return a | b; }, ints(), ints());
}
TYPED_TEST(IntLanes, Xor) {
    EXPECT_LANES([](auto a, auto b) { return a ^ b; }, ints(), ints());
}
TYPED_TEST(IntLanes, Not) {
    EXPECT_LANES([](auto a) { return ~a; }, ints());
}
TYPED_TEST(IntLanes, AddAssign) {
    EXPECT_LANES([](auto a, auto b) { return a += b; }, ints(), ints());
}
TYPED_TEST(IntLanes, SubtractAssign) {
    EXPECT_LANES([](auto a, auto b) { return a -= b; }, ints(), ints());
}
TYPED_TEST(IntLanes, CompoundAssignmentReturnsSelf) {
    constexpr int N = TypeParam::value;
    Int<N> a(1);
    EXPECT_EQ(&(a += 1), &a);
    EXPECT_EQ(&(a -= 1), &a);
}

// Every count in [0, 31], with the count both a run-time value and, below, a constant (the
// compiler picks a different instruction form for each).
TYPED_TEST(IntLanes, ShiftLeft) {
    for (int n = 0; n < 32; ++n)
        EXPECT_TRUE(lanes_match<TypeParam::value>([n](auto a) { return a << n; },
                                                  make_cases(n, 512, ints())))
            << "count " << n;
}
TYPED_TEST(IntLanes, ShiftRightArithmetic) {
    for (int n = 0; n < 32; ++n)
        EXPECT_TRUE(lanes_match<TypeParam::value>([n](auto a) { return a >> n; },
                                                  make_cases(n, 512, ints())))
            << "count " << n;
}
TYPED_TEST(IntLanes, ShiftRightLogical) {
    for (int n = 0; n < 32; ++n)
        EXPECT_TRUE(lanes_match<TypeParam::value>([n](auto a) { return shift_right_logical(a, n); },
                                                  make_cases(n, 512, ints())))
            << "count " << n;
}
TYPED_TEST(IntLanes, ShiftByConstants) {
    EXPECT_LANES([](auto a) { return (a << 0) ^ (a << 7) ^ (a << 31); }, ints());
    EXPECT_LANES([](auto a) { return (a >> 0) + (a >> 9) + (a >> 31); }, ints());
    EXPECT_LANES(
        [](auto a) {
            return shift_right_logical(a, 0) - shift_right_logical(a, 23) +
                   shift_right_logical(a, 31);
        },
        ints());
}

TYPED_TEST(IntLanes, Equal) {
    EXPECT_LANES([](auto a, auto b) { return a == b; }, ints(), ints());
}
TYPED_TEST(IntLanes, NotEqual) {
    EXPECT_LANES([](auto a, auto b) { return a != b; }, ints(), ints());
}
TYPED_TEST(IntLanes, Less) {
    EXPECT_LANES([](auto a, auto b) { return a < b; }, ints(), ints());
}
TYPED_TEST(IntLanes, LessEqual) {
    EXPECT_LANES([](auto a, auto b) { return a <= b; }, ints(), ints());
}
TYPED_TEST(IntLanes, Greater) {
    EXPECT_LANES([](auto a, auto b) { return a > b; }, ints(), ints());
}
TYPED_TEST(IntLanes, GreaterEqual) {
    EXPECT_LANES([](auto a, auto b) { return a >= b; }, ints(), ints());
}

TYPED_TEST(IntLanes, Min) {
    EXPECT_LANES([](auto a, auto b) { return min(a, b); }, ints(), ints());
}
TYPED_TEST(IntLanes, Max) {
    EXPECT_LANES([](auto a, auto b) { return max(a, b); }, ints(), ints());
}
TYPED_TEST(IntLanes, Select) {
    EXPECT_LANES([](auto m, auto a, auto b) { return select(m, a, b); }, bits(), ints(), ints());
}
TYPED_TEST(IntLanes, SelectEveryMaskPattern) {
    constexpr int N = TypeParam::value;
    std::vector<Bit> m;
    for (uint32_t p : mask_patterns<N>(__LINE__)) append_pattern<N>(m, p);
    std::mt19937 rng(__LINE__);
    std::vector<int32_t> a(m.size()), b(m.size());
    for (auto& x : a) x = random_int(rng);
    for (auto& x : b) x = random_int(rng);
    EXPECT_TRUE(lanes_match<N>([](auto k, auto x, auto y) { return select(k, x, y); }, m, a, b));
}
TYPED_TEST(IntLanes, ComparisonMasksCombineAndSelect) {
    EXPECT_LANES([](auto a, auto b) { return select((a < b) ^ (a == 0), a - b, a * b); }, ints(),
                 ints());
    EXPECT_LANES([](auto a, auto b) { return and_not(a >= b, a != b) | (a > 5); }, ints(), ints());
}

}  // namespace
}  // namespace tessera::simd::test
