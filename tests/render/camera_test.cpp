// The contract's camera rules, each computed here from its formula.
#include <gtest/gtest.h>

#include <cmath>

#include "render/camera.h"

namespace {

using namespace tessera;
using render::CameraOptions;
using render::SceneBounds;

constexpr double kPi = 3.14159265358979323846;

void expect_near(const vec3& a, const vec3& b, float tolerance) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(a.z, b.z, tolerance);
}

vec3 apply(const mat4& m, const vec3& p) {
    const vec4 r = m * vec4(p, 1.0f);
    return {r.x / r.w, r.y / r.w, r.z / r.w};
}

TEST(Camera, AutomaticCameraFramesTheBounds) {
    const SceneBounds b{{1.0f, 2.0f, -3.0f}, 5.0f};
    auto cam = render::choose_view_camera({}, b, {}, 200, 100);
    ASSERT_TRUE(cam.ok()) << cam.status().message();
    const double dist = 1.1 * 5.0 / std::sin(45.0 * kPi / 180.0 / 2.0);
    const double n = std::sqrt(0.4 * 0.4 + 0.3 * 0.3 + 1.0);
    expect_near(
        cam->eye,
        vec3(float(1 + dist * 0.4 / n), float(2 + dist * 0.3 / n), float(-3 + dist * 1.0 / n)),
        1e-4f);
    EXPECT_NEAR(cam->near_z, dist - 10.0, 1e-4);
    EXPECT_NEAR(cam->far_z, dist + 10.0, 1e-4);
    EXPECT_FLOAT_EQ(cam->fov_degrees, 45.0f);
    // The centre lands in the middle of the picture, and the near/far planes map to -1 and 1.
    const vec3 c = apply(cam->projection * cam->view, b.center);
    EXPECT_NEAR(c.x, 0.0f, 1e-5f);
    EXPECT_NEAR(c.y, 0.0f, 1e-5f);
    // Aspect ratio W/H: a point at the vertical edge of the field of view at the centre's depth.
    const float half_height = float(dist * std::tan(22.5 * kPi / 180.0));
    const vec3 view_up = vec3(cam->view(1, 0), cam->view(1, 1), cam->view(1, 2));
    const vec3 view_right = vec3(cam->view(0, 0), cam->view(0, 1), cam->view(0, 2));
    EXPECT_NEAR(apply(cam->projection * cam->view, b.center + view_up * half_height).y, 1.0f,
                1e-4f);
    EXPECT_NEAR(apply(cam->projection * cam->view, b.center + view_right * half_height).x, 0.5f,
                1e-4f);
}

TEST(Camera, NearPlaneIsNeverBelowOnePercentOfTheRadius) {
    CameraOptions o;
    o.eye = vec3(0.5f, 0.0f, 0.0f);  // inside the bounds
    auto cam = render::choose_view_camera({}, {{0, 0, 0}, 2.0f}, o, 10, 10);
    ASSERT_TRUE(cam.ok());
    EXPECT_FLOAT_EQ(cam->near_z, 0.02f);
    EXPECT_FLOAT_EQ(cam->far_z, 4.5f);
}

TEST(Camera, ExplicitEyeLooksAtTheCentreUnlessATargetIsGiven) {
    const SceneBounds b{{0.0f, 1.0f, 0.0f}, 1.0f};
    CameraOptions o;
    o.eye = vec3(0.0f, 1.0f, 10.0f);
    auto cam = render::choose_view_camera({}, b, o, 64, 64);
    ASSERT_TRUE(cam.ok());
    EXPECT_NEAR(cam->near_z, 8.0f, 1e-5f);
    EXPECT_NEAR(cam->far_z, 12.0f, 1e-5f);
    const vec3 c = apply(cam->projection * cam->view, b.center);
    EXPECT_NEAR(c.x, 0.0f, 1e-6f);
    EXPECT_NEAR(c.y, 0.0f, 1e-6f);

    o.target = vec3(1.0f, 1.0f, 0.0f);
    o.up = vec3(0.0f, 0.0f, -1.0f);  // still not parallel to the view direction
    o.near_z = 0.5f;
    o.far_z = 50.0f;
    o.fov_degrees = 60.0f;
    cam = render::choose_view_camera({}, b, o, 64, 64);
    ASSERT_TRUE(cam.ok());
    EXPECT_NEAR(apply(cam->projection * cam->view, *o.target).x, 0.0f, 1e-6f);
    EXPECT_FLOAT_EQ(cam->near_z, 0.5f);
    EXPECT_FLOAT_EQ(cam->far_z, 50.0f);
    EXPECT_FLOAT_EQ(cam->fov_degrees, 60.0f);
    EXPECT_TRUE(cam->warnings.empty());
}

TEST(Camera, TargetAndUpWithoutEyeAreIgnoredWithAWarning) {
    CameraOptions o;
    o.target = vec3(100.0f, 0.0f, 0.0f);
    auto with = render::choose_view_camera({}, {}, o, 32, 32);
    auto without = render::choose_view_camera({}, {}, {}, 32, 32);
    ASSERT_TRUE(with.ok() && without.ok());
    EXPECT_EQ(with->warnings.size(), 1u);
    expect_near(with->eye, without->eye, 0.0f);
}

