#include "demo_frame.h"

#include <algorithm>
#include <cmath>

#include "tessera/reference.h"

namespace tessera::demo {

Result<DemoFrame> DemoFrame::create(const Scene& scene, const FrameSettings& settings) {
    DemoFrame f;
    f.scene_ = &scene;
    f.settings_ = settings;
    auto color = ColorImage::create(settings.width, settings.height);
    if (!color.ok()) return color.status();
    auto depth = DepthImage::create(settings.width, settings.height);
    if (!depth.ok()) return depth.status();
    f.color_ = std::move(color.value());
    f.depth_ = std::move(depth.value());
    if (settings.shadow_map_size > 0) {
        auto shadow = DepthImage::create(settings.shadow_map_size, settings.shadow_map_size);
        if (!shadow.ok()) return shadow.status();
        f.shadow_ = std::move(shadow.value());
    }

    const vec3 centre = (scene.bounds_min + scene.bounds_max) * 0.5f;
    const float radius = length(scene.bounds_max - scene.bounds_min) * 0.5f;
    const float fov = 45.0f * 3.14159265358979f / 180.0f;
    const float dist = length(scene.eye - centre);
    const float near_z = std::max(dist - 2 * radius, 0.01f * radius), far_z = dist + 2 * radius;
    const vec3 light_dir{-0.4f, -1.0f, -0.3f};
    const vec3 d = normalize(light_dir);
    const vec3 light_up = std::fabs(d.y) > 0.99f ? vec3(1, 0, 0) : vec3(0, 1, 0);
    const mat4 light_vp = mat4::orthographic(-radius, radius, -radius, radius, radius, 3 * radius) *
                          mat4::look_at(centre - d * (2 * radius), centre, light_up);

    f.lit_.view_projection =
        mat4::perspective(fov, float(settings.width) / float(settings.height), near_z, far_z) *
        mat4::look_at(scene.eye, scene.target, vec3(0, 1, 0));
    f.lit_.light_view_projection = light_vp;
    f.lit_.eye = scene.eye;
    f.lit_.light_dir = light_dir;
    f.shadow_shader_.light_view_projection = light_vp;
    return f;
}

template <class S>
Status DemoFrame::draw(Pipeline* pipeline, const S& shader, const Mesh& m, const DrawState& state,
                       const Framebuffer& target) {
    const std::span<const MeshVertex> vertices(m.vertices);
    const std::span<const uint32_t> indices(m.indices);
    auto r = pipeline ? pipeline->draw(shader, vertices, indices, state, target)
                      : reference::draw(shader, vertices, indices, state, target);
    return r.status();
}

Status DemoFrame::render(Pipeline* pipeline) {
    // The shadow map may have moved with this object since create().
    lit_.shadow_map = shadow_.empty() ? TextureView{} : shadow_.as_texture();
    if (!shadow_.empty()) {
        shadow_.clear(1.0f);
        DrawState state;
        state.cull = CullMode::none;
        for (const Mesh& m : scene_->meshes) {
            if (Status s = draw(pipeline, shadow_shader_, m, state, Framebuffer{nullptr, &shadow_});
                !s.ok())
                return s;
        }
    }
    color_.clear(vec4(0.1f, 0.1f, 0.12f, 1.0f));
    depth_.clear(1.0f);
    for (const Mesh& m : scene_->meshes) {
        lit_.base_texture = m.texture ? m.texture->view() : TextureView{};
        if (Status s = draw(pipeline, lit_, m, DrawState{}, Framebuffer{&color_, &depth_}); !s.ok())
            return s;
    }
    return Status::success();
}

}  // namespace tessera::demo
