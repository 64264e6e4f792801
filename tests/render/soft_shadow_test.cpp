// The contract's soft shadows: each floor pixel's shadow factor worked out here from the light
// camera's formulas (which texels the card covers, which 3x3 texels a floor point reads, the
// slope-scaled bias), in double, and compared with the frame's colours.
#include <gtest/gtest.h>

#include <cmath>

#include "render/scene_renderer.h"
#include "render_scene.h"

namespace {

using namespace render_test;
using render::RenderSettings;
using render::Shading;

constexpr int kImage = 96;

// The specular term's N.H for the floor point (px, py, 0) with N = (0, 0, 1), light towards `l`.
double floor_n_dot_h(double px, double py, const double l[3]) {
    const double v[3] = {-px, -py, 5.0};
    const double vl = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double h[3] = {l[0] + v[0] / vl, l[1] + v[1] / vl, l[2] + v[2] / vl};
    return h[2] / std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
}

// A floor z = 0 over [-2, 2]^2 and a card at z = 1 over x in [-2, -0.5], y in [-1, 1], lit
// straight down: the light camera looks down -z with x right and y up, and the card's shadow
// edge x = -0.5 lies in view (the card hides the floor only for x below -0.625).
TEST(SoftShadows, TheFilterCountsTheLitTexelsAroundEachPoint) {
    constexpr int kMap = 64;
    const double card_x0 = -2.0, card_x1 = -0.5, card_y0 = -1.0, card_y1 = 1.0;
    const scene::Scene s =
        scene_of({rectangle(-2, 2, -2, 2, 0, 0),
                  rectangle(float(card_x0), float(card_x1), float(card_y0), float(card_y1), 1, 1)},
                 {plain({0.5f, 0.5f, 0.5f}), plain({0, 0, 1})});
    RenderSettings settings = front_view(Shading::lit, kImage);
    settings.shadow_map_size = kMap;
    settings.light_dir = vec3(0.0f, 0.0f, -1.0f);

    // Bounds (-2, -2, 0) to (2, 2, 1): C = (0, 0, 0.5), R = half the diagonal. The light's
    // orthographic camera spans [-R, R] in x and y about C; texel (column, row) has its centre
    // at x = R ((column + 0.5) / N * 2 - 1), y = R (1 - (row + 0.5) / N * 2), row 0 at +y.
    const double radius = 0.5 * std::sqrt(4.0 * 4.0 * 2.0 + 1.0);
    const auto card_covers = [&](int column, int row) {
        const double x = radius * ((column + 0.5) / kMap * 2.0 - 1.0);
        const double y = radius * (1.0 - (row + 0.5) / kMap * 2.0);
        return x > card_x0 && x < card_x1 && y > card_y0 && y < card_y1;
    };
    // No texel centre lies on the card's edges, so the map's contents do not hang on the rule.
    for (int i = 0; i < kMap; ++i) {
        const double c = radius * ((i + 0.5) / kMap * 2.0 - 1.0);
        ASSERT_GT(std::fabs(c - card_x1), 1e-3);
        ASSERT_GT(std::fabs(std::fabs(c) - 1.0), 1e-3);
    }

    const ColorImage image = draw_picture(s, settings, true);
    const ColorImage reference = draw_picture(s, settings, false);
    const double l[3] = {0.0, 0.0, 1.0};
    int checked = 0, penumbra = 0, wrong = 0, differs_from_reference = 0;
    for (int y = 0; y < kImage; ++y)
        for (int x = 0; x < kImage; ++x) {
            differs_from_reference += !(image.at(x, y) == reference.at(x, y));
            const auto [cx, cy] = front_view_hit(x, y, 1.0, kImage);
            if (cx > card_x0 && cx < card_x1 && cy > card_y0 && cy < card_y1) continue;  // card
            const auto [fx, fy] = front_view_hit(x, y, 0.0, kImage);
            if (std::fabs(fx) > 1.95 || std::fabs(fy) > 1.95) continue;  // near the floor's edge
            const double u = (fx / radius * 0.5 + 0.5) * kMap, v = (fy / radius * 0.5 + 0.5) * kMap;
            // Points within a hundredth of a texel of a texel's side may read either texel.
            const double fu = u - std::floor(u), fv = v - std::floor(v);
            if (fu < 0.01 || fu > 0.99 || fv < 0.01 || fv > 0.99) continue;
            const int column = int(std::floor(u)), row = kMap - 1 - int(std::floor(v));
            // The floor is 0.5 / R deeper than the card from the light, far beyond the bias
            // (0.0005 with the light along the normal), and no deeper than itself: a texel is
            // lit unless the card covers it.
            int lit = 0;
            for (int j = -1; j <= 1; ++j)
                for (int i = -1; i <= 1; ++i) lit += !card_covers(column + i, row + j);
            const double shadow = lit / 9.0;
            penumbra += lit > 0 && lit < 9;
            const double spec = 0.25 * shadow * std::pow(floor_n_dot_h(fx, fy, l), 32);
            const double expected = 255.0 * (0.5 * (0.2 + 0.8 * shadow) + spec);
            const Rgba8 p = image.at(x, y);
            ++checked;
            if (std::fabs(p.r - expected) > 1.0 || p.r != p.g || p.r != p.b) {
                if (++wrong <= 5)
                    ADD_FAILURE() << "pixel (" << x << ", " << y << "): " << int(p.r)
                                  << ", expected " << expected << " (" << lit << "/9 lit)";
            }
        }
    EXPECT_GT(checked, 4000);
    EXPECT_GT(penumbra, 100) << "the penumbra along the card's edge";
    EXPECT_EQ(wrong, 0);
    EXPECT_EQ(differs_from_reference, 0);
}

// A floor lit at a grazing angle (84 degrees from its normal) with nothing above it: with the
// contract's slope-scaled bias no texel around any point shadows the floor itself, so every
// pixel is fully lit. A fixed bias of 0.002 leaves bands of acne here (the floor's depth in the
// map changes by tan(84 deg) / N = 0.039 a texel).
TEST(SoftShadows, AGrazingLightLeavesNoAcne) {
    constexpr int kMap = 256;
    const scene::Scene s = scene_of({rectangle(-2, 2, -2, 2, 0, 0)}, {plain({0.5f, 0.5f, 0.5f})});
    RenderSettings settings = front_view(Shading::lit, kImage);
    settings.shadow_map_size = kMap;
    settings.light_dir = vec3(-1.0f, 0.0f, -0.105f);
    const double norm = std::sqrt(1.0 + 0.105 * 0.105);
    const double l[3] = {1.0 / norm, 0.0, 0.105 / norm};
    const ColorImage image = draw_picture(s, settings, true);
    int checked = 0, wrong = 0;
    for (int y = 0; y < kImage; ++y)
        for (int x = 0; x < kImage; ++x) {
            const auto [fx, fy] = front_view_hit(x, y, 0.0, kImage);
            if (std::fabs(fx) > 1.98 || std::fabs(fy) > 1.98) continue;
            const double spec = 0.25 * std::pow(floor_n_dot_h(fx, fy, l), 32);
            const double expected = 255.0 * (0.5 * (0.2 + 0.8 * l[2]) + spec);
            ++checked;
            const Rgba8 p = image.at(x, y);
            if (std::fabs(p.r - expected) > 1.0 && ++wrong <= 5)
                ADD_FAILURE() << "pixel (" << x << ", " << y << "): " << int(p.r) << ", expected "
                              << expected;
        }
    EXPECT_GT(checked, 5000);
    EXPECT_EQ(wrong, 0);
}

}  // namespace
