// Scenes of extreme but finite size (1e30, 1e-30, a world matrix scaled by 2^100): the renderer
// draws the picture their numbers describe. A scene scaled by a power of two is the same scene
// in float arithmetic, so its picture must be the unit scene's bit for bit; 1e30, which is not a
// power of two, rounds the positions and may move a few edge pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "render/draw_batches.h"
#include "render/scene_renderer.h"
#include "render_scene.h"

namespace {

using namespace render_test;
using render::RenderSettings;
using render::Shading;

// A lit card casting a shadow onto a floor, with smooth normals, plus a triangle without normals
// (flat normals): every kind of vector the shaders normalise, scaled by `scale` through the
// instances' world matrix or, with `in_positions`, in the positions themselves.
scene::Scene card_and_floor(float scale, bool in_positions) {
    std::vector<scene::Primitive> parts = {rectangle(-1, 1, -1, 1, 0, 0),
                                           rectangle(-0.4f, 0.4f, -0.4f, 0.4f, 0.6f, 1)};
    scene::Primitive flat;
    flat.positions = {{0.5f, 0.5f, 0.9f}, {0.9f, 0.6f, 0.7f}, {0.6f, 0.9f, 0.8f}};
    flat.indices = {0, 1, 2};
    flat.material = 2;
    parts.push_back(flat);
    mat4 world = mat4::identity();
    if (in_positions) {
        for (scene::Primitive& p : parts)
            for (vec3& v : p.positions) v = v * scale;
    } else {
        world = mat4::scale(vec3(scale));
    }
    return scene_of(
        parts, {plain({0.8f, 0.8f, 0.8f}), plain({0.9f, 0.3f, 0.2f}), plain({0.2f, 0.5f, 0.9f})},
        world);
}

RenderSettings settings(Shading shading) {
    RenderSettings s;
    s.width = 96;
    s.height = 72;
    s.shading = shading;
    s.shadow_map_size = shading == Shading::lit ? 256 : 0;
    s.light_dir = vec3(-0.3f, -0.4f, -1.0f);
    return s;
}

int differences(const ColorImage& a, const ColorImage& b) {
    if (a.width() != b.width() || a.height() != b.height()) return -1;
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) n += !(a.at(x, y) == b.at(x, y));
    return n;
}

// The picture has the scene in it: a tenth of its pixels are not background, so a frame that
// is all background cannot pass.
void expect_drawn(const ColorImage& image) {
    int not_background = 0;
    const Rgba8 bg{to_byte(0.1), to_byte(0.1), to_byte(0.12), 255};
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) not_background += !(image.at(x, y) == bg);
    EXPECT_GT(not_background, image.width() * image.height() / 10);
}

TEST(ExtremeScale, PowerOfTwoScalesDrawTheUnitScenesPicture) {
    for (Shading shading : {Shading::lit, Shading::normal, Shading::depth}) {
        const ColorImage unit = draw_picture(card_and_floor(1.0f, false), settings(shading));
        expect_drawn(unit);
        for (float scale : {0x1p-100f, 0x1p-45f, 0x1p45f, 0x1p100f})
            for (bool in_positions : {false, true}) {
                SCOPED_TRACE(testing::Message()
                             << "scale " << scale
                             << (in_positions ? " in positions" : " in the world matrix")
                             << ", shading " << int(shading));
                EXPECT_EQ(
                    differences(
                        draw_picture(card_and_floor(scale, in_positions), settings(shading)), unit),
                    0);
            }
    }
}

TEST(ExtremeScale, ScenesOf1e30And1eMinus30DrawThePictureThatExists) {
    const ColorImage unit = draw_picture(card_and_floor(1.0f, false), settings(Shading::lit));
    for (float scale : {1e30f, 1e-30f, 1e36f})
        for (bool in_positions : {false, true}) {
            SCOPED_TRACE(testing::Message()
                         << "scale " << scale
                         << (in_positions ? " in positions" : " in the world matrix"));
            const int d = differences(
                draw_picture(card_and_floor(scale, in_positions), settings(Shading::lit)), unit);
            EXPECT_GE(d, 0);
            EXPECT_LE(d, 96 * 72 / 100) << "more than 1% of the pixels differ";
        }
}

