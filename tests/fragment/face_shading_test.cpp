// make_face_shading (include/tessera/kernel/face_shading.h): each coefficient of the varyings'
// plane equations is the exact plane (from the same double-precision barycentric gradients)
// rounded once to float: within u |exact| (u = 2^-24, the float rounding) plus the double
// arithmetic's own error, 2^-50 (|c0 v0| + |c1 v1| + |c2 v2|). Float arithmetic would not stay
// within this where the sums cancel, and the fast pipeline's pictures would then differ from
// the reference's (the fill and colour tests hold them bit-identical). Triangles of every size,
// corners at unequal q, varyings of every magnitude and nearly equal ones.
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
