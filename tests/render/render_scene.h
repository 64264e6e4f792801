// Small scenes for the renderer tests, built by hand.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <utility>

#include "render/scene_renderer.h"
#include "scene/scene.h"

namespace render_test {

using namespace tessera;

// A rectangle in the plane z = `z`, x in [x0, x1], y in [y0, y1], facing +z (counter-clockwise
// seen from +z), or facing -z when `flip`.
inline scene::Primitive rectangle(float x0, float x1, float y0, float y1, float z, int material,
                                  bool flip = false) {
    scene::Primitive p;
    p.positions = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
    p.normals.assign(4, vec3(0.0f, 0.0f, flip ? -1.0f : 1.0f));
    p.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    p.indices =
        flip ? std::vector<uint32_t>{0, 2, 1, 0, 3, 2} : std::vector<uint32_t>{0, 1, 2, 0, 2, 3};
    p.material = material;
    return p;
}

inline scene::Material plain(vec3 rgb, bool double_sided = false) {
    scene::Material m;
    m.base_color_factor = vec4(rgb, 1.0f);
    m.double_sided = double_sided;
    return m;
}

// One mesh per primitive, each placed by its own instance.
inline scene::Scene scene_of(std::vector<scene::Primitive> primitives,
                             std::vector<scene::Material> materials,
                             const mat4& world = mat4::identity()) {
    scene::Scene s;
    s.materials = std::move(materials);
    for (scene::Primitive& p : primitives) {
        scene::Mesh m;
        m.primitives.push_back(std::move(p));
        s.meshes.push_back(std::move(m));
        s.instances.push_back({int(s.meshes.size()) - 1, world, ""});
    }
    return s;
}

// Looking at the origin from (0, 0, 5), the default 45 degree field of view, no shadows, on a
// size x size target.
inline render::RenderSettings front_view(render::Shading shading, int size = 64) {
    render::RenderSettings s;
    s.width = s.height = size;
    s.shading = shading;
    s.camera.eye = vec3(0.0f, 0.0f, 5.0f);
    s.camera.target = vec3(0.0f, 0.0f, 0.0f);
    s.shadow_map_size = 0;
    return s;
}

// One frame of `s` drawn by the fast pipeline (2 threads, batches of 64) or, with fast = false,
// the reference one: the renderer, which holds the picture and the shadow map; none (and a test
// failure) when making or drawing it fails.
inline std::optional<render::SceneRenderer> draw_frame(const scene::Scene& s,
                                                       const render::RenderSettings& settings,
                                                       bool fast = true) {
    Result<render::SceneRenderer> r = render::SceneRenderer::create(s, settings);
    EXPECT_TRUE(r.ok()) << r.status().message();
    if (!r.ok()) return std::nullopt;
    Result<Pipeline> pipeline = Pipeline::create({2, 64, 0});
    EXPECT_TRUE(pipeline.ok()) << pipeline.status().message();
    if (!pipeline.ok()) return std::nullopt;
    Result<render::FrameStats> stats = r->render(fast ? &pipeline.value() : nullptr);
    EXPECT_TRUE(stats.ok()) << stats.status().message();
    if (!stats.ok()) return std::nullopt;
    return std::move(r.value());
}

// The picture of draw_frame (empty when it failed).
inline ColorImage draw_picture(const scene::Scene& s, const render::RenderSettings& settings,
                               bool fast = true) {
    const std::optional<render::SceneRenderer> r = draw_frame(s, settings, fast);
    return r ? r->color() : ColorImage{};
}

// Where the eye ray of front_view through the centre of pixel (x, y) of a size x size image
// meets the plane z = `z`, in double.
struct PlanePoint {
    double x, y;
};
// The same through any point (px, py) of the image, in pixels from its top-left corner.
inline PlanePoint front_view_hit_at(double px, double py, double z, int size) {
    const double cot = 1.0 / std::tan(22.5 * 3.14159265358979323846 / 180.0), half = size / 2.0;
    const double dx = (px / half - 1.0) / cot, dy = (1.0 - py / half) / cot;
    return {(5.0 - z) * dx, (5.0 - z) * dy};
}
inline PlanePoint front_view_hit(int x, int y, double z, int size) {
    return front_view_hit_at(x + 0.5, y + 0.5, z, size);
}

inline uint8_t to_byte(double c) { return uint8_t(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); }

}  // namespace render_test
