// Depth clamp (DrawState::depth_clamp). A face that reaches past the near and far planes is
// drawn whole, covering exactly the pixels the same face covers with every depth in range, and
// each pixel's depth is the face's window-space plane, computed here from its corners, clamped
// to the depth range; without depth clamp the same face is cut at the planes. The fast pipeline
// matches the reference, also for perspective faces reaching behind the eye.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

constexpr int kW = 96, kH = 64;

// Corners with z the normalized device depth (any value).
using Corner = WindowCorner;

Mesh face(const Corner (&c)[3], uint32_t id) {
    Mesh m;
    std::mt19937 rng(id);
    auto at = [](const Corner& k) {
        return vec4(2.0f * k.x / float(kW) - 1.0f, 1.0f - 2.0f * k.y / float(kH), k.z, 1.0f);
    };
    m.add_triangle(at(c[0]), at(c[1]), at(c[2]), id, rng);
    return m;
}

// z_ndc of the plane through the corners at the centre of pixel (x, y), in double.
double plane_ndc(const Corner (&c)[3], int x, int y) {
    const PlaneSlopes g = plane_slopes(c);
    return c[0].z + g.dx * (x + 0.5 - c[0].x) + g.dy * (y + 0.5 - c[0].y);
}

// Reaches from in front of the near plane (z_ndc -3) to beyond the far one (2.5).
constexpr Corner kThroughBothPlanes[3] = {{4, 4, -3.0f}, {92, 12, 0.5f}, {16, 60, 2.5f}};

DrawState clamp_state(float min_depth, float max_depth) {
    DrawState st;
    st.cull = CullMode::none;
    st.depth_func = DepthFunc::always;
    st.depth_clamp = true;
    st.viewport.min_depth = min_depth;
    st.viewport.max_depth = max_depth;
    return st;
}

TEST(DepthClamp, DrawsTheWholeFaceWithItsDepthsClampedToTheRange) {
    Corner flat[3];
    for (int i = 0; i < 3; ++i) flat[i] = {kThroughBothPlanes[i].x, kThroughBothPlanes[i].y, 0.0f};
    const Mesh whole = face(flat, 1), through = face(kThroughBothPlanes, 1);
    // The same face with every depth in range: the coverage expected with depth clamp.
    const Frame in_range = render_reference(kW, kH, [&](auto& c) {
        SceneShader s;
        c.draw(s, whole.vertices, whole.indices, clamp_state(0.0f, 1.0f));
    });
    for (const std::pair<float, float>& range :
         {std::pair{0.0f, 1.0f}, {0.25f, 0.75f}, {0.8f, 0.2f}}) {
        const float n = range.first, f = range.second;  // lambdas cannot capture bindings
        const std::string what = "range " + std::to_string(n) + " to " + std::to_string(f);
        auto scene = [&](auto& c) {
            SceneShader s;
            c.draw(s, through.vertices, through.indices, clamp_state(n, f));
        };
        const Frame frame = render_reference(kW, kH, scene);
        ASSERT_TRUE(frame.status.ok()) << frame.status.message();
        EXPECT_EQ(frame.stats.triangles_clipped, 0u) << what;
        const double lo = std::min(n, f), hi = std::max(n, f);
        uint64_t covered = 0, clamped_low = 0, clamped_high = 0;
        for (int y = 0; y < kH; ++y) {
            for (int x = 0; x < kW; ++x) {
                const bool drawn = frame.targets.color.at(x, y).a != 0;
                ASSERT_EQ(drawn, in_range.targets.color.at(x, y).a != 0)
                    << what << " at (" << x << ", " << y << ")";
                if (!drawn) continue;
                ++covered;
                const double window =
                    n + (double(f) - n) * (plane_ndc(kThroughBothPlanes, x, y) + 1) / 2;
                const double expected = std::clamp(window, lo, hi);
                clamped_low += window < lo;
                clamped_high += window > hi;
                ASSERT_NEAR(frame.targets.depth.at(x, y), expected, 1e-6)
                    << what << " at (" << x << ", " << y << ")";
            }
        }
        EXPECT_GT(covered, 2000u) << what;
        EXPECT_GT(clamped_low, 200u) << what;
        EXPECT_GT(clamped_high, 200u) << what;
        expect_matches_reference(what, kW, kH, scene, configs_for_every_isa());
    }
}

