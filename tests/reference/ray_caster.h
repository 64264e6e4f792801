// An independent ray caster in double precision: what a perspective camera sees through each
// pixel centre, built from the camera's basis rather than from the matrices under test.
#pragma once

#include <cmath>
#include <optional>

#include "tessera/math/mat4.h"

namespace tessera::test {

struct Camera {
    vec3 eye, target, up{0, 1, 0};
    float fov_degrees = 60, near_z = 0.5f, far_z = 50;
    mat4 view_projection(int w, int h) const {
        return mat4::perspective(fov_degrees * float(M_PI) / 180.0f, float(w) / float(h), near_z,
                                 far_z) *
               mat4::look_at(eye, target, up);
    }
};

struct DVec3 {
    double x, y, z;
    DVec3 operator-(const DVec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
    DVec3 operator+(const DVec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
    DVec3 operator*(double s) const { return {x * s, y * s, z * s}; }
};
inline double dot(const DVec3& a, const DVec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline DVec3 cross(const DVec3& a, const DVec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline DVec3 d3(const vec3& v) { return {v.x, v.y, v.z}; }

// The ray through a pixel centre, built from the camera's basis in double (independent of the
// matrices under test).
struct Ray {
    DVec3 origin, direction, forward;
};
inline Ray pixel_ray(const Camera& cam, int w, int h, double px, double py) {
    const DVec3 f0 = d3(cam.target) - d3(cam.eye);
    const DVec3 f = f0 * (1.0 / std::sqrt(dot(f0, f0)));
    DVec3 s = cross(f, d3(cam.up));
    s = s * (1.0 / std::sqrt(dot(s, s)));
    const DVec3 u = cross(s, f);
    const double t = std::tan(cam.fov_degrees * M_PI / 360.0), aspect = double(w) / h;
    const double nx = px / w * 2 - 1, ny = 1 - py / h * 2;
    return {d3(cam.eye), f + s * (nx * t * aspect) + u * (ny * t), f};
}

struct Hit {
    double b0, b1, b2;  // barycentrics of the hit
    double view_depth;  // distance along the view direction
};
inline std::optional<Hit> intersect(const Ray& ray, const vec3& a, const vec3& b, const vec3& c) {
    const DVec3 e1 = d3(b) - d3(a), e2 = d3(c) - d3(a);
    const DVec3 p = cross(ray.direction, e2);
    const double det = dot(e1, p);
    if (std::fabs(det) < 1e-15) return std::nullopt;
    const DVec3 t0 = ray.origin - d3(a);
    const double u = dot(t0, p) / det;
    const DVec3 q = cross(t0, e1);
    const double v = dot(ray.direction, q) / det;
    const double t = dot(e2, q) / det;
    if (t <= 0) return std::nullopt;
    return Hit{1 - u - v, u, v, t * dot(ray.direction, ray.forward)};
}

}  // namespace tessera::test
