// The fast pipeline against the reference on generated scenes: exact coverage, colour within one
// 8-bit unit, depth within 1e-6, the same DrawStats, and bit-identical pictures across thread
// counts, tile sizes and batch sizes.
#include <gtest/gtest.h>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

DrawState always_state(CullMode cull) {
    DrawState s;
    s.cull = cull;
    s.depth_func = DepthFunc::always;
    return s;
}

DrawState less_state(CullMode cull) {
    DrawState s;
    s.cull = cull;
    s.depth_func = DepthFunc::less;
    return s;
}

// Without a depth test the last triangle wins each pixel in both pipelines, so overlapping
// soups of any shape have one right picture; the second draw also writes through u16 indices
// and culls back faces.
TEST(Equivalence, SoupInClipSpaceWithoutDepthTest) {
    const int w = 128, h = 96;
    const Mesh a = soup_2d(11, w, h, 90), b = soup_2d(12, w, h, 90, false, 1000);
    const std::vector<uint16_t> b16 = b.indices16();
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, a.vertices, a.indices, always_state(CullMode::none));
        s.paint = Paint::derivatives;
        c.draw(s, b.vertices, b16, always_state(CullMode::back));
    };
    expect_matches_reference("clip-space soup", w, h, scene, all_configs());
}

// The depth promise (1e-6) where it is hardest to keep: slivers whose depth sweeps the whole
// range across a pixel or two, without a depth test so the last one's depth is compared.
TEST(Equivalence, SteepDepthSlopesOnSlivers) {
    const int w = 128, h = 96;
    const Mesh m = slivers(1, w, h, 200);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, m.vertices, m.indices, always_state(CullMode::none));
    };
    expect_matches_reference("slivers", w, h, scene, some_configs());
}

TEST(Equivalence, PerspectiveSoupCrossingTheNearAndFarPlanes) {
    const int w = 128, h = 96;
    Camera cam{{0.0f, 0.5f, 4.0f}, {0.2f, 0.0f, -3.0f}};
    cam.far_z = 14.0f;  // so that part of the soup lies beyond it
    const Mesh m = soup_perspective(21, w, h, 160, cam);
    // The generator must really produce what this test is about.
    int behind = 0;
    for (const SceneVertex& v : m.vertices) behind += v.position.w < 0.0f;
    ASSERT_GT(behind, 30);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, m.vertices, m.indices, always_state(CullMode::none));
    };
    const Frame check = render_reference(w, h, scene, false);
    ASSERT_GT(check.stats.triangles_clipped, 20u);
    ASSERT_GT(check.stats.triangles_culled, 5u);  // some lie wholly behind or beyond
    expect_matches_reference("perspective soup", w, h, scene, all_configs());
}

TEST(Equivalence, ParallelLayersWithDepthLess) {
    const int w = 128, h = 96;
    Camera cam;
    const Mesh m = layered_planes(31, w, h, 70, cam);
    int behind = 0;
    for (const SceneVertex& v : m.vertices) behind += v.position.w < 0.0f;
    ASSERT_GT(behind, 3);
    // Split over three draws so that later draws test against depth stored by earlier ones.
    const size_t third = m.indices.size() / 9 * 3;
    const std::vector<uint32_t> i0(m.indices.begin(), m.indices.begin() + third),
        i1(m.indices.begin() + third, m.indices.begin() + 2 * third),
        i2(m.indices.begin() + 2 * third, m.indices.end());
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, m.vertices, i0, less_state(CullMode::none));
        c.draw(s, m.vertices, i1, less_state(CullMode::none));
        s.paint = Paint::derivatives;
        c.draw(s, m.vertices, i2, less_state(CullMode::none));
    };
    expect_matches_reference("parallel layers", w, h, scene, all_configs());
}

TEST(Equivalence, FlatLayersOfEverySizeWithDepthLess) {
    const int w = 128, h = 96;
    const Mesh m = soup_2d(41, w, h, 400, true);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, m.vertices, m.indices, less_state(CullMode::none));
    };
    expect_matches_reference("flat layers", w, h, scene, some_configs());
}

// Indexed meshes: a floor (shared edges, clipped at the near plane, derivatives), lit spheres
// with back-face culling in front of it.
TEST(Equivalence, FloorAndLitSpheres) {
    const int w = 128, h = 96;
    const Camera cam = floor_camera();
    const mat4 vp = cam.view_projection(w, h);
    const Mesh floor = floor_grid(vp, 40, 60), balls = spheres(vp, 16, 24);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        s.paint = Paint::derivatives;
        c.draw(s, floor.vertices, floor.indices, less_state(CullMode::none));
        s.paint = Paint::lit;
        c.draw(s, balls.vertices, balls.indices, less_state(CullMode::back));
    };
    const Frame check = render_reference(w, h, scene, false);
    // Both meshes are visible and the floor really reaches behind the camera.
    ASSERT_GT(check.stats.triangles_clipped, 0u);
    ASSERT_GT(check.per_draw.at(1).fragments_shaded, 800u);
    expect_matches_reference("floor and spheres", w, h, scene, big_scene_configs());
}

