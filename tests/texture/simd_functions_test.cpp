// log2, exp2 and pow from simd/functions.h: accuracy against the double-precision std::
// functions, special values, and the same bits at every width as for plain floats.
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "tessera/simd/functions.h"

namespace tessera {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

uint32_t bits(float f) { return std::bit_cast<uint32_t>(f); }

// Every float exponent, each with a handful of random mantissas, plus subnormals.
std::vector<float> positive_floats() {
    std::mt19937 rng(42);
    std::uniform_int_distribution<uint32_t> mantissa(0, (1u << 23) - 1);
    std::vector<float> xs;
    for (uint32_t e = 0; e < 255; ++e) {
        for (int i = 0; i < 64; ++i) {
            const uint32_t m = i == 0 ? 0 : i == 1 ? (1u << 23) - 1 : mantissa(rng);
            const float x = std::bit_cast<float>((e << 23) | m);
            if (x > 0) xs.push_back(x);
        }
    }
    // Close to 1, where log2 is close to 0 and its relative error is the hardest to keep.
    for (int i = -300; i <= 300; ++i)
        xs.push_back(std::nextafter(1.0f, i < 0 ? 0.0f : 2.0f) + float(i) * 1e-7f);
    return xs;
}

TEST(SimdFunctions, Log2Accuracy) {
    double worst = 0;
    float worst_x = 0;
    for (float x : positive_floats()) {
        if (!(x > 0)) continue;
        const double want = std::log2(double(x));
        const double got = simd::log2(x);
        const double error = std::fabs(got - want) / std::max(1.0, std::fabs(want));
        if (error > worst) {
            worst = error;
            worst_x = x;
        }
        // Near 1 the result is small: it must be relatively accurate too.
        if (std::fabs(want) < 1 && want != 0) {
            ASSERT_LE(std::fabs(got - want) / std::fabs(want), 1e-6) << x;
        }
    }
    EXPECT_LE(worst, 1.5e-7) << "at x = " << worst_x;
    std::printf("log2: worst error %.3g (relative, or absolute below 1) at %g\n", worst,
                double(worst_x));
}

TEST(SimdFunctions, Log2ExactAndSpecialValues) {
    for (int e = -149; e <= 127; ++e) EXPECT_EQ(simd::log2(std::ldexp(1.0f, e)), float(e)) << e;
    EXPECT_EQ(simd::log2(0.0f), -kInf);
    EXPECT_EQ(simd::log2(-0.0f), -kInf);
    EXPECT_EQ(simd::log2(kInf), kInf);
    EXPECT_TRUE(std::isnan(simd::log2(-1.0f)));
    EXPECT_TRUE(std::isnan(simd::log2(-kInf)));
    EXPECT_TRUE(std::isnan(simd::log2(-1e-45f)));
    EXPECT_TRUE(std::isnan(simd::log2(std::nanf(""))));
    EXPECT_NEAR(simd::log2(FLT_MAX), std::log2(double(FLT_MAX)), 2e-5);
    EXPECT_NEAR(simd::log2(1e-45f), std::log2(double(1e-45f)), 2e-5);  // smallest subnormal
}

TEST(SimdFunctions, Exp2Accuracy) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> x(-149.0f, 127.99f), small(-1.0f, 1.0f);
    double worst = 0;
    float worst_x = 0;
    for (int i = 0; i < 200000; ++i) {
        const float v = i % 2 ? x(rng) : small(rng);
        const double want = std::exp2(double(v));
        const double got = simd::exp2(v);
        // Below 2^-126 the result is subnormal and has fewer bits: measure absolute error there.
        const double error = std::fabs(got - want) / std::max(want, double(FLT_MIN));
        if (error > worst) {
            worst = error;
            worst_x = v;
        }
    }
    EXPECT_LE(worst, 1.5e-7) << "at x = " << worst_x;
    std::printf("exp2: worst relative error %.3g at %g\n", worst, double(worst_x));
}

TEST(SimdFunctions, Exp2ExactAndSpecialValues) {
    for (int e = -149; e <= 127; ++e) EXPECT_EQ(simd::exp2(float(e)), std::ldexp(1.0f, e)) << e;
    EXPECT_EQ(simd::exp2(128.0f), kInf);
    EXPECT_EQ(simd::exp2(1000.0f), kInf);
    EXPECT_EQ(simd::exp2(kInf), kInf);
    EXPECT_EQ(simd::exp2(-151.0f), 0.0f);
    EXPECT_EQ(simd::exp2(-1000.0f), 0.0f);
    EXPECT_EQ(simd::exp2(-kInf), 0.0f);
    EXPECT_EQ(simd::exp2(0.0f), 1.0f);
    EXPECT_EQ(simd::exp2(-0.0f), 1.0f);
    EXPECT_TRUE(std::isnan(simd::exp2(std::nanf(""))));
    EXPECT_NEAR(simd::exp2(127.5f) / std::exp2(127.5), 1.0, 3e-7);
    EXPECT_NEAR(simd::exp2(-149.5f), std::exp2(-149.5), 1e-45);
}