TEST(DepthClamp, WithoutItTheFaceIsCutAtTheNearAndFarPlanes) {
    const Mesh through = face(kThroughBothPlanes, 1);
    DrawState st = clamp_state(0.0f, 1.0f);
    st.depth_clamp = false;
    auto scene = [&](auto& c) {
        SceneShader s;
        c.draw(s, through.vertices, through.indices, st);
    };
    const Frame frame = render_reference(kW, kH, scene);
    EXPECT_EQ(frame.stats.triangles_clipped, 1u);
    uint64_t covered = 0;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            if (frame.targets.color.at(x, y).a == 0) continue;
            ++covered;
            // Within half a pixel's change of depth of the planes: the cut edges are snapped.
            const double z = plane_ndc(kThroughBothPlanes, x, y);
            EXPECT_TRUE(z > -1.1 && z < 1.1) << "(" << x << ", " << y << ") at z_ndc " << z;
        }
    }
    EXPECT_GT(covered, 500u);
    expect_matches_reference("cut", kW, kH, scene, some_configs());
}

// Perspective faces around the camera, many reaching behind it or past the far plane, drawn
// with the depth test on: what the near plane no longer cuts, the x and y planes still keep in
// front of the eye (w > 0).
TEST(DepthClamp, PerspectiveFacesBehindTheEyeMatchTheReference) {
    const Camera cam{{0.0f, 0.5f, 4.0f}, {0.0f, 0.0f, -1.0f}};
    const Mesh soup = soup_perspective(7, kW, kH, 300, cam);
    for (const bool clamp : {false, true}) {
        auto scene = [&](auto& c) {
            SceneShader s;
            s.record = c.record();
            DrawState st;
            st.cull = CullMode::none;
            st.depth_clamp = clamp;
            c.draw(s, soup.vertices, soup.indices, st);
        };
        const Frame frame = render_reference(kW, kH, scene);
        ASSERT_TRUE(frame.status.ok()) << frame.status.message();
        EXPECT_GT(frame.stats.fragments_shaded, 1000u);
        expect_matches_reference(clamp ? "perspective, clamped" : "perspective", kW, kH, scene,
                                 configs_for_every_isa());
    }
}

// A corner with w near zero and z far from it: z / w passes the float range, and the depths
// stay finite and clamped rather than become NaN.
TEST(DepthClamp, DepthsFarPastTheFloatRangeStayClamped) {
    Mesh m;
    std::mt19937 rng(3);
    m.add_triangle(vec4(-0.9f, -0.9f, 0.5f, 1.0f), vec4(1e-30f, 1e-30f, 1e10f, 1e-30f),
                   vec4(0.9f, -0.8f, -0.5f, 1.0f), 1, rng);
    m.add_triangle(vec4(-0.9f, 0.9f, -1e30f, 1.0f), vec4(0.9f, 0.9f, 1e30f, 1.0f),
                   vec4(0.0f, -0.2f, 0.0f, 1.0f), 2, rng);
    auto scene = [&](auto& c) {
        SceneShader s;
        c.draw(s, m.vertices, m.indices, clamp_state(0.1f, 0.9f));
    };
    const Frame frame = render_reference(kW, kH, scene);
    ASSERT_TRUE(frame.status.ok()) << frame.status.message();
    uint64_t covered = 0;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            if (frame.targets.color.at(x, y).a == 0) continue;
            ++covered;
            const float d = frame.targets.depth.at(x, y);
            ASSERT_TRUE(d >= 0.1f && d <= 0.9f) << "(" << x << ", " << y << "): " << d;
        }
    }
    EXPECT_GT(covered, 500u);
    expect_matches_reference("huge depths", kW, kH, scene, configs_for_every_isa());
}

}  // namespace
}  // namespace tessera::test