TEST(Camera, GltfCameraIsUsedWithItsOwnPlanesAndTheImageAspect) {
    scene::Scene s;
    scene::Camera c;
    // Placed at (0, 0, 7), turned 90 degrees about y: it looks down world -X.
    c.world = mat4::translate({0.0f, 0.0f, 7.0f}) * mat4::rotate({0, 1, 0}, float(kPi / 2));
    c.yfov_radians = float(30.0 * kPi / 180.0);
    c.znear = 0.25f;
    s.camera = c;
    const SceneBounds b{{0.0f, 0.0f, 0.0f}, 2.0f};
    auto cam = render::choose_view_camera(s, b, {}, 300, 100);
    ASSERT_TRUE(cam.ok());
    expect_near(cam->eye, vec3(0.0f, 0.0f, 7.0f), 1e-6f);
    EXPECT_NEAR(cam->fov_degrees, 30.0f, 1e-4f);
    EXPECT_FLOAT_EQ(cam->near_z, 0.25f);
    EXPECT_NEAR(cam->far_z, 7.0f + 4.0f, 1e-5f);  // no zfar: dist + 2R, dist = |eye - C|
    // A point straight ahead (world -X of the eye) is in the middle of the picture.
    const vec3 ahead = apply(cam->projection * cam->view, vec3(-3.0f, 0.0f, 7.0f));
    EXPECT_NEAR(ahead.x, 0.0f, 1e-5f);
    EXPECT_NEAR(ahead.y, 0.0f, 1e-5f);

    s.camera->zfar = 20.0f;
    CameraOptions o;
    o.far_z = 30.0f;
    o.fov_degrees = 50.0f;
    cam = render::choose_view_camera(s, b, o, 300, 100);
    ASSERT_TRUE(cam.ok());
    EXPECT_FLOAT_EQ(cam->far_z, 30.0f);
    EXPECT_FLOAT_EQ(cam->fov_degrees, 50.0f);
    EXPECT_FLOAT_EQ(cam->near_z, 0.25f);

    o = {};
    o.eye = vec3(0.0f, 0.0f, 9.0f);  // an explicit eye overrides the glTF camera
    cam = render::choose_view_camera(s, b, o, 300, 100);
    ASSERT_TRUE(cam.ok());
    expect_near(cam->eye, vec3(0.0f, 0.0f, 9.0f), 0.0f);
    EXPECT_NEAR(cam->far_z, 13.0f, 1e-5f);
}

TEST(Camera, ImpossibleCamerasAreErrors) {
    CameraOptions o;
    o.eye = vec3(0.0f, 0.0f, 0.0f);  // on the centre, which is the default target
    EXPECT_FALSE(render::choose_view_camera({}, {}, o, 8, 8).ok());
    o.eye = vec3(0.0f, 5.0f, 0.0f);  // looking straight down with up = +y
    EXPECT_FALSE(render::choose_view_camera({}, {}, o, 8, 8).ok());
    o.eye = vec3(0.0f, 0.0f, 5.0f);
    o.near_z = 4.0f;
    o.far_z = 3.0f;
    EXPECT_FALSE(render::choose_view_camera({}, {}, o, 8, 8).ok());
}

TEST(Camera, LightCameraFollowsTheContract) {
    const SceneBounds b{{1.0f, 0.0f, 0.0f}, 3.0f};
    const vec3 d = normalize(vec3(-0.4f, -1.0f, -0.3f));
    const mat4 m = render::light_view_projection(b, vec3(-0.4f, -1.0f, -0.3f));
    // The centre is in the middle of the map at depth 2R of the range [R, 3R]: NDC z = 0.
    expect_near(apply(m, b.center), vec3(0.0f, 0.0f, 0.0f), 1e-5f);
    // Along the light: nearer the light is smaller depth.
    EXPECT_NEAR(apply(m, b.center - d * 3.0f).z, -1.0f, 1e-5f);
    EXPECT_NEAR(apply(m, b.center + d * 3.0f).z, 1.0f, 1e-5f);
    // World up projects to light-space +y (the map's top row).
    EXPECT_GT(apply(m, b.center + vec3(0.0f, 1.0f, 0.0f)).y, 0.0f);
    // Straight down: up becomes +x.
    const mat4 down = render::light_view_projection(b, vec3(0.0f, -1.0f, 0.0f));
    EXPECT_NEAR(apply(down, b.center + vec3(3.0f, 0.0f, 0.0f)).y, 1.0f, 1e-5f);
}

}  // namespace

