// The viewer's camera: the eye on a sphere around a target point, kept upright about an up
// axis (no roll). Mouse drags map to orbit, pan and zoom; the result feeds the render
// contract's camera rules (render::choose_view_camera) as an explicit eye, target and up.
#pragma once

#include "render/camera.h"
#include "tessera/math/mat4.h"
#include "tessera/math/vec.h"

namespace tessera::view {

class OrbitCamera {
  public:
    static constexpr float kMaxPitch = 1.55334f;  // 89 degrees: never straight along the up axis
    static constexpr float kRadiansPerPixel = 0.008f;  // orbit speed of a mouse drag
    static constexpr float kZoomPerStep = 0.9f;        // distance factor per wheel step

    OrbitCamera() = default;

    // The orbit that passes through an existing view: the eye at `eye` looking along `forward`
    // (non-zero), the target `distance` (> 0) ahead of it, `up` (non-zero) the axis kept
    // upright. A view along the up axis is kept as is until the first orbit clamps its pitch.
    static OrbitCamera from_view(const vec3& eye, const vec3& forward, const vec3& up,
                                 float distance);

    // Turns the eye about the up axis (yaw) and towards it (pitch), around the target; the
    // pitch is clamped to +-kMaxPitch.
    void orbit(float yaw_radians, float pitch_radians);
    // A mouse drag of (dx, dy) pixels with the left button: dragging right turns the scene
    // right, dragging down tips its top towards the viewer.
    void orbit_pixels(float dx, float dy);
    // Moves target and eye together along the camera's right and up directions (world units).
    void pan(float right, float up);
    // A drag of (dx, dy) pixels with a perspective camera of vertical field of view `fov_degrees`
    // over `viewport_height` pixels: points at the target's depth follow the mouse.
    void pan_pixels(float dx, float dy, float fov_degrees, int viewport_height);
    // Multiplies the distance to the target by `factor` (> 0), kept within [min, max].
    void zoom(float factor);
    // Wheel steps: positive steps move the eye towards the target.
    void zoom_steps(float steps);
    void set_distance_limits(float min_distance, float max_distance);

    vec3 target() const { return target_; }
    vec3 eye() const { return target_ + offset_direction() * distance_; }
    vec3 up() const { return up_; }
    vec3 forward() const { return -offset_direction(); }  // unit, from the eye to the target
    vec3 right() const;                                   // unit, the camera's right
    float distance() const { return distance_; }
    float yaw() const { return yaw_; }
    float pitch() const { return pitch_; }
    mat4 view() const { return mat4::look_at(eye(), target_, up_); }

    // The camera options that make render::choose_view_camera draw from this orbit: eye,
    // target and up set, the field of view and clip planes taken from `base`.
    render::CameraOptions camera_options(const render::CameraOptions& base) const;

  private:
    vec3 offset_direction() const;  // unit, from the target to the eye

    vec3 target_{0.0f, 0.0f, 0.0f};
    vec3 up_{0.0f, 1.0f, 0.0f};
    vec3 axis_a_{0.0f, 0.0f, 1.0f}, axis_b_{1.0f, 0.0f, 0.0f};  // yaw 0 and yaw 90 degrees
    float distance_ = 1.0f, yaw_ = 0.0f, pitch_ = 0.0f;
    float min_distance_ = 1e-4f, max_distance_ = 1e8f;
};

// Where a view matrix's camera looks: the unit world-space direction of its -z axis.
vec3 view_forward(const mat4& view);

}  // namespace tessera::view