// Targets whose sizes are not multiples of any tile size, down to one pixel.
class OddTargets : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(OddTargets, SoupsMatchTheReference) {
    const auto [w, h] = GetParam();
    const Mesh a = soup_2d(51, w, h, 120), b = soup_2d(52, w, h, 120, true, 500);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        // The first draw stores no depth: the flat layers would otherwise be tested against its
        // continuously varying depth, where the pipelines may legitimately round a tie apart.
        DrawState first = always_state(CullMode::none);
        first.depth_write = false;
        c.draw(s, a.vertices, a.indices, first);
        c.draw(s, b.vertices, b.indices, less_state(CullMode::none));
    };
    expect_matches_reference("soup on " + std::to_string(w) + "x" + std::to_string(h), w, h, scene,
                             some_configs());
}

INSTANTIATE_TEST_SUITE_P(Sizes, OddTargets,
                         ::testing::Values(std::pair{1, 1}, std::pair{1, 1000}, std::pair{1000, 1},
                                           std::pair{37, 23}, std::pair{129, 65}),
                         [](const auto& info) {
                             return std::to_string(info.param.first) + "x" +
                                    std::to_string(info.param.second);
                         });

TEST(OddTargets, FullHdPlusOneFloorAndSpheres) {
    const int w = 1921, h = 1081;
    const Camera cam = floor_camera();
    const mat4 vp = cam.view_projection(w, h);
    const Mesh floor = floor_grid(vp, 40, 60), balls = spheres(vp, 24, 32);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        s.paint = Paint::derivatives;
        c.draw(s, floor.vertices, floor.indices, less_state(CullMode::none));
        s.paint = Paint::lit;
        c.draw(s, balls.vertices, balls.indices, less_state(CullMode::back));
    };
    CompareOptions options;
    options.ids = false;  // counts only: a list per pixel would be 2M vectors
    expect_matches_reference("1921x1081", w, h, scene, {{2, 64, 0}, {3, 16, 0}}, options);
}

// One pipeline object reused for targets of different sizes, in an order that shrinks and grows.
TEST(Equivalence, OnePipelineAcrossTargetSizes) {
    std::optional<Pipeline> pipeline = make_pipeline({3, 32, 0});
    ASSERT_TRUE(pipeline);
    for (auto [w, h] : {std::pair{200, 150}, std::pair{37, 23}, std::pair{1, 1}, std::pair{300, 40},
                        std::pair{64, 64}}) {
        const Mesh m = soup_2d(uint32_t(61 + w), w, h, 80);
        auto scene = [&](auto& c) {
            SceneShader s;
            s.record = c.record();
            c.draw(s, m.vertices, m.indices, always_state(CullMode::none));
        };
        const Frame expected = render_reference(w, h, scene);
        const Frame got = render_fast(*pipeline, w, h, scene);
        ASSERT_TRUE(got.status.ok()) << got.status.message();
        EXPECT_TRUE(images_match(expected.targets, got.targets, kPromised)) << w << "x" << h;
        EXPECT_TRUE(records_match(expected.record, got.record)) << w << "x" << h;
        EXPECT_TRUE(stats_match(expected.stats, got.stats)) << w << "x" << h;
    }
}

// Drawing the same scene twice through one pipeline gives the same picture: nothing of one draw
// leaks into the next.
TEST(Equivalence, RepeatedDrawsAreDeterministic) {
    const int w = 96, h = 80;
    const Mesh m = soup_2d(71, w, h, 200, true);
    auto scene = [&](auto& c) {
        SceneShader s;
        c.draw(s, m.vertices, m.indices, less_state(CullMode::none));
    };
    for (const PipelineConfig& config : {PipelineConfig{8, 16, 7}, PipelineConfig{2, 64, 0}}) {
        std::optional<Pipeline> pipeline = make_pipeline(config);
        ASSERT_TRUE(pipeline);
        const Frame first = render_fast(*pipeline, w, h, scene, false);
        for (int i = 0; i < 5; ++i) {
            const Frame again = render_fast(*pipeline, w, h, scene, false);
            EXPECT_TRUE(images_match(first.targets, again.targets, kExact, "first", "again"))
                << describe(config) << " repetition " << i;
        }
    }
}

}  // namespace
}  // namespace tessera::test
