// The contract's alpha modes and texture transform in whole frames, with every expectation
// worked out here: where a MASK gradient is cut, what two BLEND quads over an opaque one give
// with 8-bit rounding after each draw, what shadows a MASK or BLEND card casts, and which texel
// a transformed UV reads.
#include <gtest/gtest.h>

#include <cmath>

#include "render/scene_renderer.h"
#include "render_scene.h"

namespace {

using namespace render_test;
using render::RenderSettings;
using render::Shading;

constexpr double kPi = 3.14159265358979323846;
constexpr int kSize = 64;

struct Frame {
    ColorImage color;
    DepthImage shadow_map;
};

Frame render(const scene::Scene& s, const RenderSettings& settings, bool fast = true) {
    const std::optional<render::SceneRenderer> r = draw_frame(s, settings, fast);
    if (!r) return {};
    Frame f{r->color(), {}};
    const DepthImage& map = r->shadow_map();
    if (!map.empty()) {
        f.shadow_map = DepthImage::create(map.width(), map.height()).value();
        for (int y = 0; y < map.height(); ++y)
            for (int x = 0; x < map.width(); ++x) f.shadow_map.at(x, y) = map.at(x, y);
    }
    return f;
}

Rgba8 background() { return {to_byte(0.1), to_byte(0.1), to_byte(0.12), 255}; }

// The square [-1, 1]^2 at z = 0 with COLOR_0 alpha 0 on its left side and 1 on its right, so
// that a = (x + 1) / 2 across it.
scene::Primitive alpha_gradient_square(float z, int material) {
    scene::Primitive p = rectangle(-1, 1, -1, 1, z, material);
    p.colors = {{1, 1, 1, 0}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 0}};
    return p;
}

scene::Material with_alpha(scene::Material m, scene::AlphaMode mode, float cutoff = 0.5f) {
    m.alpha_mode = mode;
    m.alpha_cutoff = cutoff;
    return m;
}

TEST(AlphaModes, MaskDiscardsBelowTheCutoffInEveryShadingMode) {
    for (const float cutoff : {0.5f, 0.25f}) {
        const scene::Scene s =
            scene_of({alpha_gradient_square(0, 0)},
                     {with_alpha(plain({0.25f, 0.5f, 0.75f}), scene::AlphaMode::mask, cutoff)});
        for (const Shading shading :
             {Shading::unlit, Shading::lit, Shading::normal, Shading::depth})
            for (const bool fast : {true, false}) {
                const ColorImage image = render(s, front_view(shading, kSize), fast).color;
                int kept = 0, wrong = 0;
                for (int y = 0; y < kSize; ++y)
                    for (int x = 0; x < kSize; ++x) {
                        const PlanePoint p = front_view_hit(x, y, 0.0, kSize);
                        const bool inside = std::fabs(p.x) < 1.0f && std::fabs(p.y) < 1.0f;
                        const double a = (p.x + 1.0) / 2.0;
                        if (inside && std::fabs(a - cutoff) < 1e-4) continue;
                        const bool drawn = inside && a >= cutoff;
                        const Rgba8 got = image.at(x, y);
                        kept += drawn;
                        wrong += got.a != 255 || (got == background()) == drawn;
                        if (drawn && shading == Shading::unlit)
                            wrong +=
                                !(got == Rgba8{to_byte(0.25), to_byte(0.5), to_byte(0.75), 255});
                    }
                EXPECT_GT(kept, 300);
                EXPECT_EQ(wrong, 0) << "cutoff " << cutoff << ", shading "
                                    << render::shading_name(shading) << (fast ? ", fast" : "");
            }
    }
}

// Each draw's result is stored in 8 bits before the next blends over it.
double over(double src, double alpha, double stored) {
    return std::round((src * alpha + stored / 255.0 * (1.0 - alpha)) * 255.0);
}