// Positions among float's denormals (1e-42, a few bits of precision left): the render scale stays
// a finite power of two and the scene is drawn (coarsely: the positions themselves are rounded).
TEST(ExtremeScale, ADenormalSceneIsDrawn) {
    const scene::Scene s = card_and_floor(1e-42f, true);
    EXPECT_EQ(render::render_scale_for_radius(1e-44), 0x1p127f);
    const render::FlatScene flat = render::flatten_scene(s);
    EXPECT_TRUE(std::isfinite(flat.bounds.render_scale));
    expect_drawn(draw_picture(s, settings(Shading::unlit)));
}

// Explicit camera options are world units: scaled with the scene, the picture stays.
TEST(ExtremeScale, ExplicitCameraOptionsScaleWithTheScene) {
    RenderSettings s = settings(Shading::lit);
    s.camera.eye = vec3(0.5f, 1.0f, 4.0f);
    s.camera.target = vec3(0.0f, 0.0f, 0.2f);
    s.camera.near_z = 1.0f;
    s.camera.far_z = 8.0f;
    const ColorImage unit = draw_picture(card_and_floor(1.0f, false), s);
    expect_drawn(unit);
    constexpr float k = 0x1p100f;
    s.camera.eye = *s.camera.eye * k;
    s.camera.target = *s.camera.target * k;
    s.camera.near_z = *s.camera.near_z * k;
    s.camera.far_z = *s.camera.far_z * k;
    EXPECT_EQ(differences(draw_picture(card_and_floor(k, true), s), unit), 0);
}

// A resize keeps the render-space projection.
TEST(ExtremeScale, ResizeKeepsTheScale) {
    auto r = render::SceneRenderer::create(card_and_floor(0x1p100f, true), settings(Shading::lit));
    ASSERT_TRUE(r.ok()) << r.status().message();
    ASSERT_TRUE(r->resize(64, 40).ok());
    auto pipeline = Pipeline::create({2, 64, 0});
    ASSERT_TRUE(pipeline.ok());
    ASSERT_TRUE(r->render(&pipeline.value()).ok());
    RenderSettings small = settings(Shading::lit);
    small.width = 64;
    small.height = 40;
    const ColorImage unit = draw_picture(card_and_floor(1.0f, false), small);
    expect_drawn(unit);
    EXPECT_EQ(differences(r->color(), unit), 0);
}

// Beyond about 1e37 the automatic camera itself cannot be a float: a clear error, not a wrong one.
TEST(ExtremeScale, ASceneTooLargeToFrameSaysSo) {
    auto r = render::SceneRenderer::create(card_and_floor(3e38f, true), settings(Shading::lit));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::out_of_range);
    EXPECT_NE(r.status().message().find("too large to frame"), std::string::npos)
        << r.status().message();
}

// Flattening keeps normals inside the range the shaders can square.
TEST(ExtremeScale, NormalsOfScaledWorldMatricesStayUsable) {
    for (float scale : {1e30f, 1e-30f, 1e-12f}) {
        SCOPED_TRACE(scale);
        const render::FlatScene flat = render::flatten_scene(card_and_floor(scale, false));
        for (const render::DrawBatch& b : flat.batches)
            for (const render::RenderVertex& v : b.vertices) {
                const double m =
                    std::max({std::fabs(v.normal.x), std::fabs(v.normal.y), std::fabs(v.normal.z)});
                EXPECT_GE(m, 0x1p-60);
                EXPECT_LE(m, 0x1p60);
                EXPECT_GT(v.normal.z, 0.0f);  // every part faces +z
            }
    }
}

// Mirrored and scaled: the normal matrix keeps the inverse-transpose's sign, not the cofactors'.
TEST(ExtremeScale, MirroredScaledNormalsPointTheRightWay) {
    const scene::Scene s = scene_of({rectangle(-1, 1, -1, 1, 0, 0)}, {plain({1, 1, 1})},
                                    mat4::scale(vec3(1e30f, 1e30f, -1e30f)));
    const render::FlatScene flat = render::flatten_scene(s);
    ASSERT_EQ(flat.batches.size(), 1u);
    for (const render::RenderVertex& v : flat.batches[0].vertices) EXPECT_LT(v.normal.z, 0.0f);
}

}  // namespace
