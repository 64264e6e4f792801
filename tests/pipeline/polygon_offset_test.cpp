// Polygon offset (DrawState::polygon_offset). The expected offset is computed here from the
// face's corners in window space (its plane's slopes and the largest corner depth), as
// glPolygonOffset defines it; a decal drawn on its own surface with a negative offset shows
// everywhere, without one it fails the depth test; the fast pipeline matches the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

constexpr int kW = 96, kH = 64;

// Clip-space position (w = 1) of window position (x, y) at window depth z.
vec4 at(float x, float y, float z) {
    return {2.0f * x / float(kW) - 1.0f, 1.0f - 2.0f * y / float(kH), 2.0f * z - 1.0f, 1.0f};
}

using Corner = WindowCorner;  // z: window depth

Mesh face(const Corner (&c)[3], uint32_t id) {
    Mesh m;
    std::mt19937 rng(id);
    m.add_triangle(at(c[0].x, c[0].y, c[0].z), at(c[1].x, c[1].y, c[1].z),
                   at(c[2].x, c[2].y, c[2].z), id, rng);
    return m;
}

// glPolygonOffset's o for the face with these corners, in double.
double expected_offset(const Corner (&c)[3], float factor, float units) {
    const PlaneSlopes g = plane_slopes(c);
    const double largest = std::max({c[0].z, c[1].z, c[2].z});
    int e = 0;
    std::frexp(largest, &e);
    return std::max(std::fabs(g.dx), std::fabs(g.dy)) * factor + std::ldexp(1.0, e - 24) * units;
}

TEST(PolygonOffset, MovesEveryDepthByTheSlopeAndUnits) {
    const Corner tilted[3] = {{4, 4, 0.3f}, {90, 10, 0.6f}, {20, 60, 0.45f}};
    const Mesh m = face(tilted, 1);
    auto scene = [&](auto& c, PolygonOffset offset) {
        SceneShader s;
        s.record = c.record();
        DrawState st;
        st.cull = CullMode::none;
        st.polygon_offset = offset;
        c.draw(s, m.vertices, m.indices, st);
    };
    const Frame plain = render_reference(kW, kH, [&](auto& c) { scene(c, {}); });
    for (const PolygonOffset offset : {PolygonOffset{1.0f, 0.0f}, PolygonOffset{0.0f, 1000.0f},
                                       PolygonOffset{-2.5f, -4000.0f}, PolygonOffset{8.0f, 1.0f}}) {
        const double o = expected_offset(tilted, offset.factor, offset.units);
        ASSERT_GT(std::fabs(o), 1e-5);
        const Frame moved = render_reference(kW, kH, [&](auto& c) { scene(c, offset); });
        ASSERT_TRUE(moved.status.ok()) << moved.status.message();
        uint64_t covered = 0;
        for (int y = 0; y < kH; ++y) {
            for (int x = 0; x < kW; ++x) {
                if (plain.targets.color.at(x, y).a == 0) continue;
                ++covered;
                const double expected = plain.targets.depth.at(x, y) + o;
                ASSERT_NEAR(moved.targets.depth.at(x, y), expected, 1e-6)
                    << "offset " << offset.factor << ", " << offset.units << " at (" << x << ", "
                    << y << ")";
            }
        }
        EXPECT_GT(covered, 1000u);
        expect_matches_reference(
            "offset " + std::to_string(offset.factor) + ", " + std::to_string(offset.units), kW, kH,
            [&](auto& c) { scene(c, offset); }, configs_for_every_isa());
    }
}

// A decal on its own surface: the same corners drawn again with LESS fail everywhere, unless
// pulled in front by a negative offset. Depths past [0, 1] are clamped.
TEST(PolygonOffset, PullsADecalInFrontOfItsSurface) {
    const Corner surface[3] = {{-10, -10, 0.7f}, {200, 5, 0.2f}, {0, 150, 0.5f}};
    const Mesh base = face(surface, 1), decal = face(surface, 2);
    for (const bool pulled : {false, true}) {
        auto scene = [&](auto& c) {
            SceneShader s;
            s.paint = Paint::id;
            DrawState st;
            st.cull = CullMode::none;
            c.draw(s, base.vertices, base.indices, st);
            if (pulled) st.polygon_offset = {-1.0f, -64.0f};
            c.draw(s, decal.vertices, decal.indices, st);
        };
        const Frame f = render_reference(kW, kH, scene);
        const uint64_t decal_fragments = f.per_draw.at(1).fragments_shaded;
        EXPECT_EQ(decal_fragments, pulled ? uint64_t(kW) * kH : 0u);
        expect_matches_reference(pulled ? "decal pulled" : "decal", kW, kH, scene, some_configs());
    }
    // Pushed past the far plane: clamped to 1, and still drawn over a cleared target with
    // LEQUAL.
    auto far_scene = [&](auto& c) {
        SceneShader s;
        DrawState st;
        st.cull = CullMode::none;
        st.depth_func = DepthFunc::lequal;
        st.polygon_offset = {0.0f, 1e8f};
        c.draw(s, base.vertices, base.indices, st);
    };
    const Frame far = render_reference(kW, kH, far_scene);
    EXPECT_EQ(far.per_draw.at(0).fragments_shaded, uint64_t(kW) * kH);
    EXPECT_EQ(far.targets.depth.at(40, 30), 1.0f);
    expect_matches_reference("pushed far", kW, kH, far_scene, some_configs());
}

TEST(PolygonOffset, NonFiniteValuesAreRefused) {
    for (const PolygonOffset bad : {PolygonOffset{NAN, 0.0f}, PolygonOffset{0.0f, -INFINITY}}) {
        DrawState st;
        st.polygon_offset = bad;
        expect_refused(st, "polygon_offset");
    }
}

}  // namespace
}  // namespace tessera::test