// An opaque blue square behind two blended ones: B (green, a = 0.35) nearer than A (red,
// a = 0.4), in scene order B, A, opaque. The opaque one is drawn first; then B and A in scene
// order, A over B although A is farther, since blended fragments write no depth.
TEST(AlphaModes, BlendedDrawsComeLastInSceneOrderWithoutDepthWrites) {
    scene::Material a = with_alpha(plain({1, 0, 0}), scene::AlphaMode::blend);
    a.base_color_factor.w = 0.4f;
    scene::Material b = with_alpha(plain({0, 1, 0}), scene::AlphaMode::blend);
    b.base_color_factor.w = 0.35f;
    const scene::Scene s =
        scene_of({rectangle(-0.5f, 1, -1, 1, 0.25f, 1), rectangle(-1, 0.5f, -1, 1, 0, 0),
                  rectangle(-1, 1, -1, 1, -0.5f, 2)},
                 {a, b, plain({0, 0, 1})});
    const double blue[3] = {0, 0, 255};
    double b_over_blue[3], a_over_blue[3], a_over_b[3];
    for (int c = 0; c < 3; ++c) {
        const double green = c == 1, red = c == 0;
        b_over_blue[c] = over(green, 0.35, blue[c]);
        a_over_blue[c] = over(red, 0.4, blue[c]);
        a_over_b[c] = over(red, 0.4, b_over_blue[c]);
    }
    for (const bool fast : {true, false}) {
        const ColorImage image = render(s, front_view(Shading::unlit, kSize), fast).color;
        int checked = 0, wrong = 0;
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                const PlanePoint far = front_view_hit(x, y, -0.5, kSize),
                                 at_a = front_view_hit(x, y, 0.0, kSize),
                                 at_b = front_view_hit(x, y, 0.25, kSize);
                const auto clear_of = [](double v, double edge) {
                    return std::fabs(v - edge) > 0.05;
                };
                if (!clear_of(std::fabs(far.x), 1) || !clear_of(std::fabs(far.y), 1) ||
                    !clear_of(at_a.x, 0.5f) || !clear_of(at_b.x, -0.5f) ||
                    !clear_of(std::fabs(at_a.y), 1) || !clear_of(std::fabs(at_b.y), 1))
                    continue;
                const bool in_opaque = std::fabs(far.x) < 1 && std::fabs(far.y) < 1;
                const bool in_a = std::fabs(at_a.y) < 1 && at_a.x > -1 && at_a.x < 0.5f;
                const bool in_b = std::fabs(at_b.y) < 1 && at_b.x > -0.5f && at_b.x < 1;
                if (!in_opaque || (!in_a && !in_b)) continue;
                const double* want = in_a && in_b ? a_over_b : in_a ? a_over_blue : b_over_blue;
                const Rgba8 got = image.at(x, y);
                ++checked;
                wrong += got.r != want[0] || got.g != want[1] || got.b != want[2] || got.a != 255;
            }
        EXPECT_GT(checked, 400);
        EXPECT_EQ(wrong, 0) << (fast ? "fast" : "reference");
    }
}

