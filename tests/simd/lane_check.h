// Shared machinery of the lane tests: the list of widths the build has, generators of input
// columns (special values crossed with each other, then thousands of random rows), and
// lanes_match(), which runs an operation at width N and at width 1 on every lane and compares
// the results bit for bit.
//
// Inputs are columns, one per operand: a float column feeds Float<N>::load, an int32 column
// Int<N>::load and a Bit column Mask<N>::from_bits. Row r of the columns is lane r % N of vector
// r / N, so the same rows are seen lane by lane by the width-1 reference.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "tessera/simd/lanes.h"

namespace tessera::simd::test {

template <int N>
struct Width {
    static constexpr int value = N;
};

namespace detail {
template <class Out, class... Ws>
struct Available;
template <class... Out>
struct Available<::testing::Types<Out...>> {
    using type = ::testing::Types<Out...>;
};
template <class... Out, class W, class... Rest>
struct Available<::testing::Types<Out...>, W, Rest...> {
    using type = typename Available<
        std::conditional_t<kWidthAvailable<W::value>, ::testing::Types<Out..., W>,
                           ::testing::Types<Out...>>,
        Rest...>::type;
};
}  // namespace detail

// Width 1 stays in the list: it is trivially equal to itself, but it keeps every suite alive in a
// scalar build, where the generators and the reference still run.
using Widths = detail::Available<::testing::Types<>, Width<1>, Width<4>, Width<8>, Width<16>>::type;

struct WidthName {
    template <class W>
    static std::string GetName(int) {
        return "W" + std::to_string(W::value);
    }
};

// One mask lane in a column (std::vector<bool> has no data()).
struct Bit {
    bool on;
};

inline uint32_t bits_of(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}
inline float float_of(uint32_t u) {
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

// Equal bits, except that any two NaNs match: payloads are not part of the contract.
inline bool same(float a, float b) {
    return (std::isnan(a) && std::isnan(b)) || bits_of(a) == bits_of(b);
}
inline bool same(int32_t a, int32_t b) { return a == b; }
inline bool same(bool a, bool b) { return a == b; }

inline std::string show(float f) {
    char s[64];
    std::snprintf(s, sizeof s, "%.9g [0x%08x]", double(f), bits_of(f));
    return s;
}
inline std::string show(int32_t i) {
    char s[64];
    std::snprintf(s, sizeof s, "%d [0x%08x]", i, uint32_t(i));
    return s;
}
inline std::string show(bool b) { return b ? "true" : "false"; }
inline std::string show(Bit b) { return show(b.on); }

template <int N>
Float<N> make_arg(const float* p) {
    return Float<N>::load(p);
}
template <int N>
Int<N> make_arg(const int32_t* p) {
    return Int<N>::load(p);
}
template <int N>
Mask<N> make_arg(const Bit* p) {
    uint32_t bits = 0;
    for (int i = 0; i < N; ++i) bits |= uint32_t(p[i].on) << i;
    return Mask<N>::from_bits(bits);
}

// Runs op on every group of N rows at width N and on each row at width 1, and compares lanes.
template <int N, class Op, class... Ts>
::testing::AssertionResult lanes_match(Op op, const std::vector<Ts>&... cols) {
    const size_t rows = std::min({cols.size()...});
    size_t failures = 0, vectors = 0;
    std::ostringstream detail;
    for (size_t k = 0; k + N <= rows; k += N, ++vectors) {
        const auto r = op(make_arg<N>(cols.data() + k)...);
        for (int i = 0; i < N; ++i) {
            const auto e = op(make_arg<1>(cols.data() + k + i)...);
            if (same(r.lane(i), e.lane(0))) continue;
            if (++failures > 8) continue;
            detail << "\n  lane " << i << " of vector " << k / N << ", inputs (";
            ((detail << ' ' << show(cols[k + i])), ...);
            detail << " ): width " << N << " gives " << show(r.lane(i)) << ", width 1 gives "
                   << show(e.lane(0));
        }
    }
    if (vectors == 0) return ::testing::AssertionFailure() << "no input rows";
    if (failures != 0)
        return ::testing::AssertionFailure()
               << failures << " of " << vectors * N << " lanes differ" << detail.str();
    return ::testing::AssertionSuccess();
}

template <int N, class Op, class... Ts>
::testing::AssertionResult lanes_match(Op op, const std::tuple<std::vector<Ts>...>& cases) {
    return std::apply([&](const auto&... cols) { return lanes_match<N>(op, cols...); }, cases);
}

// Where one operand's values come from: values that must be tried (also in every combination
// with the other operands' special values), and a random generator for the bulk.
template <class T>
struct Source {
    std::vector<T> specials;
    std::function<T(std::mt19937&)> random;
};

inline constexpr size_t kRandomRows = 4096;
// Above this many combinations of special values, random combinations of them are drawn.
inline constexpr size_t kMaxCombinations = 100000;

// Columns with every combination of the sources' special values (or kMaxCombinations random
// ones), then random_rows rows in which each value is random or, one time in eight, special; the
// rows are shuffled, so specials land in every lane, and padded to a multiple of 16.
template <class... Ts>
std::tuple<std::vector<Ts>...> make_cases(uint32_t seed, size_t random_rows,
                                          const Source<Ts>&... src) {
    std::mt19937 rng(seed);
    auto sources = std::forward_as_tuple(src...);
    std::tuple<std::vector<Ts>...> cols;
    auto each = [&](auto&& f) {
        [&]<size_t... I>(std::index_sequence<I...>) {
            (f(std::get<I>(sources), std::get<I>(cols)), ...);
        }
        (std::index_sequence_for<Ts...>{});
    };
    auto pick_special = [&](const auto& s) { return s.specials[rng() % s.specials.size()]; };

    size_t combinations = 1;
    each([&](const auto& s, auto&) { combinations *= s.specials.size(); });
    if (combinations <= kMaxCombinations) {
        for (size_t c = 0; c < combinations; ++c) {
            size_t rest = c;
            each([&](const auto& s, auto& col) {
                col.push_back(s.specials[rest % s.specials.size()]);
                rest /= s.specials.size();
            });
        }
    } else {
        for (size_t c = 0; c < kMaxCombinations; ++c)
            each([&](const auto& s, auto& col) { col.push_back(pick_special(s)); });
    }
    size_t rows = std::get<0>(cols).size() + random_rows;
    rows = (rows + 15) / 16 * 16;
    while (std::get<0>(cols).size() < rows)
        each([&](const auto& s, auto& col) {
            col.push_back(rng() % 8 == 0 ? pick_special(s) : s.random(rng));
        });

    std::vector<size_t> order(rows);
    std::iota(order.begin(), order.end(), size_t(0));
    std::shuffle(order.begin(), order.end(), rng);
    each([&](const auto&, auto& col) {
        const auto copy = col;
        for (size_t i = 0; i < rows; ++i) col[i] = copy[order[i]];
    });
    return cols;
}

inline float uniform(std::mt19937& rng, float lo, float hi) {
    return std::uniform_real_distribution<float>(lo, hi)(rng);
}

// Values every float operation must get right: signed zeros, infinities, NaNs (quiet,
// signaling, negative), denormals, the extremes, and halves that decide rounding ties.
inline std::vector<float> special_floats() {
    const float inf = std::numeric_limits<float>::infinity();
    return {0.0f,
            -0.0f,
            inf,
            -inf,
            std::numeric_limits<float>::quiet_NaN(),
            -std::numeric_limits<float>::quiet_NaN(),
            float_of(0x7f800001u),  // signaling NaN
            float_of(0x7fc12345u),  // NaN with a payload
            float_of(0x00000001u),  // smallest denormal
            float_of(0x80000001u),
            float_of(0x007fffffu),  // largest denormal
            float_of(0x807fffffu),
            FLT_MIN,
            -FLT_MIN,
            FLT_MAX,
            -FLT_MAX,
            1.0f,
            -1.0f,
            0.5f,
            -0.5f,
            1.5f,
            -1.5f,
            2.5f,
            -2.5f,
            0.49999997f,
            -0.49999997f,
            1.0f / 3.0f,
            3.14159265f,
            1e-30f,
            -1e30f,
            8388607.5f,  // the largest float with a fraction
            8388608.0f,
            -8388609.0f,
            16777216.0f,
            2147483520.0f,  // the largest float below 2^31
            2147483648.0f,
            -2147483648.0f,
            -2147483904.0f,
            65536.0f,
            -7.0f};
}

inline float random_float(std::mt19937& rng) {
    switch (rng() % 6) {
        case 0:
            return float_of(uint32_t(rng()));  // anything, NaNs included
        case 1:
            return uniform(rng, -1.0f, 1.0f);
        case 2:
            return uniform(rng, -1e4f, 1e4f);
        case 3:
            return float(int(rng() % 161) - 80) * 0.25f;  // repeats, ties, exact integers
        case 4: {                                         // any finite normal
            const uint32_t exponent = 1 + rng() % 254;
            return float_of((uint32_t(rng()) & 0x807fffffu) | exponent << 23);
        }
        default:
            return float_of(uint32_t(rng()) & 0x807fffffu);  // denormal or zero
    }
}

inline Source<float> floats() { return {special_floats(), random_float}; }

// Floats for the conversions to int: the same specials plus the neighbourhood of +-2^31 and ties.
inline Source<float> conversion_floats() {
    auto specials = special_floats();
    for (int m = -4; m <= 4; ++m) {
        specials.push_back(2147483648.0f + float(m) * 256.0f);
        specials.push_back(-2147483648.0f + float(m) * 256.0f);
        specials.push_back(float(m) + 0.5f);
    }
    specials.push_back(4294967296.0f);
    specials.push_back(-1e20f);
    return {specials, [](std::mt19937& rng) {
                switch (rng() % 5) {
                    case 0:
                        return uniform(rng, -4.3e9f, 4.3e9f);
                    case 1:
                        return float(int(rng() % (1u << 23)) - (1 << 22)) + 0.5f;  // a tie
                    case 2: {  // within a few steps of +-2^31
                        const float step = float(int(rng() % 21) - 10) * 128.0f;
                        return (rng() % 2 ? 2147483648.0f : -2147483648.0f) + step;
                    }
                    case 3:
                        return uniform(rng, -100.0f, 100.0f);
                    default:
                        return random_float(rng);
                }
            }};
}

inline std::vector<int32_t> special_ints() {
    return {0,
            1,
            -1,
            2,
            -2,
            3,
            INT32_MIN,
            INT32_MAX,
            INT32_MIN + 1,
            INT32_MAX - 1,
            int32_t(0x55555555),
            int32_t(0xAAAAAAAAu),
            0x7FFF,
            0x8000,
            -0x8000,
            0xFFFF,
            0x10000,
            46341,  // its square overflows
            -46341,
            16777216,
            16777217,  // the first int a float cannot hold
            -16777219,
            0x7FFFFFC0,  // a tie between two floats
            0x7FFFFF80,
            int32_t(0x80000040u)};
}

inline int32_t random_int(std::mt19937& rng) {
    switch (rng() % 4) {
        case 0:
        case 1:
            return int32_t(uint32_t(rng()));
        case 2:
            return int32_t(rng() % 129) - 64;
        default: {  // a power of two, nudged
            const int32_t p = int32_t(1u << (rng() % 31));
            const int32_t nudge = int32_t(rng() % 5) - 2;
            return int32_t(uint32_t(rng() % 2 ? p : -p) + uint32_t(nudge));
        }
    }
}

inline Source<int32_t> ints() { return {special_ints(), random_int}; }

// Indices in [lo, hi), for gathers.
inline Source<int32_t> indices(int32_t lo, int32_t hi) {
    return {{lo, hi - 1, lo + 1, hi - 2}, [lo, hi](std::mt19937& rng) {
                return int32_t(lo + int64_t(rng() % uint32_t(hi - lo)));
            }};
}

inline Source<Bit> bits() {
    return {{Bit{false}, Bit{true}}, [](std::mt19937& rng) { return Bit{rng() % 2 == 1}; }};
}

// Mask bit patterns of width N: all of them up to 8 lanes, else the notable ones plus thousands
// of random ones.
template <int N>
std::vector<uint32_t> mask_patterns(uint32_t seed) {
    const uint32_t full = (1u << N) - 1;
    std::vector<uint32_t> p;
    if (N <= 8) {
        for (uint32_t b = 0; b <= full; ++b) p.push_back(b);
        return p;
    }
    p = {0u, full, 0x5555u & full, 0xAAAAu & full};
    for (int i = 0; i < N; ++i) {
        p.push_back(1u << i);
        p.push_back(full & ~(1u << i));
        p.push_back((1u << i) - 1);  // a prefix of lanes, as a partial span gives
        p.push_back(full & ~((1u << i) - 1));
    }
    std::mt19937 rng(seed);
    while (p.size() < 4096) p.push_back(uint32_t(rng()) & full);
    return p;
}

// Appends pattern's N lanes to a Bit column.
template <int N>
void append_pattern(std::vector<Bit>& col, uint32_t pattern) {
    for (int i = 0; i < N; ++i) col.push_back(Bit{((pattern >> i) & 1u) != 0});
}

}  // namespace tessera::simd::test