TEST(SimdFunctions, PowAccuracy) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> base_exp(-20.0f, 20.0f), y(-8.0f, 8.0f),
        shininess(1.0f, 256.0f), unit(0.0f, 1.0f);
    double worst_near_one = 0, worst_scaled = 0;
    for (int i = 0; i < 200000; ++i) {
        float x, p;
        if (i % 2) {
            x = std::exp2(base_exp(rng));
            p = y(rng);
        } else {  // a specular highlight: cos^shininess
            x = unit(rng);
            p = shininess(rng);
        }
        if (!(x > 0)) continue;
        const double want = std::pow(double(x), double(p));
        if (want < FLT_MIN || want > FLT_MAX) continue;
        const double got = simd::pow(x, p);
        const double error = std::fabs(got - want) / want;
        const double magnitude = std::fabs(double(p) * std::log2(double(x)));
        if (magnitude <= 2) worst_near_one = std::max(worst_near_one, error);
        worst_scaled = std::max(worst_scaled, error / (1 + magnitude));
    }
    EXPECT_LE(worst_near_one, 5e-7);  // results between 1/4 and 4
    EXPECT_LE(worst_scaled, 2.5e-7);
    std::printf("pow: worst relative error %.3g for results in [1/4, 4], %.3g * (1 + |y log2 x|)\n",
                worst_near_one, worst_scaled);
}

TEST(SimdFunctions, PowSpecialValues) {
    EXPECT_EQ(simd::pow(2.0f, 10.0f), 1024.0f);
    EXPECT_EQ(simd::pow(4.0f, 0.5f), 2.0f);
    EXPECT_EQ(simd::pow(1.0f, 1e9f), 1.0f);
    EXPECT_EQ(simd::pow(3.0f, 0.0f), 1.0f);
    EXPECT_EQ(simd::pow(0.0f, 0.0f), 1.0f);
    EXPECT_EQ(simd::pow(0.0f, 2.0f), 0.0f);
    EXPECT_EQ(simd::pow(0.0f, -2.0f), kInf);
    EXPECT_EQ(simd::pow(10.0f, 100.0f), kInf);
    EXPECT_EQ(simd::pow(10.0f, -100.0f), 0.0f);
    EXPECT_TRUE(std::isnan(simd::pow(-2.0f, 2.0f)));
}

template <int N>
void check_width() {
    if constexpr (!simd::kWidthAvailable<N>) {
        GTEST_SKIP() << "width " << N << " is not available in this build";
    } else {
        std::vector<float> xs = positive_floats();
        const float specials[] = {0.0f,    -0.0f,   kInf,     -kInf,   std::nanf(""),
                                  -1.0f,   1e-45f,  200.0f,   -200.0f, 127.9f,
                                  -150.0f, FLT_MAX, -FLT_MAX, 0.5f,    1.0f};
        for (float s : specials) xs.push_back(s);
        // Exponents for exp2 and pow: the same values, scaled into range.
        std::vector<float> ys;
        for (float x : xs) ys.push_back(std::isfinite(x) ? std::fmod(x, 150.0f) : x);
        while (xs.size() % N) {
            xs.push_back(1.0f);
            ys.push_back(1.0f);
        }
        for (size_t i = 0; i < xs.size(); i += N) {
            const simd::Float<N> x = simd::Float<N>::load(&xs[i]);
            const simd::Float<N> y = simd::Float<N>::load(&ys[i]);
            const simd::Float<N> l = simd::log2(x), e = simd::exp2(y), p = simd::pow(x, y);
            for (int lane = 0; lane < N; ++lane) {
                ASSERT_EQ(bits(l.lane(lane)), bits(simd::log2(xs[i + lane]))) << xs[i + lane];
                ASSERT_EQ(bits(e.lane(lane)), bits(simd::exp2(ys[i + lane]))) << ys[i + lane];
                ASSERT_EQ(bits(p.lane(lane)), bits(simd::pow(xs[i + lane], ys[i + lane])))
                    << xs[i + lane] << "^" << ys[i + lane];
            }
        }
    }
}

TEST(SimdFunctions, Width4MatchesFloat) { check_width<4>(); }
TEST(SimdFunctions, Width8MatchesFloat) { check_width<8>(); }
TEST(SimdFunctions, Width16MatchesFloat) { check_width<16>(); }

}  // namespace
}  // namespace tessera
