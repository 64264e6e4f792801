// Vectors and matrices: the builders against their OpenGL definitions, the inverse against the
// identity, and the same expressions on lanes against the scalar result.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tessera/math/mat4.h"

namespace tessera {
namespace {

void expect_mat_near(const mat4& a, const mat4& b, float tol) {
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(a(r, c), b(r, c), tol) << r << "," << c;
}

TEST(Mat4, PerspectiveIsGluPerspective) {
    const float fovy = 0.9f, aspect = 1.6f, n = 0.3f, f = 70.0f;
    const mat4 m = mat4::perspective(fovy, aspect, n, f);
    const double cot = 1.0 / std::tan(fovy / 2.0);
    EXPECT_NEAR(m(0, 0), cot / aspect, 1e-6);
    EXPECT_NEAR(m(1, 1), cot, 1e-6);
    EXPECT_NEAR(m(2, 2), (f + n) / (n - f), 1e-6);
    EXPECT_NEAR(m(2, 3), 2.0 * f * n / (n - f), 1e-6);
    EXPECT_EQ(m(3, 2), -1.0f);
    EXPECT_EQ(m(3, 3), 0.0f);
    // A point on the near plane maps to z_ndc = -1, on the far plane to +1.
    for (float z : {-n, -f}) {
        const vec4 c = m * vec4(0.1f, 0.2f, z, 1.0f);
        EXPECT_NEAR(c.z / c.w, z == -n ? -1.0f : 1.0f, 1e-5);
    }
}

TEST(Mat4, OrthographicMapsTheBoxToTheCube) {
    const mat4 m = mat4::orthographic(-2, 6, -1, 3, 1, 9);
    const vec4 lo = m * vec4(-2, -1, -1, 1), hi = m * vec4(6, 3, -9, 1);
    EXPECT_NEAR(lo.x, -1, 1e-6);
    EXPECT_NEAR(lo.y, -1, 1e-6);
    EXPECT_NEAR(lo.z, -1, 1e-6);
    EXPECT_NEAR(hi.x, 1, 1e-6);
    EXPECT_NEAR(hi.y, 1, 1e-6);
    EXPECT_NEAR(hi.z, 1, 1e-6);
    EXPECT_EQ(lo.w, 1.0f);
}

TEST(Mat4, LookAtPutsTheEyeAtTheOriginLookingDownMinusZ) {
    const vec3 eye{3, 4, 5}, target{-1, 0.5f, 2}, up{0, 1, 0};
    const mat4 v = mat4::look_at(eye, target, up);
    const vec3 e = transform_point(v, eye);
    EXPECT_NEAR(length(e), 0.0f, 1e-5);
    const vec3 t = transform_point(v, target);
    EXPECT_NEAR(t.x, 0.0f, 1e-5);
    EXPECT_NEAR(t.y, 0.0f, 1e-5);
    EXPECT_NEAR(t.z, -length(target - eye), 1e-5);
    // Up stays up: a point above the eye has positive view-space y.
    EXPECT_GT(transform_point(v, eye + up).y, 0.0f);
    // The rotation part is orthonormal.
    mat4 rotation = v;
    rotation.col[3] = vec4(0, 0, 0, 1);
    const mat4 r = rotation * transpose(rotation);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(r(i, j), i == j ? 1.0f : 0.0f, 1e-5);
}

TEST(Mat4, RotateTurnsCounterClockwiseAboutTheAxis) {
    const vec3 x = transform_direction(mat4::rotate({0, 0, 2}, float(M_PI / 2)), vec3(1, 0, 0));
    EXPECT_NEAR(x.x, 0.0f, 1e-6);
    EXPECT_NEAR(x.y, 1.0f, 1e-6);
    EXPECT_NEAR(x.z, 0.0f, 1e-6);
}

TEST(Mat4, InverseTimesMatrixIsTheIdentity) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> d(-3, 3);
    for (int trial = 0; trial < 200; ++trial) {
        mat4 m;
        for (auto& c : m.col) c = vec4(d(rng), d(rng), d(rng), d(rng));
        if (std::fabs(determinant(m)) < 0.1f) continue;
        expect_mat_near(inverse(m) * m, mat4::identity(), 2e-4f);
        expect_mat_near(m * inverse(m), mat4::identity(), 2e-4f);
    }
    const mat4 vp =
        mat4::perspective(1, 1.5f, 0.1f, 100) * mat4::look_at({1, 2, 3}, {0, 0, 0}, {0, 1, 0});
    expect_mat_near(inverse(vp) * vp, mat4::identity(), 1e-4f);
}

TEST(Mat4, InverseOfASingularMatrixIsNaN) {
    mat4 m = mat4::identity();
    m.col[2] = m.col[1];
    EXPECT_TRUE(std::isnan(inverse(m)(0, 0)));
    EXPECT_EQ(determinant(m), 0.0f);
}

TEST(Mat4, TransposeSwapsRowsAndColumns) {
    mat4 m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = float(r * 4 + c);
    const mat4 t = transpose(m);
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) EXPECT_EQ(t(r, c), m(c, r));
    EXPECT_EQ(determinant(mat4::scale({2, 3, 4})), 24.0f);
}

