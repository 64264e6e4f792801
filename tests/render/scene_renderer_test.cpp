// Frames of small hand-built scenes, with every expected pixel computed here from the contract's
// formulas (coverage from the projection in double, colours from the shading formulas).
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

// Window x (or y) of a point at offset `v` from the axis in the plane z = 0, seen from z = 5.
double window_coordinate(double v) {
    const double cot = 1.0 / std::tan(22.5 * kPi / 180.0);
    return (v * cot / 5.0 * 0.5 + 0.5) * kSize;
}

Rgba8 background() { return {to_byte(0.1), to_byte(0.1), to_byte(0.12), 255}; }

// Covered pixels of the square [-1, 1]^2 at z = 0 and their colour; the rest is background.
int count_mismatches(const ColorImage& image, Rgba8 inside) {
    const double lo = window_coordinate(-1.0), hi = window_coordinate(1.0);
    int bad = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const bool in = x + 0.5 > lo && x + 0.5 < hi && y + 0.5 > lo && y + 0.5 < hi;
            bad += !(image.at(x, y) == (in ? inside : background()));
        }
    return bad;
}

TEST(SceneRenderer, UnlitSquareCoversItsProjection) {
    const vec3 rgb(0.25f, 0.5f, 0.75f);
    const scene::Scene s = scene_of({rectangle(-1, 1, -1, 1, 0, 0)}, {plain(rgb)});
    const ColorImage image = draw_picture(s, front_view(Shading::unlit, kSize));
    EXPECT_EQ(count_mismatches(image, {to_byte(0.25), to_byte(0.5), to_byte(0.75), 255}), 0);
    // The reference pipeline draws the same picture.
    const ColorImage reference = draw_picture(s, front_view(Shading::unlit, kSize), false);
    EXPECT_EQ(count_mismatches(reference, {to_byte(0.25), to_byte(0.5), to_byte(0.75), 255}), 0);
}

TEST(SceneRenderer, BackFacesAreCulledUnlessDoubleSidedOrCullingIsOff) {
    const Rgba8 red{255, 0, 0, 255};
    const scene::Scene back = scene_of({rectangle(-1, 1, -1, 1, 0, 0, true)}, {plain({1, 0, 0})});
    EXPECT_EQ(count_mismatches(draw_picture(back, front_view(Shading::unlit, kSize)), background()),
              0);

    RenderSettings no_cull = front_view(Shading::unlit, kSize);
    no_cull.cull_back_faces = false;
    EXPECT_EQ(count_mismatches(draw_picture(back, no_cull), red), 0);

    const scene::Scene two_sided =
        scene_of({rectangle(-1, 1, -1, 1, 0, 0, true)}, {plain({1, 0, 0}, true)});
    EXPECT_EQ(count_mismatches(draw_picture(two_sided, front_view(Shading::unlit, kSize)), red), 0);

    // A mirrored instance of a front face stays a front face (its winding is reversed).
    const scene::Scene mirrored =
        scene_of({rectangle(-1, 1, -1, 1, 0, 0)}, {plain({1, 0, 0})}, mat4::scale({-1, 1, 1}));
    EXPECT_EQ(count_mismatches(draw_picture(mirrored, front_view(Shading::unlit, kSize)), red), 0);
}

TEST(SceneRenderer, TextureVertexColourAndFactorMultiply) {
    scene::Scene s = scene_of({rectangle(-1, 1, -1, 1, 0, 0)}, {plain({0.5f, 1.0f, 1.0f})});
    s.meshes[0].primitives[0].colors.assign(4, vec4(1.0f, 0.5f, 1.0f, 1.0f));
    scene::SceneImage image;
    image.pixels = ColorImage::create(1, 1).value();
    image.pixels.at(0, 0) = {255, 255, 102, 255};  // 0.4 blue
    s.images.push_back(std::move(image));
    s.materials[0].base_color_image = 0;
    const uint8_t blue = to_byte(double(102 / 255.0f));
    EXPECT_EQ(count_mismatches(draw_picture(s, front_view(Shading::unlit, kSize)),
                               {to_byte(0.5), to_byte(0.5), blue, 255}),
              0);
}

