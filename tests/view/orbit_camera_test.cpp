// The viewer's orbit camera: starting from a view reproduces it, orbiting keeps the target and
// the distance, the pitch never reaches the up axis, panning by pixels moves the target's image
// by those pixels, zooming scales the distance within its limits.
#include <gtest/gtest.h>

#include <cmath>

#include "orbit_camera.h"

namespace {

using namespace tessera;
using view::OrbitCamera;

constexpr float kPi = 3.14159265358979f;

void expect_near(const vec3& a, const vec3& b, float tolerance, const char* what) {
    EXPECT_NEAR(a.x, b.x, tolerance) << what;
    EXPECT_NEAR(a.y, b.y, tolerance) << what;
    EXPECT_NEAR(a.z, b.z, tolerance) << what;
}

// Window position (pixels, y down) of a world point.
vec2 project(const mat4& view_projection, const vec3& p, int w, int h) {
    const vec4 c = view_projection * vec4(p, 1.0f);
    return {(c.x / c.w * 0.5f + 0.5f) * float(w), (0.5f - c.y / c.w * 0.5f) * float(h)};
}

TEST(OrbitCamera, FromViewReproducesTheView) {
    const vec3 target{0.5f, -1.0f, 2.0f};
    for (const vec3& eye : {vec3(0.5f, 3.0f, 9.0f), vec3(-4.0f, 0.0f, 2.0f), vec3(7, -6, -5)}) {
        const float distance = length(target - eye);
        const OrbitCamera c =
            OrbitCamera::from_view(eye, target - eye, vec3(0.0f, 1.0f, 0.0f), distance);
        expect_near(c.eye(), eye, 1e-4f, "eye");
        expect_near(c.target(), target, 1e-5f, "target");
        EXPECT_FLOAT_EQ(c.distance(), distance);
        // The same view matrix as looking at the target directly.
        const mat4 expected = mat4::look_at(eye, target, vec3(0.0f, 1.0f, 0.0f));
        const mat4 actual = c.view();
        for (int col = 0; col < 4; ++col)
            for (int row = 0; row < 4; ++row)
                EXPECT_NEAR(actual(row, col), expected(row, col), 1e-4f) << row << "," << col;
    }
}

TEST(OrbitCamera, TheTargetIsOnTheViewAxisAtTheGivenDistance) {
    const vec3 eye{1, 2, 3}, forward{0, 0, -2};
    const OrbitCamera c = OrbitCamera::from_view(eye, forward, vec3(0, 1, 0), 4.0f);
    expect_near(c.target(), vec3(1, 2, -1), 1e-6f, "target");
    expect_near(c.forward(), vec3(0, 0, -1), 1e-6f, "forward");
    expect_near(c.right(), vec3(1, 0, 0), 1e-6f, "right");
}

TEST(OrbitCamera, OrbitKeepsTargetAndDistance) {
    OrbitCamera c = OrbitCamera::from_view({0, 1, 6}, {0, -1, -6}, {0, 1, 0}, std::sqrt(37.0f));
    const vec3 target = c.target();
    for (int i = 0; i < 50; ++i) {
        c.orbit(0.37f, (i % 7 - 3) * 0.11f);
        expect_near(c.target(), target, 1e-6f, "target");
        EXPECT_NEAR(length(c.eye() - target), c.distance(), 1e-4f);
        // The view looks at the target.
        const vec4 t = c.view() * vec4(target, 1.0f);
        EXPECT_NEAR(t.x, 0.0f, 1e-4f);
        EXPECT_NEAR(t.y, 0.0f, 1e-4f);
        EXPECT_NEAR(t.z, -c.distance(), 1e-4f);
    }
}

TEST(OrbitCamera, AFullTurnComesBack) {
    OrbitCamera c = OrbitCamera::from_view({3, 2, 4}, {-3, -2, -4}, {0, 1, 0}, std::sqrt(29.0f));
    const vec3 eye = c.eye();
    for (int i = 0; i < 8; ++i) c.orbit(2.0f * kPi / 8.0f, 0.0f);
    expect_near(c.eye(), eye, 1e-4f, "eye after a turn");
    EXPECT_NEAR(c.eye().y, eye.y, 1e-5f);  // yaw keeps the height
}

TEST(OrbitCamera, DraggingRightTurnsTheSceneRight) {
    // Seen from +z, a drag to the right moves the eye towards -x: the scene turns with the mouse.
    OrbitCamera c = OrbitCamera::from_view({0, 0, 5}, {0, 0, -1}, {0, 1, 0}, 5.0f);
    c.orbit_pixels(20.0f, 0.0f);
    EXPECT_LT(c.eye().x, 0.0f);
    // A drag down raises the eye: the scene's top tips towards the viewer.
    c = OrbitCamera::from_view({0, 0, 5}, {0, 0, -1}, {0, 1, 0}, 5.0f);
    c.orbit_pixels(0.0f, 20.0f);
    EXPECT_GT(c.eye().y, 0.0f);
}

TEST(OrbitCamera, PitchStopsShortOfTheUpAxis) {
    OrbitCamera c = OrbitCamera::from_view({0, 0, 5}, {0, 0, -1}, {0, 1, 0}, 5.0f);
    c.orbit(0.0f, 10.0f);
    EXPECT_FLOAT_EQ(c.pitch(), OrbitCamera::kMaxPitch);
    EXPECT_GT(length(cross(c.forward(), c.up())), 0.01f);
    c.orbit(0.0f, -20.0f);
    EXPECT_FLOAT_EQ(c.pitch(), -OrbitCamera::kMaxPitch);
    EXPECT_GT(length(cross(c.forward(), c.up())), 0.01f);
    // A view straight down the up axis: kept, with a usable right vector, until the first orbit.
    OrbitCamera down = OrbitCamera::from_view({0, 5, 0}, {0, -1, 0}, {0, 1, 0}, 5.0f);
    expect_near(down.eye(), vec3(0, 5, 0), 1e-5f, "eye above");
    EXPECT_NEAR(length(down.right()), 1.0f, 1e-5f);
    down.orbit(0.1f, 0.0f);
    EXPECT_LE(down.pitch(), OrbitCamera::kMaxPitch);
}

TEST(OrbitCamera, AnyUpAxis) {
    const vec3 up = normalize(vec3(1, 0, 1));  // not a coordinate axis
    OrbitCamera c = OrbitCamera::from_view({0, 5, 0}, {0, -1, 0}, up, 5.0f);
    expect_near(c.eye(), vec3(0, 5, 0), 1e-4f, "eye");
    const float height = dot(c.eye() - c.target(), up);
    c.orbit(1.0f, 0.0f);
    EXPECT_NEAR(dot(c.eye() - c.target(), up), height, 1e-4f);  // yaw turns about `up`
    EXPECT_NEAR(length(c.eye() - c.target()), 5.0f, 1e-4f);
}

TEST(OrbitCamera, PanningByPixelsMovesTheTargetsImageByThosePixels) {
    const int w = 320, h = 200;
    const float fov = 50.0f;
    const mat4 projection =
        mat4::perspective(fov * kPi / 180.0f, float(w) / float(h), 0.1f, 100.0f);
    OrbitCamera c = OrbitCamera::from_view({2, 3, 8}, {-2, -3, -8}, {0, 1, 0}, std::sqrt(77.0f));
    const vec3 target = c.target(), eye = c.eye();
    c.pan_pixels(30.0f, -12.0f, fov, h);
    const vec2 p = project(projection * c.view(), target, w, h);
    EXPECT_NEAR(p.x, w / 2.0f + 30.0f, 1e-2f);
    EXPECT_NEAR(p.y, h / 2.0f - 12.0f, 1e-2f);
    // Eye and target moved together, across the view.
    expect_near(c.eye() - eye, c.target() - target, 1e-4f, "same move");
    EXPECT_NEAR(dot(c.target() - target, c.forward()), 0.0f, 1e-4f);
    EXPECT_NEAR(c.distance(), std::sqrt(77.0f), 1e-5f);
}

TEST(OrbitCamera, ZoomScalesTheDistanceWithinItsLimits) {
    OrbitCamera c = OrbitCamera::from_view({0, 0, 10}, {0, 0, -1}, {0, 1, 0}, 10.0f);
    c.set_distance_limits(1.0f, 50.0f);
    c.zoom_steps(1.0f);
    EXPECT_FLOAT_EQ(c.distance(), 10.0f * OrbitCamera::kZoomPerStep);
    c.zoom_steps(-1.0f);
    EXPECT_NEAR(c.distance(), 10.0f, 1e-5f);
    expect_near(c.target(), vec3(0, 0, 0), 1e-6f, "target");
    c.zoom(0.001f);
    EXPECT_FLOAT_EQ(c.distance(), 1.0f);
    c.zoom(1e6f);
    EXPECT_FLOAT_EQ(c.distance(), 50.0f);
    expect_near(c.eye(), vec3(0, 0, 50), 1e-4f, "eye");
}

TEST(OrbitCamera, CameraOptionsKeepTheBaseFieldOfViewAndPlanes) {
    render::CameraOptions base;
    base.fov_degrees = 30.0f;
    base.near_z = 0.5f;
    const OrbitCamera c = OrbitCamera::from_view({1, 2, 3}, {0, 0, -1}, {0, 1, 0}, 2.0f);
    const render::CameraOptions o = c.camera_options(base);
    ASSERT_TRUE(o.eye && o.target && o.up);
    expect_near(*o.eye, vec3(1, 2, 3), 1e-5f, "eye");
    expect_near(*o.target, vec3(1, 2, 1), 1e-5f, "target");
    EXPECT_EQ(*o.fov_degrees, 30.0f);
    EXPECT_EQ(*o.near_z, 0.5f);
    EXPECT_FALSE(o.far_z);
}

TEST(OrbitCamera, ViewForwardOfALookAt) {
    const mat4 v = mat4::look_at({1, 2, 3}, {4, 6, 3}, {0, 0, 1});
    expect_near(view::view_forward(v), vec3(0.6f, 0.8f, 0.0f), 1e-6f, "forward");
}

}  // namespace