TEST(Vec, ScalarOperations) {
    const vec3 a{1, 2, 3}, b{-2, 0.5f, 4};
    EXPECT_EQ(dot(a, b), 1 * -2 + 2 * 0.5f + 3 * 4);
    const vec3 c = cross(a, b);
    EXPECT_NEAR(dot(c, a), 0.0f, 1e-5);
    EXPECT_NEAR(dot(c, b), 0.0f, 1e-5);
    EXPECT_NEAR(length(normalize(b)), 1.0f, 1e-6);
    EXPECT_EQ((a + b).y, 2.5f);
    EXPECT_EQ((a * 2.0f).z, 6.0f);
    EXPECT_EQ(min(a, b).x, -2.0f);
    EXPECT_EQ(max(a, b).z, 4.0f);
    EXPECT_EQ(saturate(vec2(-1, 2)).x, 0.0f);
    const vec3 r = reflect(vec3(1, -1, 0), vec3(0, 1, 0));
    EXPECT_EQ(r.y, 1.0f);
}

// The same shading expression on lanes and on floats must agree lane by lane, bit for bit.
template <int N>
void check_lanes_match_scalar() {
    using F = Float<N>;
    std::mt19937 rng(N);
    std::uniform_real_distribution<float> d(-4, 4);
    const mat4 m =
        mat4::perspective(1.1f, 1.3f, 0.2f, 40) * mat4::look_at({1, 2, 5}, {0, 0, 0}, {0, 1, 0});
    float px[N], py[N], pz[N];
    for (int i = 0; i < N; ++i) px[i] = d(rng), py[i] = d(rng), pz[i] = d(rng);
    const Vec3<F> p{F::load(px), F::load(py), F::load(pz)};
    const Vec3<F> n = normalize(cross(p, Vec3<F>(F(0.3f), F(1.0f), F(-0.2f))));
    const F shade = max(dot(n, splat<F>(normalize(vec3(1, 2, 3)))), F(0.0f)) * F(0.8f) + F(0.2f);
    const Vec4<F> clip = m * Vec4<F>(p, F(1.0f));
    for (int i = 0; i < N; ++i) {
        const vec3 ps{px[i], py[i], pz[i]};
        const vec3 ns = normalize(cross(ps, vec3(0.3f, 1.0f, -0.2f)));
        const float s = max(dot(ns, normalize(vec3(1, 2, 3))), 0.0f) * 0.8f + 0.2f;
        const vec4 cs = m * vec4(ps, 1.0f);
        EXPECT_EQ(n.x.lane(i), ns.x);
        EXPECT_EQ(n.z.lane(i), ns.z);
        EXPECT_EQ(shade.lane(i), s);
        EXPECT_EQ(clip.x.lane(i), cs.x);
        EXPECT_EQ(clip.w.lane(i), cs.w);
    }
}

// Inside a template the branch for a width the build lacks is never instantiated.
template <int N>
void check_width_if_available() {
    if constexpr (simd::kWidthAvailable<N>) check_lanes_match_scalar<N>();
}

TEST(Vec, LanesMatchScalarAtEveryWidth) {
    check_width_if_available<1>();
    check_width_if_available<4>();
    check_width_if_available<8>();
    check_width_if_available<16>();
}

}  // namespace
}  // namespace tessera
