#include "tessera/math/mat4.h"

#include <cmath>
#include <limits>

namespace tessera {

mat4 mat4::identity() {
    mat4 m{};
    for (int i = 0; i < 4; ++i) m.col[i][i] = 1.0f;
    return m;
}

mat4 mat4::translate(const vec3& t) {
    mat4 m = identity();
    m.col[3] = vec4(t, 1.0f);
    return m;
}

mat4 mat4::scale(const vec3& s) {
    mat4 m{};
    m.col[0].x = s.x;
    m.col[1].y = s.y;
    m.col[2].z = s.z;
    m.col[3].w = 1.0f;
    return m;
}

mat4 mat4::rotate(const vec3& axis, float radians) {
    const vec3 a = normalize(axis);
    const float c = std::cos(radians), s = std::sin(radians), t = 1.0f - c;
    mat4 m = identity();
    m(0, 0) = t * a.x * a.x + c;
    m(0, 1) = t * a.x * a.y - s * a.z;
    m(0, 2) = t * a.x * a.z + s * a.y;
    m(1, 0) = t * a.x * a.y + s * a.z;
    m(1, 1) = t * a.y * a.y + c;
    m(1, 2) = t * a.y * a.z - s * a.x;
    m(2, 0) = t * a.x * a.z - s * a.y;
    m(2, 1) = t * a.y * a.z + s * a.x;
    m(2, 2) = t * a.z * a.z + c;
    return m;
}

mat4 mat4::look_at(const vec3& eye, const vec3& target, const vec3& up) {
    const vec3 f = normalize(target - eye);
    const vec3 s = normalize(cross(f, up));
    const vec3 u = cross(s, f);
    mat4 m = identity();
    m(0, 0) = s.x, m(0, 1) = s.y, m(0, 2) = s.z;
    m(1, 0) = u.x, m(1, 1) = u.y, m(1, 2) = u.z;
    m(2, 0) = -f.x, m(2, 1) = -f.y, m(2, 2) = -f.z;
    m(0, 3) = -dot(s, eye);
    m(1, 3) = -dot(u, eye);
    m(2, 3) = dot(f, eye);
    return m;
}

mat4 mat4::perspective(float fovy, float aspect, float n, float f) {
    const float cot = 1.0f / std::tan(fovy * 0.5f);
    mat4 m{};
    m(0, 0) = cot / aspect;
    m(1, 1) = cot;
    m(2, 2) = (f + n) / (n - f);
    m(2, 3) = 2.0f * f * n / (n - f);
    m(3, 2) = -1.0f;
    return m;
}

mat4 mat4::orthographic(float l, float r, float b, float t, float n, float f) {
    mat4 m = identity();
    m(0, 0) = 2.0f / (r - l);
    m(1, 1) = 2.0f / (t - b);
    m(2, 2) = -2.0f / (f - n);
    m(0, 3) = -(r + l) / (r - l);
    m(1, 3) = -(t + b) / (t - b);
    m(2, 3) = -(f + n) / (f - n);
    return m;
}

mat4 operator*(const mat4& a, const mat4& b) {
    mat4 r;
    for (int c = 0; c < 4; ++c) r.col[c] = a * b.col[c];
    return r;
}

mat4 transpose(const mat4& m) {
    mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r(i, j) = m(j, i);
    return r;
}

namespace {

// Cofactor expansion in double: exact enough for any matrix a scene uses, and simple to check.
void cofactors(const mat4& m, double out[4][4], double& det) {
    double a[4][4];
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) a[r][c] = m(r, c);
    auto minor3 = [&](int skip_r, int skip_c) {
        double s[3][3];
        for (int r = 0, i = 0; r < 4; ++r) {
            if (r == skip_r) continue;
            for (int c = 0, j = 0; c < 4; ++c) {
                if (c == skip_c) continue;
                s[i][j++] = a[r][c];
            }
            ++i;
        }
        return s[0][0] * (s[1][1] * s[2][2] - s[1][2] * s[2][1]) -
               s[0][1] * (s[1][0] * s[2][2] - s[1][2] * s[2][0]) +
               s[0][2] * (s[1][0] * s[2][1] - s[1][1] * s[2][0]);
    };
    det = 0.0;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            out[r][c] = ((r + c) % 2 ? -1.0 : 1.0) * minor3(r, c);
        }
    for (int c = 0; c < 4; ++c) det += a[0][c] * out[0][c];
}

}  // namespace

float determinant(const mat4& m) {
    double cof[4][4], det;
    cofactors(m, cof, det);
    return float(det);
}

mat4 inverse(const mat4& m) {
    double cof[4][4], det;
    cofactors(m, cof, det);
    mat4 r;
    if (!std::isfinite(det) || std::fabs(det) < 1e-30) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        for (auto& c : r.col) c = vec4(nan);
        return r;
    }
    // inverse = adjugate / det, adjugate = transpose of the cofactor matrix.
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r(i, j) = float(cof[j][i] / det);
    return r;
}

}  // namespace tessera
