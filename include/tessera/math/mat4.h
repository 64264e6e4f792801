// 4x4 matrices, column-major and column-vector (OpenGL's conventions): m.col[c][r], and
// `M * v` transforms v. Builders match gluLookAt, gluPerspective and glOrtho exactly, so that a
// scene set up here and in OpenGL gives the same clip-space positions.
#pragma once

#include "tessera/math/vec.h"

namespace tessera {

struct mat4 {
    vec4 col[4];

    static mat4 identity();
    static mat4 translate(const vec3& t);
    static mat4 scale(const vec3& s);
    // Rotation by `radians` about `axis` (need not be unit length), right-handed.
    static mat4 rotate(const vec3& axis, float radians);
    // gluLookAt: camera at eye looking at target, view space looks down -Z.
    static mat4 look_at(const vec3& eye, const vec3& target, const vec3& up);
    // gluPerspective: vertical field of view in radians; clip z in [-w, w].
    static mat4 perspective(float fovy_radians, float aspect, float near_z, float far_z);
    // glOrtho.
    static mat4 orthographic(float left, float right, float bottom, float top, float near_z,
                             float far_z);

    float& operator()(int row, int column) { return col[column][row]; }
    float operator()(int row, int column) const { return col[column][row]; }
};

mat4 operator*(const mat4& a, const mat4& b);
mat4 transpose(const mat4& m);
// The inverse; a singular matrix (|det| below 1e-30 or not finite) gives all-NaN.
mat4 inverse(const mat4& m);
float determinant(const mat4& m);

// Transforms a vector of any lane type: each matrix entry is broadcast to the lanes.
// Always inlined (see dot in vec.h).
template <class T>
[[gnu::always_inline]] inline Vec4<T> operator*(const mat4& m, const Vec4<T>& v) {
    Vec4<T> r;
    for (int i = 0; i < 4; ++i) {
        r[i] = T(m.col[0][i]) * v.x + T(m.col[1][i]) * v.y + T(m.col[2][i]) * v.z +
               T(m.col[3][i]) * v.w;
    }
    return r;
}

// The point p (w = 1) transformed and the direction d (w = 0) transformed.
template <class T>
inline Vec3<T> transform_point(const mat4& m, const Vec3<T>& p) {
    return (m * Vec4<T>(p, T(1.0f))).xyz();
}
template <class T>
inline Vec3<T> transform_direction(const mat4& m, const Vec3<T>& d) {
    return (m * Vec4<T>(d, T(0.0f))).xyz();
}

}  // namespace tessera
