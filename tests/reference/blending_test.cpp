// Blending in the reference pipeline against OpenGL's rules, computed here in double from the
// specification's tables (glBlendFuncSeparate, glBlendEquationSeparate, an 8-bit normalized
// target): every combination of colour factors and op, with alpha's rotated through theirs,
// a full-target quad of one colour over a target cleared to another.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "reference/support.h"

namespace tessera::test {
namespace {

double unit(double x) { return std::isnan(x) ? 0.0 : std::clamp(x, 0.0, 1.0); }

// The specification's table, as (R, G, B, A) factor vectors of source s, destination d and
// constant c (all already in [0, 1]).
std::array<double, 4> factor(BlendFactor f, const std::array<double, 4>& s,
                             const std::array<double, 4>& d, const std::array<double, 4>& c) {
    auto all = [](double x) { return std::array<double, 4>{x, x, x, x}; };
    auto minus = [](const std::array<double, 4>& v) {
        return std::array<double, 4>{1 - v[0], 1 - v[1], 1 - v[2], 1 - v[3]};
    };
    switch (f) {
        case BlendFactor::zero:
            return all(0);
        case BlendFactor::one:
            return all(1);
        case BlendFactor::src_color:
            return s;
        case BlendFactor::one_minus_src_color:
            return minus(s);
        case BlendFactor::dst_color:
            return d;
        case BlendFactor::one_minus_dst_color:
            return minus(d);
        case BlendFactor::src_alpha:
            return all(s[3]);
        case BlendFactor::one_minus_src_alpha:
            return all(1 - s[3]);
        case BlendFactor::dst_alpha:
            return all(d[3]);
        case BlendFactor::one_minus_dst_alpha:
            return all(1 - d[3]);
        case BlendFactor::constant_color:
            return c;
        case BlendFactor::one_minus_constant_color:
            return minus(c);
        case BlendFactor::constant_alpha:
            return all(c[3]);
        case BlendFactor::one_minus_constant_alpha:
            return all(1 - c[3]);
        case BlendFactor::src_alpha_saturate: {
            const double i = std::min(s[3], 1 - d[3]);
            return {i, i, i, 1};
        }
    }
    return all(0);
}

double apply(BlendOp op, double s, double d, double fs, double fd) {
    switch (op) {
        case BlendOp::add:
            return s * fs + d * fd;
        case BlendOp::subtract:
            return s * fs - d * fd;
        case BlendOp::reverse_subtract:
            return d * fd - s * fs;
        case BlendOp::min:
            return std::min(s, d);
        case BlendOp::max:
            return std::max(s, d);
    }
    return 0;
}

// The stored byte must be round(clamp(x) * 255); within 1/1000 of a half, where float and
// double may round apart, either neighbour.
::testing::AssertionResult stores(double x, int got) {
    const double scaled = unit(x) * 255.0;
    const double lower = std::floor(scaled);
    const bool tie = std::fabs(scaled - lower - 0.5) < 1e-3;
    const int expected = int(std::lround(scaled));
    if (got == expected || (tie && (got == int(lower) || got == int(lower) + 1)))
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "stored " << got << ", expected " << expected << " (from " << scaled << ")";
}

TEST(ReferenceBlending, EveryFactorPairAndOpFollowsTheSpecification) {
    std::mt19937 rng(77);
    std::uniform_real_distribution<float> colour(-0.3f, 1.3f);
    std::uniform_int_distribution<int> byte(0, 255);
    const int size = 4;
    const float whole = 1.0f;
    const ClipSpaceVertex quad[4] = {{{-whole, -whole, 0, 1}, {}},
                                     {{whole, -whole, 0, 1}, {}},
                                     {{whole, whole, 0, 1}, {}},
                                     {{-whole, whole, 0, 1}, {}}};
    const uint32_t indices[6] = {0, 1, 2, 0, 2, 3};
    ColorImage target = ColorImage::create(size, size).value();
    int checked = 0;
    const int F = int(std::size(kBlendFactors));
    for (int sf = 0; sf < F; ++sf) {
        for (int df = 0; df < F; ++df) {
            for (BlendOp op : kBlendOps) {
                BlendState b;
                b.enabled = true;
                b.src_color = kBlendFactors[sf];
                b.dst_color = kBlendFactors[df];
                b.color_op = op;
                b.src_alpha = kBlendFactors[(sf + df) % F];
                b.dst_alpha = kBlendFactors[(sf + 2 * df + 1) % F];
                b.alpha_op = kBlendOps[(sf + df) % 5];
                b.constant = vec4(colour(rng), colour(rng), colour(rng), colour(rng));
                const std::array<float, 4> src = {colour(rng), colour(rng), colour(rng),
                                                  colour(rng)};
                const Rgba8 dst{uint8_t(byte(rng)), uint8_t(byte(rng)), uint8_t(byte(rng)),
                                uint8_t(byte(rng))};

                ClipSpaceVertex v[4];
                for (int i = 0; i < 4; ++i) v[i] = {quad[i].position, src};
                target.clear(dst);
                DrawState st;
                st.cull = CullMode::none;
                st.blend = b;
                CountingShader shader;
                const Result<DrawStats> r =
                    reference::draw(shader, std::span<const ClipSpaceVertex>(v),
                                    std::span<const uint32_t>(indices), st, {&target, nullptr});
                ASSERT_TRUE(r.ok()) << r.status().message();
                ASSERT_EQ(r->fragments_shaded, uint64_t(size * size));

                std::array<double, 4> s, d, c;
                const uint8_t stored[4] = {dst.r, dst.g, dst.b, dst.a};
                for (int i = 0; i < 4; ++i) {
                    s[i] = unit(src[size_t(i)]);
                    d[i] = stored[i] / 255.0;
                    c[i] = unit(b.constant[i]);
                }
                const auto fs_rgb = factor(b.src_color, s, d, c);
                const auto fd_rgb = factor(b.dst_color, s, d, c);
                const auto fs_a = factor(b.src_alpha, s, d, c);
                const auto fd_a = factor(b.dst_alpha, s, d, c);
                double expected[4];
                for (int i = 0; i < 3; ++i)
                    expected[i] = apply(b.color_op, s[size_t(i)], d[size_t(i)], fs_rgb[size_t(i)],
                                        fd_rgb[size_t(i)]);
                expected[3] = apply(b.alpha_op, s[3], d[3], fs_a[3], fd_a[3]);

                for (int y = 0; y < size; ++y) {
                    for (int x = 0; x < size; ++x) {
                        const Rgba8 p = target.at(x, y);
                        const int got[4] = {p.r, p.g, p.b, p.a};
                        for (int i = 0; i < 4; ++i)
                            ASSERT_TRUE(stores(expected[i], got[i]))
                                << "channel " << i << " src factor " << sf << " dst factor " << df
                                << " op " << int(op) << " at (" << x << ", " << y << ")";
                    }
                }
                ++checked;
            }
        }
    }
    EXPECT_EQ(checked, F * F * 5);
}

// The presets are the usual formulas.
TEST(ReferenceBlending, PresetsAreTheUsualOverAndAdd) {
    const vec4 s(0.8f, 0.4f, 0.2f, 0.25f);
    const Rgba8 d{100, 201, 50, 128};
    const Rgba8 over = detail::blend_rgba8(BlendState::alpha(), s, d);
    EXPECT_EQ(over, (Rgba8{uint8_t(std::lround(0.8 * 0.25 * 255 + 100 * 0.75)),
                           uint8_t(std::lround(0.4 * 0.25 * 255 + 201 * 0.75)),
                           uint8_t(std::lround(0.2 * 0.25 * 255 + 50 * 0.75)),
                           uint8_t(std::lround(0.25 * 255 + 128 * 0.75))}));
    const Rgba8 pre = detail::blend_rgba8(BlendState::premultiplied_alpha(), s, d);
    EXPECT_EQ(pre.g, uint8_t(std::lround(0.4 * 255 + 201 * 0.75)));
    const Rgba8 add = detail::blend_rgba8(BlendState::additive(), s, d);
    EXPECT_EQ(add, (Rgba8{255, 255, uint8_t(std::lround(0.2 * 255 + 50)), 192}));
}

}  // namespace
}  // namespace tessera::test