// A renderer that takes the scene's images over draws the picture the copying one draws (the
// formula's colour above), and leaves the scene's image empty.
TEST(SceneRenderer, TakingTheImagesOverDrawsTheSamePicture) {
    scene::Scene s = scene_of({rectangle(-1, 1, -1, 1, 0, 0)}, {plain({0.5f, 1.0f, 1.0f})});
    s.meshes[0].primitives[0].colors.assign(4, vec4(1.0f, 0.5f, 1.0f, 1.0f));
    scene::SceneImage image;
    image.pixels = ColorImage::create(1, 1).value();
    image.pixels.at(0, 0) = {255, 255, 102, 255};
    s.images.push_back(std::move(image));
    s.materials[0].base_color_image = 0;
    Result<render::SceneRenderer> r =
        render::SceneRenderer::create_taking_images(s, front_view(Shading::unlit, kSize));
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_TRUE(s.images[0].pixels.empty());
    Result<Pipeline> pipeline = Pipeline::create({2, 64, 0});
    ASSERT_TRUE(pipeline.ok());
    ASSERT_TRUE(r->render(&pipeline.value()).ok());
    const uint8_t blue = to_byte(double(102 / 255.0f));
    EXPECT_EQ(count_mismatches(r->color(), {to_byte(0.5), to_byte(0.5), blue, 255}), 0);
}

TEST(SceneRenderer, NormalShadingShowsTheWorldNormal) {
    const scene::Scene s = scene_of({rectangle(-1, 1, -1, 1, 0, 0)}, {plain({1, 1, 1})});
    EXPECT_EQ(count_mismatches(draw_picture(s, front_view(Shading::normal, kSize)),
                               {to_byte(0.5), to_byte(0.5), to_byte(1.0), 255}),
              0);
}

TEST(SceneRenderer, DepthShadingShowsWindowDepth) {
    RenderSettings settings = front_view(Shading::depth, kSize);
    settings.camera.near_z = 1.0f;
    settings.camera.far_z = 10.0f;
    const scene::Scene s = scene_of({rectangle(-1, 1, -1, 1, 0, 0)}, {plain({1, 1, 1})});
    const double n = 1.0, f = 10.0, d = 5.0;
    const double z_ndc = (f + n) / (f - n) - 2.0 * f * n / ((f - n) * d);
    const uint8_t z = to_byte(z_ndc * 0.5 + 0.5);
    EXPECT_EQ(count_mismatches(draw_picture(s, settings), {z, z, z, 255}), 0);
}

// Lit, with the light straight along -z: N.L = 1 and, at the centre, N.H = 1.
TEST(SceneRenderer, LitShadingFollowsTheContractFormula) {
    RenderSettings settings = front_view(Shading::lit, kSize);
    settings.light_dir = vec3(0.0f, 0.0f, -2.0f);
    const scene::Scene s = scene_of({rectangle(-1, 1, -1, 1, 0, 0)}, {plain({0.5f, 0.25f, 0})});
    const ColorImage image = draw_picture(s, settings);
    // At the pixel whose centre is nearest the axis, P is off-axis by half a pixel.
    const int c = kSize / 2;
    const double pixel = 2.0 / (window_coordinate(1.0) - window_coordinate(-1.0));
    const double px = 0.5 * pixel, py = -0.5 * pixel;  // row c is below the axis
    const double vx = -px, vy = -py, vz = 5.0, vl = std::sqrt(vx * vx + vy * vy + vz * vz);
    const double hz = 1.0 + vz / vl, hx = vx / vl, hy = vy / vl;
    const double nh = hz / std::sqrt(hx * hx + hy * hy + hz * hz);
    const double spec = 0.25 * std::pow(nh, 32);
    const Rgba8 got = image.at(c, c);
    EXPECT_NEAR(got.r, 255.0 * (0.5 + spec), 1.0);
    EXPECT_NEAR(got.g, 255.0 * (0.25 + spec), 1.0);
    EXPECT_NEAR(got.b, 255.0 * spec, 1.0);

    // Light from behind the surface: only the ambient term.
    settings.light_dir = vec3(0.0f, 0.0f, 1.0f);
    const Rgba8 dark = draw_picture(s, settings).at(c, c);
    EXPECT_EQ(dark.r, to_byte(0.5 * 0.2));
    EXPECT_EQ(dark.g, to_byte(0.25 * 0.2));
    EXPECT_EQ(dark.b, 0);
}

