#include "orbit_camera.h"

#include <algorithm>
#include <cmath>

namespace tessera::view {

OrbitCamera OrbitCamera::from_view(const vec3& eye, const vec3& forward, const vec3& up,
                                   float distance) {
    OrbitCamera c;
    c.up_ = normalize(up);
    // A horizontal basis: axis_a_ is where yaw 0 puts the eye, axis_b_ a quarter turn on.
    const vec3 reference =
        std::fabs(c.up_.x) < 0.9f ? vec3(1.0f, 0.0f, 0.0f) : vec3(0.0f, 1.0f, 0.0f);
    c.axis_a_ = normalize(cross(reference, c.up_));
    c.axis_b_ = cross(c.up_, c.axis_a_);
    c.distance_ = distance;
    const vec3 f = normalize(forward);
    c.target_ = eye + f * distance;
    const vec3 d = -f;  // from the target to the eye
    const float height = std::clamp(dot(d, c.up_), -1.0f, 1.0f);
    c.pitch_ = std::asin(height);
    const vec3 flat = d - c.up_ * height;
    c.yaw_ = length(flat) > 1e-6f ? std::atan2(dot(flat, c.axis_b_), dot(flat, c.axis_a_)) : 0.0f;
    return c;
}

vec3 OrbitCamera::offset_direction() const {
    const float cp = std::cos(pitch_), sp = std::sin(pitch_);
    return (axis_a_ * std::cos(yaw_) + axis_b_ * std::sin(yaw_)) * cp + up_ * sp;
}

vec3 OrbitCamera::right() const {
    const vec3 r = cross(forward(), up_);
    // Looking straight along the up axis (an unclamped initial view): the yaw's tangent.
    if (!(length(r) > 1e-6f)) return normalize(axis_b_ * std::cos(yaw_) - axis_a_ * std::sin(yaw_));
    return normalize(r);
}

void OrbitCamera::orbit(float yaw_radians, float pitch_radians) {
    constexpr float kTurn = 6.28318530717959f;
    yaw_ = std::remainder(yaw_ + yaw_radians, kTurn);
    pitch_ = std::clamp(pitch_ + pitch_radians, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::orbit_pixels(float dx, float dy) {
    // The eye moves against the drag, so the scene turns with it.
    orbit(-dx * kRadiansPerPixel, dy * kRadiansPerPixel);
}

void OrbitCamera::pan(float right_amount, float up_amount) {
    const vec3 r = right();
    const vec3 u = cross(r, forward());  // the camera's up
    target_ = target_ + r * right_amount + u * up_amount;
}

void OrbitCamera::pan_pixels(float dx, float dy, float fov_degrees, int viewport_height) {
    constexpr float kPi = 3.14159265358979f;
    const float half = std::tan(fov_degrees * kPi / 360.0f);
    const float world_per_pixel = 2.0f * distance_ * half / float(std::max(viewport_height, 1));
    // The scene follows the mouse: the camera moves the other way.
    pan(-dx * world_per_pixel, dy * world_per_pixel);
}

void OrbitCamera::zoom(float factor) {
    distance_ = std::clamp(distance_ * factor, min_distance_, max_distance_);
}

void OrbitCamera::zoom_steps(float steps) { zoom(std::pow(kZoomPerStep, steps)); }

void OrbitCamera::set_distance_limits(float min_distance, float max_distance) {
    min_distance_ = min_distance;
    max_distance_ = max_distance;
    distance_ = std::clamp(distance_, min_distance_, max_distance_);
}

render::CameraOptions OrbitCamera::camera_options(const render::CameraOptions& base) const {
    render::CameraOptions o = base;
    o.eye = eye();
    o.target = target_;
    o.up = up_;
    return o;
}

vec3 view_forward(const mat4& v) {
    // The rotation's third row is the camera's +z axis in world space.
    return normalize(-vec3(v.col[0].z, v.col[1].z, v.col[2].z));
}

}  // namespace tessera::view
