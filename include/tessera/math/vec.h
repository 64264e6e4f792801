// Vectors over a scalar type T that is either `float` (one value: vertex stage, setup) or a lane
// type `simd::Float<N>` (N fragments at once: fragment stage). The same expression, e.g.
// `normalize(n) * 0.5f + 0.5f`, compiles to scalar code for float and to SIMD code for lanes.
#pragma once

#include <cmath>

#include "tessera/simd/lanes.h"

namespace tessera {

using simd::Float;
using simd::Int;
using simd::Mask;

// Scalar twins of the lane functions, so that generic code can call min/max/sqrt/select on T
// whether T is float or a lane type (the lane versions are found by argument-dependent lookup).
inline float min(float a, float b) { return a < b ? a : b; }
inline float max(float a, float b) { return a > b ? a : b; }
inline float abs(float a) { return std::fabs(a); }
inline float sqrt(float a) { return std::sqrt(a); }
inline float floor(float a) { return std::floor(a); }
inline float ceil(float a) { return std::ceil(a); }
inline float select(bool m, float a, float b) { return m ? a : b; }

template <class T>
inline T clamp(T x, T lo, T hi) {
    return min(max(x, lo), hi);
}
template <class T>
inline T saturate(T x) {
    return min(max(x, T(0.0f)), T(1.0f));
}
template <class T>
inline T lerp(T a, T b, T t) {
    return a + (b - a) * t;
}

template <class T>
struct Vec2 {
    using scalar = T;
    static constexpr int size = 2;
    T x, y;
    Vec2() = default;
    constexpr Vec2(T x_, T y_) : x(x_), y(y_) {}
    explicit constexpr Vec2(T s) : x(s), y(s) {}
    T& operator[](int i) { return (&x)[i]; }
    const T& operator[](int i) const { return (&x)[i]; }
};

template <class T>
struct Vec3 {
    using scalar = T;
    static constexpr int size = 3;
    T x, y, z;
    Vec3() = default;
    constexpr Vec3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
    explicit constexpr Vec3(T s) : x(s), y(s), z(s) {}
    T& operator[](int i) { return (&x)[i]; }
    const T& operator[](int i) const { return (&x)[i]; }
    Vec2<T> xy() const { return {x, y}; }
};

template <class T>
struct Vec4 {
    using scalar = T;
    static constexpr int size = 4;
    T x, y, z, w;
    Vec4() = default;
    constexpr Vec4(T x_, T y_, T z_, T w_) : x(x_), y(y_), z(z_), w(w_) {}
    constexpr Vec4(const Vec3<T>& v, T w_) : x(v.x), y(v.y), z(v.z), w(w_) {}
    explicit constexpr Vec4(T s) : x(s), y(s), z(s), w(s) {}
    T& operator[](int i) { return (&x)[i]; }
    const T& operator[](int i) const { return (&x)[i]; }
    Vec2<T> xy() const { return {x, y}; }
    Vec3<T> xyz() const { return {x, y, z}; }
};

using vec2 = Vec2<float>;
using vec3 = Vec3<float>;
using vec4 = Vec4<float>;

template <class V>
concept Vector = requires {
    typename V::scalar;
    V::size;
};

// Applies f component by component; the fixed-size loop unrolls completely.
template <Vector V, class F>
inline V map(const V& a, const V& b, F f) {
    V r;
    for (int i = 0; i < V::size; ++i) r[i] = f(a[i], b[i]);
    return r;
}
template <Vector V, class F>
inline V map(const V& a, F f) {
    V r;
    for (int i = 0; i < V::size; ++i) r[i] = f(a[i]);
    return r;
}

template <Vector V>
inline V operator+(const V& a, const V& b) {
    return map(a, b, [](auto p, auto q) { return p + q; });
}
template <Vector V>
inline V operator-(const V& a, const V& b) {
    return map(a, b, [](auto p, auto q) { return p - q; });
}
template <Vector V>
inline V operator*(const V& a, const V& b) {
    return map(a, b, [](auto p, auto q) { return p * q; });
}
template <Vector V>
inline V operator/(const V& a, const V& b) {
    return map(a, b, [](auto p, auto q) { return p / q; });
}
template <Vector V>
inline V operator-(const V& a) {
    return map(a, [](auto p) { return -p; });
}
template <Vector V>
inline V operator+(const V& a, typename V::scalar s) {
    return a + V(s);
}
template <Vector V>
inline V operator-(const V& a, typename V::scalar s) {
    return a - V(s);
}
template <Vector V>
inline V operator*(const V& a, typename V::scalar s) {
    return a * V(s);
}
template <Vector V>
inline V operator*(typename V::scalar s, const V& a) {
    return V(s) * a;
}
template <Vector V>
inline V operator/(const V& a, typename V::scalar s) {
    return a / V(s);
}
template <Vector V>
inline V& operator+=(V& a, const V& b) {
    return a = a + b;
}
template <Vector V>
inline V& operator-=(V& a, const V& b) {
    return a = a - b;
}
template <Vector V>
inline V& operator*=(V& a, const V& b) {
    return a = a * b;
}
template <Vector V>
inline V& operator*=(V& a, typename V::scalar s) {
    return a = a * s;
}

template <Vector V>
inline V min(const V& a, const V& b) {
    return map(a, b, [](auto p, auto q) { return min(p, q); });
}
template <Vector V>
inline V max(const V& a, const V& b) {
    return map(a, b, [](auto p, auto q) { return max(p, q); });
}
template <Vector V>
inline V abs(const V& a) {
    return map(a, [](auto p) { return abs(p); });
}
template <Vector V>
inline V floor(const V& a) {
    return map(a, [](auto p) { return floor(p); });
}
template <Vector V>
inline V lerp(const V& a, const V& b, typename V::scalar t) {
    return a + (b - a) * t;
}
template <Vector V, class M>
inline V select(const M& m, const V& a, const V& b) {
    return map(a, b, [&](auto p, auto q) { return select(m, p, q); });
}

// dot, length, normalize and the matrix product below are always inlined: on lanes they are a
// few instructions, and an out-of-line call per pixel group (where GCC's unit-growth limits put
// them in a unit of many kernels) costs more than the arithmetic.
template <Vector V>
[[gnu::always_inline]] inline typename V::scalar dot(const V& a, const V& b) {
    typename V::scalar r = a[0] * b[0];
    for (int i = 1; i < V::size; ++i) r = r + a[i] * b[i];
    return r;
}
template <Vector V>
[[gnu::always_inline]] inline typename V::scalar length(const V& a) {
    return sqrt(dot(a, a));
}
// Scales by the reciprocal of the length: one division, not one per component (the result is
// within an ulp of dividing each). A zero vector gives NaN components, as in GLSL.
template <Vector V>
[[gnu::always_inline]] inline V normalize(const V& a) {
    using T = typename V::scalar;
    return a * (T(1.0f) / length(a));
}
template <class T>
inline Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// The reflection of incident direction i about unit normal n.
template <class T>
inline Vec3<T> reflect(const Vec3<T>& i, const Vec3<T>& n) {
    return i - n * (T(2.0f) * dot(n, i));
}

// Broadcasts a scalar vector into every lane.
template <class F>
inline Vec2<F> splat(const vec2& v) {
    return {F(v.x), F(v.y)};
}
template <class F>
inline Vec3<F> splat(const vec3& v) {
    return {F(v.x), F(v.y), F(v.z)};
}
template <class F>
inline Vec4<F> splat(const vec4& v) {
    return {F(v.x), F(v.y), F(v.z), F(v.w)};
}

}  // namespace tessera