// A card at z = 1 above a floor, lit along (-1, 0, -1): a card point (x, y, 1) shadows the floor
// at (x - 1, y). As MASK with a = (x + 1) / 2, only its right half (x > 0) is kept, and only it
// casts a shadow (on floor x in [-1, 0]), seen through the discarded half; as BLEND it casts none.
TEST(AlphaModes, MaskCutsOutTheShadowAndBlendCastsNone) {
    RenderSettings settings = front_view(Shading::lit, 96);
    settings.shadow_map_size = 256;
    settings.light_dir = vec3(-1.0f, 0.0f, -1.0f);
    const scene::Material floor = plain({0.5f, 0.5f, 0.5f});
    const scene::Scene masked =
        scene_of({rectangle(-2, 2, -2, 2, 0, 0), alpha_gradient_square(1, 1)},
                 {floor, with_alpha(plain({0, 0, 1}), scene::AlphaMode::mask)});
    for (const bool fast : {true, false}) {
        const ColorImage image = render(masked, settings, fast).color;
        int shadowed = 0, lit = 0, wrong = 0;
        const double n_dot_l = std::sqrt(0.5);
        for (int y = 0; y < 96; ++y)
            for (int x = 0; x < 96; ++x) {
                const PlanePoint card = front_view_hit(x, y, 1.0, 96),
                                 f = front_view_hit(x, y, 0.0, 96);
                if (std::fabs(card.y) < 1 && card.x > -0.05f && card.x < 1) continue;  // kept half
                if (std::fabs(f.y) > 0.9f) continue;
                const Rgba8 got = image.at(x, y);
                if (f.x > -0.9f && f.x < -0.1f) {
                    ++shadowed;
                    wrong += got.r != to_byte(0.5 * 0.2);
                } else if (f.x > -1.9f && f.x < -1.1f) {
                    ++lit;
                    wrong += got.r < to_byte(0.5 * (0.2 + 0.8 * n_dot_l)) - 1;
                }
            }
        EXPECT_GT(shadowed, 200);
        EXPECT_GT(lit, 200);
        EXPECT_EQ(wrong, 0) << (fast ? "fast" : "reference");
    }

    // BLEND: the shadow map holds the floor alone, as without the card.
    const scene::Scene blended =
        scene_of({rectangle(-2, 2, -2, 2, 0, 0), alpha_gradient_square(1, 1)},
                 {floor, with_alpha(plain({0, 0, 1}), scene::AlphaMode::blend)});
    const DepthImage with_card = render(blended, settings).shadow_map;
    // Without the card, but with the same bounds (so the same light camera): one degenerate
    // triangle at a card corner, which covers nothing.
    scene::Scene floor_only = blended;
    floor_only.meshes[1].primitives[0].indices = {0, 0, 0};
    const DepthImage without_card = render(floor_only, settings).shadow_map;
    ASSERT_EQ(with_card.width(), 256);
    ASSERT_EQ(without_card.width(), 256);
    int differ = 0;
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) differ += with_card.at(x, y) != without_card.at(x, y);
    EXPECT_EQ(differ, 0);
}

// A 2x1 texture, red then green, on the square with UVs 0..1, nearest filtering: an offset of
// half the width swaps the halves (wrapping by REPEAT); a quarter turn reads along v instead.
TEST(TextureTransform, OffsetAndRotationMoveTheTexels) {
    scene::SceneImage image;
    image.pixels = ColorImage::create(2, 1).value();
    image.pixels.at(0, 0) = {255, 0, 0, 255};
    image.pixels.at(1, 0) = {0, 255, 0, 255};
    RenderSettings settings = front_view(Shading::unlit, kSize);
    settings.filter = Filter::nearest;
    for (const bool rotate : {false, true}) {
        scene::Scene s = scene_of({rectangle(-1, 1, -1, 1, 0, 0)}, {plain({1, 1, 1})});
        s.images.push_back(image);
        s.materials[0].base_color_image = 0;
        s.materials[0].uv_transform = rotate
                                          ? scene::TextureTransform{{0, 0}, float(kPi / 2), {1, 1}}
                                          : scene::TextureTransform{{0.5f, 0}, 0, {1, 1}};
        const ColorImage got = render(s, settings).color;
        int checked = 0, wrong = 0;
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                const PlanePoint p = front_view_hit(x, y, 0.0, kSize);
                if (std::fabs(p.x) > 0.95f || std::fabs(p.y) > 0.95f) continue;
                // The square's u = (x + 1) / 2 and v = (1 - y) / 2 (v = 0 on its top side).
                const double u = (p.x + 1.0) / 2.0, v = (1.0 - p.y) / 2.0;
                // Offset: u' = u + 0.5. Quarter turn: u' = cos * u + sin * v = v.
                const double read_u = rotate ? v : u + 0.5;
                const double in_texture = read_u - std::floor(read_u);
                if (std::fabs(in_texture - 0.5) < 0.05 || in_texture < 0.05 || in_texture > 0.95)
                    continue;
                const Rgba8 want = in_texture < 0.5 ? Rgba8{255, 0, 0, 255} : Rgba8{0, 255, 0, 255};
                ++checked;
                wrong += !(got.at(x, y) == want);
            }
        EXPECT_GT(checked, 500);
        EXPECT_EQ(wrong, 0) << (rotate ? "rotation" : "offset");
    }
}

}  // namespace
