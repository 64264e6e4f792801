// SceneRenderer's changes between frames (set_camera, set_shading, set_shadow_map_size,
// resize), as an interactive viewer makes them: each must give exactly the frame that a
// renderer created with the changed settings gives.
#include <gtest/gtest.h>

#include "render/scene_renderer.h"
#include "render_scene.h"

namespace {

using namespace render_test;
using render::RenderSettings;
using render::Shading;

// A floor and a card above it under a slanted light: shading, shadows and the camera all show.
scene::Scene card_scene() {
    return scene_of({rectangle(-2, 2, -2, 2, 0, 0), rectangle(-0.4f, 0.4f, 0.1f, 0.9f, 1, 1)},
                    {plain({1, 1, 1}), plain({0.2f, 0.4f, 1})});
}

RenderSettings base_settings() {
    RenderSettings s;
    s.width = 80;
    s.height = 60;
    s.shadow_map_size = 256;
    s.light_dir = vec3(-1.0f, -0.2f, -1.0f);
    return s;
}

render::SceneRenderer make(const scene::Scene& s, const RenderSettings& settings) {
    Result<render::SceneRenderer> r = render::SceneRenderer::create(s, settings);
    EXPECT_TRUE(r.ok()) << r.status().message();
    return std::move(r.value());
}

ColorImage frame(render::SceneRenderer& r) {
    Result<Pipeline> pipeline = Pipeline::create({2, 32, 0});
    EXPECT_TRUE(pipeline.ok());
    Result<render::FrameStats> stats = r.render(&pipeline.value());
    EXPECT_TRUE(stats.ok()) << stats.status().message();
    return r.color();
}

int differences(const ColorImage& a, const ColorImage& b) {
    if (a.width() != b.width() || a.height() != b.height()) return -1;
    int n = 0;
    for (size_t i = 0; i < a.pixels().size(); ++i) n += !(a.pixels()[i] == b.pixels()[i]);
    return n;
}

TEST(SceneRendererChanges, SetShadingGivesTheFrameOfThatShading) {
    const scene::Scene s = card_scene();
    render::SceneRenderer changed = make(s, base_settings());
    (void)frame(changed);
    // Through every mode and back to lit, which needs its shadow map again.
    for (Shading mode : {Shading::normal, Shading::unlit, Shading::depth, Shading::lit}) {
        SCOPED_TRACE(int(mode));
        ASSERT_TRUE(changed.set_shading(mode).ok());
        RenderSettings settings = base_settings();
        settings.shading = mode;
        render::SceneRenderer fresh = make(s, settings);
        EXPECT_EQ(changed.settings().shading, mode);
        EXPECT_EQ(changed.shadow_map().empty(), fresh.shadow_map().empty());
        EXPECT_EQ(differences(frame(changed), frame(fresh)), 0);
    }
}

TEST(SceneRendererChanges, ShadowsOffAndOnAgain) {
    const scene::Scene s = card_scene();
    render::SceneRenderer changed = make(s, base_settings());
    const ColorImage shadowed = frame(changed);
    ASSERT_TRUE(changed.set_shadow_map_size(0).ok());
    EXPECT_TRUE(changed.shadow_map().empty());
    RenderSettings settings = base_settings();
    settings.shadow_map_size = 0;
    render::SceneRenderer unshadowed = make(s, settings);
    const ColorImage off = frame(changed);
    EXPECT_EQ(differences(off, frame(unshadowed)), 0);
    EXPECT_GT(differences(off, shadowed), 0);  // the card's shadow is gone

    ASSERT_TRUE(changed.set_shadow_map_size(256).ok());
    EXPECT_EQ(changed.shadow_map().width(), 256);
    EXPECT_EQ(differences(frame(changed), shadowed), 0);

    // Out of range: an error, and nothing changes.
    EXPECT_EQ(changed.set_shadow_map_size(-1).code(), ErrorCode::invalid_argument);
    EXPECT_EQ(changed.set_shadow_map_size(kMaxImageSize + 1).code(), ErrorCode::invalid_argument);
    EXPECT_EQ(changed.settings().shadow_map_size, 256);
    EXPECT_EQ(differences(frame(changed), shadowed), 0);
}

TEST(SceneRendererChanges, ResizeGivesTheFrameOfThatSize) {
    const scene::Scene s = card_scene();
    for (bool explicit_eye : {false, true}) {
        SCOPED_TRACE(explicit_eye);
        RenderSettings settings = base_settings();
        if (explicit_eye) settings.camera.eye = vec3(1.0f, -2.0f, 5.0f);
        render::SceneRenderer changed = make(s, settings);
        (void)frame(changed);
        for (auto [w, h] : {std::pair{123, 45}, std::pair{40, 90}, std::pair{1, 1}}) {
            ASSERT_TRUE(changed.resize(w, h).ok());
            settings.width = w;
            settings.height = h;
            render::SceneRenderer fresh = make(s, settings);
            EXPECT_EQ(changed.settings().width, w);
            EXPECT_EQ(changed.color().height(), h);
            EXPECT_EQ(differences(frame(changed), frame(fresh)), 0) << w << "x" << h;
        }
        EXPECT_EQ(changed.resize(0, 10).code(), ErrorCode::invalid_argument);
        EXPECT_EQ(changed.resize(10, kMaxImageSize + 1).code(), ErrorCode::invalid_argument);
        EXPECT_EQ(changed.color().width(), 1);
    }
}

TEST(SceneRendererChanges, SetCameraDrawsFromThatCamera) {
    const scene::Scene s = card_scene();
    RenderSettings other = base_settings();
    other.camera.eye = vec3(-3.0f, 1.0f, 4.0f);
    other.camera.target = vec3(0.5f, 0.0f, 0.0f);
    other.camera.fov_degrees = 60.0f;
    render::SceneRenderer there = make(s, other);
    render::SceneRenderer changed = make(s, base_settings());
    const ColorImage before = frame(changed);
    changed.set_camera(there.camera());
    EXPECT_EQ(changed.camera().eye.x, -3.0f);
    EXPECT_EQ(changed.camera().fov_degrees, 60.0f);
    const ColorImage after = frame(changed);
    EXPECT_EQ(differences(after, frame(there)), 0);
    EXPECT_GT(differences(after, before), 0);
    // A resize keeps the camera set, with the new aspect ratio.
    ASSERT_TRUE(changed.resize(100, 50).ok());
    other.width = 100;
    other.height = 50;
    render::SceneRenderer wide = make(s, other);
    EXPECT_EQ(differences(frame(changed), frame(wide)), 0);
}

}  // namespace
