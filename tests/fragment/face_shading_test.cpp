// make_face_shading (include/tessera/kernel/face_shading.h): each coefficient of the varyings'
// plane equations is the exact plane (from the same double-precision barycentric gradients)
// rounded once to float: within u |exact| (u = 2^-24, the float rounding) plus the double
// arithmetic's own error, 2^-50 (|c0 v0| + |c1 v1| + |c2 v2|). Float arithmetic would not stay
// within this where the sums cancel, and the fast pipeline's pictures would then differ from
// the reference's (the fill and colour tests hold them bit-identical). Triangles of every size,
// corners at unequal q, varyings of every magnitude and nearly equal ones. Every field is also
// held bit for bit to the scalar expressions the lanes compute.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "geometry/triangle_setup.h"
#include "tessera/kernel/face_shading.h"

namespace tessera::detail {
namespace {

constexpr long double kU = 1.0L / 16777216.0L;                    // 2^-24
constexpr long double kDoubleError = 1.0L / 1125899906842624.0L;  // 2^-50

// make_face_shading computes in double lanes; each lane must be the plain scalar expression,
// term by term in the same order (so that every ISA's kernels and the reference agree bit for
// bit): the planes as sums ((0 + c0 v0) + c1 v1) + c2 v2, the varyings' from the barycentric
// planes scaled by each corner's q.
template <int K>
void expect_scalar_planes(const TriangleSetup& t, const float* const (&varyings)[3],
                          const FaceShading<K>& f, const double (&l)[3], const double (&dl_dx)[3],
                          const double (&dl_dy)[3]) {
    auto sum = [](const double(&c)[3], const double(&v)[3]) {
        double s = 0;
        for (int i = 0; i < 3; ++i) s += c[i] * v[i];
        return s;
    };
    const double z[3] = {t.v[0].z, t.v[1].z, t.v[2].z}, q[3] = {t.v[0].q, t.v[1].q, t.v[2].q};
    EXPECT_EQ(f.x0, float(t.min_x) + 0.5f);
    EXPECT_EQ(f.y0, float(t.min_y) + 0.5f);
    EXPECT_EQ(f.z_ref, sum(l, z));
    EXPECT_EQ(f.z_ref_dx, sum(dl_dx, z));
    EXPECT_EQ(f.z_ref_dy, sum(dl_dy, z));
    EXPECT_EQ(f.z_dx, float(sum(dl_dx, z)));
    EXPECT_EQ(f.z_dy, float(sum(dl_dy, z)));
    EXPECT_EQ(f.steep_depth, (std::fabs(f.z_ref_dx) + std::fabs(f.z_ref_dy)) * 7.0 > 2.0);
    EXPECT_EQ(f.q0, float(sum(l, q)));
    EXPECT_EQ(f.gradients.dq_dx, float(sum(dl_dx, q)));
    EXPECT_EQ(f.gradients.dq_dy, float(sum(dl_dy, q)));
    EXPECT_EQ(f.front_facing, t.front_facing);
    double lq[3], lq_dx[3], lq_dy[3];
    for (int i = 0; i < 3; ++i)
        lq[i] = l[i] * q[i], lq_dx[i] = dl_dx[i] * q[i], lq_dy[i] = dl_dy[i] * q[i];
    for (int j = 0; j < K; ++j) {
        const double v[3] = {varyings[0][j], varyings[1][j], varyings[2][j]};
        // Bit for bit: EXPECT_EQ on floats compares them exactly.
        EXPECT_EQ(f.p0[j], float(lq[0] * v[0] + lq[1] * v[1] + lq[2] * v[2])) << j;
        EXPECT_EQ(f.gradients.dx[j], float(lq_dx[0] * v[0] + lq_dx[1] * v[1] + lq_dx[2] * v[2]))
            << j;
        EXPECT_EQ(f.gradients.dy[j], float(lq_dy[0] * v[0] + lq_dy[1] * v[1] + lq_dy[2] * v[2]))
            << j;
    }
}

template <int K>
void expect_planes_within_bound(uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const int width = 640, height = 480;
    int checked = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const int32_t spread = int32_t(1) << (2 + rng() % 16);  // 4 units to 512 pixels
        const int32_t cx = int32_t(rng() % uint32_t(width * 256));
        const int32_t cy = int32_t(rng() % uint32_t(height * 256));
        WindowVertex w[3];
        for (WindowVertex& v : w) {
            v.x = cx + int32_t(rng() % uint32_t(2 * spread + 1)) - spread;
            v.y = cy + int32_t(rng() % uint32_t(2 * spread + 1)) - spread;
            v.z = unit(rng);
            v.q = std::exp2(float(int(rng() % 16)) - 8.0f) * (0.5f + unit(rng));
        }
        TriangleSetup t;
        if (setup_triangle(w[0], w[1], w[2], CullMode::none, width, height, t) != SetupResult::ok)
            continue;
        std::vector<float> values[3];
        const float base = std::exp2(float(int(rng() % 40)) - 20.0f) * (unit(rng) - 0.5f);
        for (auto& v : values) {
            for (int j = 0; j < K; ++j) {
                // Half the varyings nearly equal at the three corners, half unrelated.
                const float spread_v = j % 2 ? std::fabs(base) * 1e-4f : std::fabs(base) + 1.0f;
                v.push_back(base + spread_v * (unit(rng) - 0.5f));
            }
        }
        const float* const varyings[3] = {values[t.order[0]].data(), values[t.order[1]].data(),
                                          values[t.order[2]].data()};
        const FaceShading<K> f = make_face_shading<K>(t, varyings, t.min_x, t.min_y);

        // The exact planes from the same double barycentrics make_face_shading starts from.
        const double inv_area = 1.0 / double(t.area);
        double l[3], dl_dx[3], dl_dy[3];
        for (int i = 0; i < 3; ++i) {
            dl_dx[i] = double(t.edge[i].a) * kSubPixelScale * inv_area;
            dl_dy[i] = double(t.edge[i].b) * kSubPixelScale * inv_area;
            l[i] = double(t.edge[i].at(int64_t(t.min_x) * kSubPixelScale + kPixelCentre,
                                       int64_t(t.min_y) * kSubPixelScale + kPixelCentre)) *
                   inv_area;
        }
        auto expect_near = [&](const double(&coefficient)[3], int j, float got, const char* what) {
            long double exact = 0, magnitude = 0;
            for (int i = 0; i < 3; ++i) {
                const long double c = (long double)(coefficient[i]) * t.v[i].q;
                exact += c * varyings[i][j];
                magnitude += std::fabs(c * varyings[i][j]);
            }
            const long double bound = kU * std::fabs(exact) + kDoubleError * magnitude + 1e-37L;
            EXPECT_LE(std::fabs((long double)(got)-exact), bound)
                << what << "[" << j << "] of trial " << trial << ": got " << got << ", exact "
                << double(exact) << ", " << K << " varyings";
        };
        for (int j = 0; j < K; ++j) {
            expect_near(l, j, f.p0[j], "p0");
            expect_near(dl_dx, j, f.gradients.dx[j], "dx");
            expect_near(dl_dy, j, f.gradients.dy[j], "dy");
        }
        expect_scalar_planes(t, varyings, f, l, dl_dx, dl_dy);
        ++checked;
    }
    EXPECT_GT(checked, 1000);
}

TEST(FaceShading, VaryingPlanesAreTheExactPlanesRoundedOnce) {
    expect_planes_within_bound<1>(1);
    expect_planes_within_bound<6>(2);
    expect_planes_within_bound<11>(3);
    expect_planes_within_bound<19>(4);
    expect_planes_within_bound<32>(5);
}

}  // namespace
}  // namespace tessera::detail