// A floor at z = 0 and a small card at z = 1 between it and a slanted light: each floor pixel
// is shadowed exactly when the ray from its floor point towards the light meets the card.
TEST(SceneRenderer, ShadowMapDarkensWhatTheCardHides) {
    RenderSettings settings = front_view(Shading::lit, kSize);
    settings.width = settings.height = 96;
    settings.shadow_map_size = 512;
    settings.light_dir = vec3(-1.0f, 0.0f, -1.0f);  // travels towards -x and -z
    // Off the axis in y, so that a map read upside down would put the shadow elsewhere.
    const float card = 0.4f, card_y0 = 0.1f;
    const scene::Scene s = scene_of(
        {rectangle(-2, 2, -2, 2, 0, 0), rectangle(-card, card, card_y0, card_y0 + 2 * card, 1, 1)},
        {plain({1, 1, 1}), plain({0, 0, 1})});
    const ColorImage image = draw_picture(s, settings);
    const ColorImage reference = draw_picture(s, settings, false);

    const double cot = 1.0 / std::tan(22.5 * kPi / 180.0);
    int shadowed = 0, lit = 0, wrong = 0, differs_from_reference = 0;
    for (int y = 0; y < 96; ++y)
        for (int x = 0; x < 96; ++x) {
            differs_from_reference += !(image.at(x, y) == reference.at(x, y));
            // The eye ray through the pixel centre.
            const double ndc_x = (x + 0.5) / 48.0 - 1.0, ndc_y = 1.0 - (y + 0.5) / 48.0;
            const double dx = ndc_x / cot, dy = ndc_y / cot;  // direction (dx, dy, -1)
            // Where it meets the card plane z = 1 and the floor z = 0.
            const double card_x = 4.0 * dx, card_y = 4.0 * dy;
            const double fx = 5.0 * dx, fy = 5.0 * dy;
            const double margin = 0.04;  // a shadow-map texel is 0.015 or so; allow a few
            const auto inside = [&](double a, double b, double m) {
                return std::fabs(a) < card - m && std::fabs(b - card_y0 - card) < card - m;
            };
            if (std::fabs(fx) > 2.0 || std::fabs(fy) > 2.0) continue;
            if (inside(card_x, card_y, -margin)) continue;  // (near) the card itself
            // From the floor point towards the light (+x, +z) to z = 1: x + 1.
            const double sx = fx + 1.0, sy = fy;
            const bool in_shadow = inside(sx, sy, margin);
            const bool in_light = !inside(sx, sy, -margin);
            const Rgba8 p = image.at(x, y);
            if (in_shadow) {
                ++shadowed;
                wrong += p.r != to_byte(0.2);
            } else if (in_light) {
                ++lit;
                wrong += p.r < to_byte(0.2 + 0.8 * std::sqrt(0.5)) - 1;
            }
        }
    EXPECT_GT(shadowed, 200) << shadowed;
    EXPECT_GT(lit, 1000) << lit;
    EXPECT_EQ(wrong, 0);
    EXPECT_EQ(differs_from_reference, 0);
}

TEST(SceneRenderer, BadSettingsAreErrors) {
    const scene::Scene s = scene_of({rectangle(-1, 1, -1, 1, 0, 0)}, {plain({1, 1, 1})});
    RenderSettings settings = front_view(Shading::lit, kSize);
    settings.light_dir = vec3(0.0f, 0.0f, 0.0f);
    EXPECT_FALSE(render::SceneRenderer::create(s, settings).ok());
    settings = front_view(Shading::lit, kSize);
    settings.width = 0;
    EXPECT_FALSE(render::SceneRenderer::create(s, settings).ok());
    settings = front_view(Shading::lit, kSize);
    settings.shadow_map_size = kMaxImageSize + 1;
    EXPECT_FALSE(render::SceneRenderer::create(s, settings).ok());
}

}  // namespace
