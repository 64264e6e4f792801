#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace tessera::render {
namespace {

constexpr float kPi = 3.14159265358979f;
float radians(float degrees) { return degrees * kPi / 180.0f; }

// Camera geometry in double, scaled before squaring: a scene or an --eye around 1e20, or a
// --light-dir of -1e30,..., has lengths whose squares overflow float (and 1e30 ones overflow
// double too without the scaling), which used to read as "zero or parallel".
struct Direction {
    double x = 0, y = 0, z = 0;
};

Direction difference(const vec3& to, const vec3& from) {
    return {double(to.x) - double(from.x), double(to.y) - double(from.y),
            double(to.z) - double(from.z)};
}

double length(const Direction& d) {
    const double m = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
    if (!(m > 0.0)) return 0.0;
    const double x = d.x / m, y = d.y / m, z = d.z / m;
    return m * std::sqrt(x * x + y * y + z * z);
}

Direction unit(const Direction& d) {
    const double l = length(d);
    if (!(l > 0.0)) return {};
    return {d.x / l, d.y / l, d.z / l};
}

Direction cross(const Direction& a, const Direction& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// The view matrix of look_at, from an eye and unit directions computed in double. The same as
// mat4::look_at where that one's float arithmetic does not overflow.
mat4 view_matrix(const vec3& eye, const Direction& forward, const Direction& up) {
    const Direction f = unit(forward);
    const Direction s = unit(cross(f, up));
    const Direction u = cross(s, f);
    const auto dot_eye = [&](const Direction& d) {
        return d.x * double(eye.x) + d.y * double(eye.y) + d.z * double(eye.z);
    };
    mat4 m = mat4::identity();
    m(0, 0) = float(s.x), m(0, 1) = float(s.y), m(0, 2) = float(s.z);
    m(1, 0) = float(u.x), m(1, 1) = float(u.y), m(1, 2) = float(u.z);
    m(2, 0) = float(-f.x), m(2, 1) = float(-f.y), m(2, 2) = float(-f.z);
    m(0, 3) = float(-dot_eye(s));
    m(1, 3) = float(-dot_eye(u));
    m(2, 3) = float(dot_eye(f));
    return m;
}

// The contract's default clip planes for a camera at distance dist from C.
// An eye so far away that the scene is thinner than float's spacing there (--eye 1e20,0,0 on a
// scene of size 1) rounds both to one number: the planes are then rounded outwards from double,
// so the depth range still holds the scene.
void default_clip_planes(const SceneBounds& b, float dist, float& near_z, float& far_z) {
    near_z = std::max(dist - 2.0f * b.radius, 0.01f * b.radius);
    far_z = dist + 2.0f * b.radius;
    if (far_z > near_z || !std::isfinite(far_z)) return;
    const double n = std::max(double(dist) - 2.0 * b.radius, 0.01 * b.radius);
    near_z = float(n);
    if (double(near_z) > n) near_z = std::nextafter(near_z, 0.0f);
    far_z = std::nextafter(std::max(near_z, float(double(dist) + 2.0 * b.radius)), INFINITY);
}

Status check_clip_planes(float near_z, float far_z) {
    if (!(near_z > 0.0f) || !std::isfinite(near_z))
        return {ErrorCode::invalid_argument, "the near plane must be a positive distance"};
    if (!(far_z > near_z) || !std::isfinite(far_z))
        return {ErrorCode::invalid_argument, "the far plane must be farther than the near plane"};
    return Status::success();
}

// mat4::perspective, with the depth terms in double where float's 2fn overflows (clip planes
// beyond about 1e19).
mat4 projection_matrix(float fovy, float aspect, float n, float f) {
    mat4 m = mat4::perspective(fovy, aspect, n, f);
    if (!std::isfinite(m(2, 3)) || !std::isfinite(m(2, 2))) {
        m(2, 2) = float((double(f) + n) / (double(n) - f));
        m(2, 3) = float(2.0 * double(f) * n / (double(n) - f));
    }
    return m;
}

Status too_large_to_frame(const SceneBounds& b) {
    char text[200];
    if (std::isfinite(b.radius)) {
        std::snprintf(text, sizeof text,
                      "the scene is too large to frame: its bounds have a radius of %.3g, and "
                      "the automatic camera would stand beyond float's range",
                      double(b.radius));
    } else {
        std::snprintf(text, sizeof text,
                      "the scene is too large to frame: its bounds have a radius beyond float's "
                      "range (%.3g)",
                      double(std::numeric_limits<float>::max()));
    }
    return {ErrorCode::out_of_range, text};
}

}  // namespace

float render_scale_for_radius(double radius) {
    constexpr double kLimit = 1099511627776.0;  // 2^40
    if (!(radius > 0.0) || !std::isfinite(radius) || (radius <= kLimit && radius >= 1.0 / kLimit))
        return 1.0f;
    // Within float's exponents: a radius among the denormals (1e-44) gets 2^127, not infinity.
    return std::ldexp(1.0f, std::clamp(-std::ilogb(radius), -126, 127));
}

mat4 camera_projection(const ViewCamera& camera, float aspect) {
    const float s = camera.render_scale;
    return projection_matrix(radians(camera.fov_degrees), aspect, camera.near_z * s,
                             camera.far_z * s);
}

Result<ViewCamera> choose_view_camera(const scene::Scene& scene, const SceneBounds& world_bounds,
                                      const CameraOptions& world_options, int width, int height) {
    // The camera is chosen in render space (SceneBounds::render_scale), where a scene of 1e30 or
    // 1e-30 has the numbers of one of size 1; a power of two changes no bit of the picture.
    if (!std::isfinite(world_bounds.radius)) return too_large_to_frame(world_bounds);
    const float scale = world_bounds.render_scale;
    SceneBounds bounds = world_bounds;
    bounds.center = world_bounds.center * scale;
    bounds.radius = world_bounds.radius * scale;
    CameraOptions options = world_options;
    if (options.eye) options.eye = *options.eye * scale;
    if (options.target) options.target = *options.target * scale;
    if (options.near_z) options.near_z = *options.near_z * scale;
    if (options.far_z) options.far_z = *options.far_z * scale;

    ViewCamera cam;
    cam.fov_degrees = options.fov_degrees.value_or(45.0f);
    const float aspect = float(width) / float(height);

    if (!options.eye && (options.target || options.up))
        cam.warnings.push_back("--target and --up are ignored without --eye");

    if (!options.eye && scene.camera) {
        const scene::Camera& c = *scene.camera;
        mat4 world = c.world;
        world.col[3] = vec4(world.col[3].x * scale, world.col[3].y * scale, world.col[3].z * scale,
                            world.col[3].w);
        cam.eye = vec3(world.col[3].x, world.col[3].y, world.col[3].z);
        cam.view = inverse(world);
        if (!options.fov_degrees) cam.fov_degrees = c.yfov_radians * 180.0f / kPi;
        const float dist = float(length(difference(cam.eye, bounds.center)));
        float auto_near, auto_far;
        default_clip_planes(bounds, dist, auto_near, auto_far);
        cam.near_z = options.near_z.value_or(c.znear * scale);
        cam.far_z = options.far_z.value_or(c.zfar ? *c.zfar * scale : auto_far);
    } else {
        const vec3 up =
            options.eye ? options.up.value_or(vec3(0.0f, 1.0f, 0.0f)) : vec3(0.0f, 1.0f, 0.0f);
        const vec3 target = options.eye ? options.target.value_or(bounds.center) : bounds.center;
        float dist;
        if (options.eye) {
            cam.eye = *options.eye;
            dist = float(length(difference(cam.eye, bounds.center)));
        } else {
            dist = 1.1f * bounds.radius / std::sin(radians(cam.fov_degrees) * 0.5f);
            cam.eye = bounds.center + normalize(vec3(0.4f, 0.3f, 1.0f)) * dist;
        }
        const Direction forward = unit(difference(target, cam.eye));
        const Direction up_d = unit(difference(up, vec3(0.0f)));
        if (!(length(forward) > 0.0))
            return {ErrorCode::invalid_argument, "the camera's eye and target are the same point"};
        if (!(length(cross(forward, up_d)) > 1e-6))
            return {ErrorCode::invalid_argument,
                    "the camera's up direction is zero or parallel to its view direction"};
        // mat4::look_at where its float arithmetic holds (every picture as before), else the
        // same matrix from double.
        const float span = length(target - cam.eye);
        cam.view = std::isfinite(span) && span > 0.0f && std::isfinite(length(up))
                       ? mat4::look_at(cam.eye, target, up)
                       : view_matrix(cam.eye, forward, up_d);
        float auto_near, auto_far;
        default_clip_planes(bounds, dist, auto_near, auto_far);
        cam.near_z = options.near_z.value_or(auto_near);
        cam.far_z = options.far_z.value_or(auto_far);
    }
    if (!(cam.fov_degrees > 0.0f && cam.fov_degrees < 180.0f))
        return {ErrorCode::invalid_argument, "the field of view must be in (0, 180) degrees"};
    if (Status s = check_clip_planes(cam.near_z, cam.far_z); !s.ok()) return s;
    cam.projection = projection_matrix(radians(cam.fov_degrees), aspect, cam.near_z, cam.far_z);

    // Back to world units; only a scene near float's limit has a camera beyond it.
    cam.render_scale = scale;
    cam.eye = cam.eye * (1.0f / scale);
    cam.near_z *= 1.0f / scale;
    cam.far_z *= 1.0f / scale;
    if (!std::isfinite(cam.eye.x) || !std::isfinite(cam.eye.y) || !std::isfinite(cam.eye.z) ||
        !std::isfinite(cam.far_z))
        return too_large_to_frame(world_bounds);
    return cam;
}

ViewCamera orbit_camera(const ViewCamera& start, const SceneBounds& bounds, float degrees) {
    ViewCamera cam = start;
    const vec3 c = bounds.center * start.render_scale;  // the view works in render space
    const float angle = radians(degrees);
    const vec3 up(0.0f, 1.0f, 0.0f);
    cam.view = start.view * mat4::translate(c) * mat4::rotate(up, -angle) * mat4::translate(-c);
    // The eye (world space) turned the other way, in double: exactly start's at 0 degrees.
    const double a = double(angle), ca = std::cos(a), sa = std::sin(a);
    const double dx = double(start.eye.x) - double(bounds.center.x);
    const double dz = double(start.eye.z) - double(bounds.center.z);
    cam.eye.x = float(double(bounds.center.x) + dx * ca + dz * sa);
    cam.eye.z = float(double(bounds.center.z) - dx * sa + dz * ca);
    cam.warnings.clear();
    return cam;
}

vec3 usable_direction(const vec3& v) {
    if (std::isfinite(length(v))) return v;
    const Direction d = unit(difference(v, vec3(0.0f)));
    return {float(d.x), float(d.y), float(d.z)};
}

mat4 light_view_projection(const SceneBounds& b, const vec3& light_dir) {
    const vec3 d = normalize(usable_direction(light_dir));
    const vec3 up = std::fabs(d.y) > 0.99f ? vec3(1.0f, 0.0f, 0.0f) : vec3(0.0f, 1.0f, 0.0f);
    const float r = b.radius * b.render_scale;  // in render space
    const vec3 c = b.center * b.render_scale;
    return mat4::orthographic(-r, r, -r, r, r, 3.0f * r) * mat4::look_at(c - d * (2.0f * r), c, up);
}

}  // namespace tessera::render
