#include "render/camera.h"

#include <algorithm>
#include <cmath>

namespace tessera::render {
namespace {

constexpr float kPi = 3.14159265358979f;
float radians(float degrees) { return degrees * kPi / 180.0f; }

// The contract's default clip planes for a camera at distance dist from C.
void default_clip_planes(const SceneBounds& b, float dist, float& near_z, float& far_z) {
    near_z = std::max(dist - 2.0f * b.radius, 0.01f * b.radius);
    far_z = dist + 2.0f * b.radius;
}

Status check_clip_planes(float near_z, float far_z) {
    if (!(near_z > 0.0f) || !std::isfinite(near_z))
        return {ErrorCode::invalid_argument, "the near plane must be a positive distance"};
    if (!(far_z > near_z) || !std::isfinite(far_z))
        return {ErrorCode::invalid_argument, "the far plane must be farther than the near plane"};
    return Status::success();
}

}  // namespace

Result<ViewCamera> choose_view_camera(const scene::Scene& scene, const SceneBounds& bounds,
                                      const CameraOptions& options, int width, int height) {
    ViewCamera cam;
    cam.fov_degrees = options.fov_degrees.value_or(45.0f);
    const float aspect = float(width) / float(height);

    if (!options.eye && (options.target || options.up))
        cam.warnings.push_back("--target and --up are ignored without --eye");

    if (!options.eye && scene.camera) {
        const scene::Camera& c = *scene.camera;
        cam.eye = vec3(c.world.col[3].x, c.world.col[3].y, c.world.col[3].z);
        cam.view = inverse(c.world);
        if (!options.fov_degrees) cam.fov_degrees = c.yfov_radians * 180.0f / kPi;
        const float dist = length(cam.eye - bounds.center);
        float auto_near, auto_far;
        default_clip_planes(bounds, dist, auto_near, auto_far);
        cam.near_z = options.near_z.value_or(c.znear);
        cam.far_z = options.far_z.value_or(c.zfar.value_or(auto_far));
    } else {
        const vec3 up =
            options.eye ? options.up.value_or(vec3(0.0f, 1.0f, 0.0f)) : vec3(0.0f, 1.0f, 0.0f);
        const vec3 target = options.eye ? options.target.value_or(bounds.center) : bounds.center;
        float dist;
        if (options.eye) {
            cam.eye = *options.eye;
            dist = length(cam.eye - bounds.center);
        } else {
            dist = 1.1f * bounds.radius / std::sin(radians(cam.fov_degrees) * 0.5f);
            cam.eye = bounds.center + normalize(vec3(0.4f, 0.3f, 1.0f)) * dist;
        }
        const vec3 forward = target - cam.eye;
        if (!(length(forward) > 0.0f))
            return {ErrorCode::invalid_argument, "the camera's eye and target are the same point"};
        if (!(length(cross(forward, up)) > 1e-6f * length(forward) * length(up)))
            return {ErrorCode::invalid_argument,
                    "the camera's up direction is zero or parallel to its view direction"};
        cam.view = mat4::look_at(cam.eye, target, up);
        float auto_near, auto_far;
        default_clip_planes(bounds, dist, auto_near, auto_far);
        cam.near_z = options.near_z.value_or(auto_near);
        cam.far_z = options.far_z.value_or(auto_far);
    }
    if (!(cam.fov_degrees > 0.0f && cam.fov_degrees < 180.0f))
        return {ErrorCode::invalid_argument, "the field of view must be in (0, 180) degrees"};
    if (Status s = check_clip_planes(cam.near_z, cam.far_z); !s.ok()) return s;
    cam.projection = mat4::perspective(radians(cam.fov_degrees), aspect, cam.near_z, cam.far_z);
    return cam;
}

mat4 light_view_projection(const SceneBounds& b, const vec3& light_dir) {
    const vec3 d = normalize(light_dir);
    const vec3 up = std::fabs(d.y) > 0.99f ? vec3(1.0f, 0.0f, 0.0f) : vec3(0.0f, 1.0f, 0.0f);
    const float r = b.radius;
    return mat4::orthographic(-r, r, -r, r, r, 3.0f * r) *
           mat4::look_at(b.center - d * (2.0f * r), b.center, up);
}

}  // namespace tessera::render
