// Faces of a few pixels, whose fragments the fragment stage queues across faces and shades
// several faces to one register (include/tessera/kernel/fragment_queue.h). Checked against
// the reference (derivatives from each lane's own face, both facings, discards, depth tests
// against the writes of queued faces) and against an independent order oracle, and the
// counters show that registers are shared.
#include <gtest/gtest.h>

#include <random>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

// Triangles 0.3 to 4 pixels across, piled densely on the target (every pixel under several),
// random winding, each vertex at its own depth in (-0.9, 0.9).
Mesh tiny_triangles(uint32_t seed, int w, int h, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> cx(0.0f, float(w)), cy(0.0f, float(h));
    std::uniform_real_distribution<float> angle(0.0f, float(2 * M_PI)), depth(-0.9f, 0.9f);
    Mesh m;
    for (int t = 0; t < count; ++t) {
        const float r = log_uniform(rng, 0.3f, 4.0f);
        const float x0 = cx(rng), y0 = cy(rng);
        vec4 p[3];
        for (vec4& q : p) {
            const float a = angle(rng);
            const float x = x0 + r * std::cos(a), y = y0 + r * std::sin(a);
            q = {2.0f * x / float(w) - 1.0f, 1.0f - 2.0f * y / float(h), depth(rng), 1.0f};
        }
        m.add_triangle(p[0], p[1], p[2], uint32_t(t + 1), rng);
    }
    return m;
}

DrawState depth_state(DepthFunc f, bool write) {
    DrawState s;
    s.cull = CullMode::none;
    s.depth_func = f;
    s.depth_write = write;
    return s;
}

TEST(FragmentQueue, DepthTestedPilesMatchTheReference) {
    const int w = 96, h = 64;
    const Mesh a = tiny_triangles(5, w, h, 3000), b = tiny_triangles(6, w, h, 2000);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, a.vertices, a.indices, depth_state(DepthFunc::less, true));
        s.paint = Paint::lit;
        c.draw(s, b.vertices, b.indices, depth_state(DepthFunc::gequal, true));
    };
    expect_matches_reference("tiny triangles, depth tested", w, h, scene, some_configs());
}

// Paint::derivatives colours by ddx/ddy of uv: every tiny face has its own random uv, so a lane
// that read another face's gradients would show.
TEST(FragmentQueue, DerivativesComeFromEachLanesOwnFace) {
    const int w = 96, h = 64;
    const Mesh m = tiny_triangles(7, w, h, 2500);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        s.paint = Paint::derivatives;
        c.draw(s, m.vertices, m.indices, depth_state(DepthFunc::lequal, true));
    };
    expect_matches_reference("tiny triangles, derivatives", w, h, scene, some_configs());
}

TEST(FragmentQueue, DiscardsWithDepthWritesMatchTheReference) {
    const int w = 96, h = 64;
    const Mesh m = tiny_triangles(8, w, h, 3000);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        s.discard_pattern = true;
        c.draw(s, m.vertices, m.indices, depth_state(DepthFunc::less, true));
    };
    expect_matches_reference("tiny triangles, discards", w, h, scene, some_configs());
}

// Exactly placed tiny triangles, many over each pixel, depth ALWAYS without writes: each pixel
// shows the last submitted triangle covering it (the fill rule, oracle_covers) and is shaded
// once per covering triangle, however the fragment stage groups the faces.
TEST(FragmentQueue, LastSubmittedTinyTriangleEndsOnTop) {
    const int w = 64, h = 64;
    std::mt19937 rng(99);
    std::uniform_int_distribution<int64_t> centre(0, w * 256 - 1), corner(-3 * 256, 3 * 256);
    const int count = 4000;
    std::vector<std::array<Fixed2, 3>> tris(count);
    Mesh m;
    for (int t = 0; t < count; ++t) {
        const Fixed2 c{centre(rng), centre(rng)};
        const uint32_t base = uint32_t(m.vertices.size());
        for (Fixed2& p : tris[t]) {
            p = {c.x + corner(rng), c.y + corner(rng)};
            m.vertices.push_back(fixed_vertex(p, w, h, uint32_t(t + 1)));
        }
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
    }
    std::vector<Rgba8> expected(size_t(w) * h, Rgba8{0, 0, 0, 0});
    std::vector<uint32_t> expected_count(size_t(w) * h, 0);
    for (int t = 0; t < count; ++t)
        for (int py = 0; py < h; ++py)
            for (int px = 0; px < w; ++px)
                if (oracle_covers(tris[t][0], tris[t][1], tris[t][2], px, py)) {
                    expected[size_t(py) * w + px] = id_colour(uint32_t(t + 1));
                    ++expected_count[size_t(py) * w + px];
                }
    auto scene = [&](auto& c) {
        SceneShader s;
        s.paint = Paint::id;
        s.record = c.record();
        c.draw(s, m.vertices, m.indices, counting_state());
    };
    for (const PipelineConfig& config :
         std::vector<PipelineConfig>{{1, 64, 0}, {2, 16, 7}, {3, 32, 1000}, {8, 64, 1}}) {
        std::optional<Pipeline> pipeline = make_pipeline(config);
        ASSERT_TRUE(pipeline);
        const Frame got = render_fast(*pipeline, w, h, scene, false);
        ASSERT_TRUE(got.status.ok()) << got.status.message();
        int wrong = 0, wrong_count = 0;
        for (int py = 0; py < h; ++py)
            for (int px = 0; px < w; ++px) {
                const size_t i = size_t(py) * w + px;
                wrong += got.targets.color.at(px, py) != expected[i];
                wrong_count += got.record.count[i] != expected_count[i];
            }
        EXPECT_EQ(wrong, 0) << describe(config) << ": pixels not showing their last triangle";
        EXPECT_EQ(wrong_count, 0) << describe(config) << ": pixels shaded a wrong number of times";
    }
}

// A grid of faces of one or two pixels each, over the whole target: the shader runs on registers
// holding several faces' fragments, so it is called far fewer times than there are faces, with most
// lanes busy.
TEST(FragmentQueue, SeveralFacesShareOneShaderCall) {
    const int w = 128, h = 128;
    const Mesh m = jittered_grid(3, w, h, 80, 80);  // 12800 faces of about 1.3 pixels each
    std::optional<Pipeline> pipeline = make_pipeline({1, 64, 0});
    ASSERT_TRUE(pipeline);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, m.vertices, m.indices, counting_state());
    };
    pipeline->reset_counters();
    const Frame got = render_fast(*pipeline, w, h, scene, false);
    ASSERT_TRUE(got.status.ok()) << got.status.message();
    const PipelineCounters& c = pipeline->counters();
    uint64_t recorded = 0;
    for (const uint32_t n : got.record.count) recorded += n;
    ASSERT_EQ(c.fragments_shaded, recorded);
    ASSERT_GT(recorded, uint64_t(w * h) * 9 / 10);
    // The width SceneShader's kernels run at (a build may leave its widest ISA out).
    ASSERT_GT(c.shader_calls, 0u);
    ASSERT_EQ(c.shader_lanes % c.shader_calls, 0u);
    const uint64_t lanes = c.shader_lanes / c.shader_calls;
    if (lanes == 1) GTEST_SKIP() << "scalar kernels: one fragment per call";
    EXPECT_LT(c.shader_calls, m.triangles() / 2)
        << "shader calls for " << m.triangles() << " faces";
    EXPECT_GT(c.lane_utilisation(), 0.75) << c.shader_calls << " calls of " << lanes
                                          << " lanes for " << c.fragments_shaded << " fragments";
}

}  // namespace
}  // namespace tessera::test