namespace {

// Where a world point lands in normalized device coordinates.
vec3 ndc(const render::ViewCamera& cam, const vec3& p) {
    return apply(cam.projection * cam.view, p);
}

// A scene around 5e18 (its squared lengths overflow float): the automatic camera frames it as it
// frames the same scene at scale 1, instead of failing as "up direction is zero or parallel".
TEST(Camera, HugeScenesAreFramedAsSmallOnesAre) {
    const SceneBounds small{{1.0f, 2.0f, -3.0f}, 5.0f};
    const float k = 1e19f;  // distances around 1e20: squares and 2 * near * far overflow float
    const SceneBounds huge{small.center * k, small.radius * k};
    auto a = render::choose_view_camera({}, small, {}, 200, 100);
    auto b = render::choose_view_camera({}, huge, {}, 200, 100);
    ASSERT_TRUE(a.ok()) << a.status().message();
    ASSERT_TRUE(b.ok()) << b.status().message();
    for (const vec3& offset : {vec3(0.0f), vec3(3.0f, 0.0f, 0.0f), vec3(0.0f, -4.0f, 1.0f)}) {
        const vec3 pa = ndc(*a, small.center + offset), pb = ndc(*b, huge.center + offset * k);
        expect_near(pa, pb, 1e-4f);
    }
}

// An explicit eye far out: the direction checks are made in double, so an eye of 1e20 is
// judged by its direction, not by a squared length that overflowed.
TEST(Camera, FarEyeIsJudgedByDirection) {
    CameraOptions o;
    o.eye = vec3(1e20f, 1e20f, 0.0f);
    o.target = vec3(0.0f);
    o.up = vec3(0.0f, 0.0f, 1.0f);
    o.near_z = 1e19f;
    o.far_z = 1e21f;
    auto cam = render::choose_view_camera({}, {{0, 0, 0}, 1e19f}, o, 10, 10);
    ASSERT_TRUE(cam.ok()) << cam.status().message();
    const vec3 c = ndc(*cam, vec3(0.0f));
    EXPECT_NEAR(c.x, 0.0f, 1e-5f);
    EXPECT_NEAR(c.y, 0.0f, 1e-5f);
    // Truly parallel is still refused.
    o.up = vec3(1.0f, 1.0f, 0.0f);
    auto parallel = render::choose_view_camera({}, {{0, 0, 0}, 1e19f}, o, 10, 10);
    ASSERT_FALSE(parallel.ok());
    EXPECT_NE(parallel.status().message().find("parallel"), std::string::npos);
}

// A light direction whose length overflows float lights the scene as its unit vector does.
TEST(Camera, HugeLightDirectionIsItsDirection) {
    const vec3 d = render::usable_direction(vec3(-1e30f, -1e30f, 0.0f));
    expect_near(d, vec3(-0.70710678f, -0.70710678f, 0.0f), 1e-6f);
    const vec3 same = render::usable_direction(vec3(-0.4f, -1.0f, -0.3f));
    EXPECT_EQ(same.x, -0.4f);  // a direction float can normalise is kept as it is
    EXPECT_EQ(same.y, -1.0f);
    const SceneBounds b{{0, 0, 0}, 2.0f};
    const mat4 huge = render::light_view_projection(b, vec3(-1e30f, -1e30f, 0.0f));
    const mat4 unit = render::light_view_projection(b, vec3(-1.0f, -1.0f, 0.0f));
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(huge(r, c), unit(r, c), 1e-5f) << r << "," << c;
}

// A turntable view: the start camera turned about the vertical axis through the centre. Its
// eye is the start's eye turned (counter-clockwise seen from above: +x towards -z), the view
// maps that eye to the origin and the centre to where the start view maps it, and 0 degrees
// gives the start camera's matrices bit for bit.
TEST(Camera, OrbitTurnsTheCameraAboutTheVerticalAxisThroughTheCentre) {
    const SceneBounds b{{1.0f, 2.0f, -3.0f}, 5.0f};
    auto start = render::choose_view_camera({}, b, {}, 200, 100);
    ASSERT_TRUE(start.ok()) << start.status().message();
    const render::ViewCamera same = render::orbit_camera(*start, b, 0.0f);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            EXPECT_EQ(same.view(r, c), start->view(r, c)) << r << "," << c;
            EXPECT_EQ(same.projection(r, c), start->projection(r, c)) << r << "," << c;
        }
    EXPECT_EQ(same.eye.x, start->eye.x);
    EXPECT_EQ(same.eye.z, start->eye.z);
    for (float degrees : {90.0f, 180.0f, 30.0f, -45.0f, 350.0f}) {
        const render::ViewCamera cam = render::orbit_camera(*start, b, degrees);
        const double a = degrees * kPi / 180.0;
        const double dx = start->eye.x - b.center.x, dz = start->eye.z - b.center.z;
        expect_near(cam.eye,
                    vec3(float(b.center.x + dx * std::cos(a) + dz * std::sin(a)), start->eye.y,
                         float(b.center.z - dx * std::sin(a) + dz * std::cos(a))),
                    1e-4f);
        expect_near(apply(cam.view, cam.eye), vec3(0.0f), 1e-4f);
        expect_near(apply(cam.view, b.center), apply(start->view, b.center), 1e-4f);
        // The up axis stays up: a point above the centre is as far above it in both views.
        expect_near(apply(cam.view, b.center + vec3(0.0f, 3.0f, 0.0f)),
                    apply(start->view, b.center + vec3(0.0f, 3.0f, 0.0f)), 1e-4f);
        EXPECT_TRUE(cam.warnings.empty());
    }
}

}  // namespace
