// Submission order and watertightness through the fast path, checked against independent
// expectations rather than against the reference: the geometric fill rule (oracle_covers) on
// exactly representable positions, and "every pixel exactly once" for meshes that tile the
// picture.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

std::vector<PipelineConfig> order_configs() {
    std::vector<PipelineConfig> out;
    for (int threads : {1, 2, 3, 8})
        for (int batch : {1, 7, 1000, 0})
            for (int tile : {16, 64}) out.push_back({threads, tile, batch});
    return out;
}

// Many large, overlapping triangles with depth ALWAYS and no depth writes, in two draws: at
// each pixel the colour is the id of the last submitted triangle covering it, and the number of
// shaded fragments is the number of triangles covering it.
TEST(Order, LastSubmittedTriangleEndsOnTop) {
    const int w = 256, h = 128;
    std::mt19937 rng(2024);
    std::uniform_int_distribution<int64_t> x(-64 * 256, (w + 64) * 256),
        y(-64 * 256, (h + 64) * 256);
    std::uniform_int_distribution<int64_t> small(-6 * 256, 6 * 256);
    const int count = 150;
    std::vector<std::array<Fixed2, 3>> tris(count);
    Mesh m;
    for (int t = 0; t < count; ++t) {
        if (t % 5 == 4) {
            // Small ones too, so that order is also decided inside single 8x8 blocks.
            const Fixed2 c{x(rng), y(rng)};
            for (Fixed2& p : tris[t]) p = {c.x + small(rng), c.y + small(rng)};
        } else {
            for (Fixed2& p : tris[t]) p = {x(rng), y(rng)};
        }
        const uint32_t base = uint32_t(m.vertices.size());
        for (const Fixed2& p : tris[t])
            m.vertices.push_back(fixed_vertex(p, w, h, uint32_t(t + 1)));
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
    }

    std::vector<Rgba8> expected(size_t(w) * h, Rgba8{0, 0, 0, 0});
    std::vector<uint32_t> expected_count(size_t(w) * h, 0);
    for (int t = 0; t < count; ++t) {
        const auto& p = tris[t];
        for (int py = 0; py < h; ++py)
            for (int px = 0; px < w; ++px)
                if (oracle_covers(p[0], p[1], p[2], px, py)) {
                    expected[size_t(py) * w + px] = id_colour(uint32_t(t + 1));
                    ++expected_count[size_t(py) * w + px];
                }
    }

    const std::vector<uint32_t> first(m.indices.begin(), m.indices.begin() + 3 * 90),
        second(m.indices.begin() + 3 * 90, m.indices.end());
    auto scene = [&](auto& c) {
        SceneShader s;
        s.paint = Paint::id;
        s.record = c.record();
        c.draw(s, m.vertices, first, counting_state());
        c.draw(s, m.vertices, second, counting_state());
    };
    for (const PipelineConfig& config : order_configs()) {
        std::optional<Pipeline> pipeline = make_pipeline(config);
        ASSERT_TRUE(pipeline);
        const Frame got = render_fast(*pipeline, w, h, scene, false);
        ASSERT_TRUE(got.status.ok()) << got.status.message();
        int wrong = 0, wrong_count = 0, fx = -1, fy = -1;
        for (int py = 0; py < h; ++py)
            for (int px = 0; px < w; ++px) {
                const size_t i = size_t(py) * w + px;
                if (got.targets.color.at(px, py) != expected[i] && wrong++ == 0) fx = px, fy = py;
                wrong_count += got.record.count[i] != expected_count[i];
            }
        EXPECT_EQ(wrong, 0) << describe(config) << ": first wrong pixel (" << fx << ", " << fy
                            << "): expected "
                            << (fx >= 0 ? rgba(expected[size_t(fy) * w + fx]) : "")
                            << " (triangle id = r + 256 g), got "
                            << (fx >= 0 ? rgba(got.targets.color.at(fx, fy)) : "");
        EXPECT_EQ(wrong_count, 0) << describe(config) << ": pixels shaded a wrong number of times";
        EXPECT_EQ(got.record.outside, 0u) << describe(config);
        // No depth writes: the depth target keeps its clear value.
        int depth_changed = 0;
        for (float d : got.targets.depth.depths()) depth_changed += d != 1.0f;
        EXPECT_EQ(depth_changed, 0) << describe(config);
    }
}

// Runs a count-only draw of `mesh` on each pipeline and expects every pixel shaded once.
void expect_every_pixel_once(const std::string& what, std::vector<std::optional<Pipeline>>& pipes,
                             const std::vector<PipelineConfig>& configs, int w, int h,
                             const Mesh& mesh) {
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, mesh.vertices, mesh.indices, counting_state());
    };
    for (size_t k = 0; k < pipes.size(); ++k) {
        if (!pipes[k]) continue;
        const Frame got = render_fast(*pipes[k], w, h, scene, false);
        ASSERT_TRUE(got.status.ok()) << got.status.message();
        int holes = 0, doubles = 0, fx = -1, fy = -1;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const uint32_t n = got.record.count[got.record.index(x, y)];
                holes += n == 0;
                doubles += n > 1;
                if (n != 1 && fx < 0) fx = x, fy = y;
            }
        ASSERT_TRUE(holes == 0 && doubles == 0 && got.record.outside == 0)
            << what << " " << describe(configs[k]) << ": " << holes << " pixels not shaded, "
            << doubles << " shaded more than once, " << got.record.outside
            << " active lanes outside the target; first at (" << fx << ", " << fy << ") shaded "
            << (fx >= 0 ? got.record.count[got.record.index(fx, fy)] : 0) << " times";
    }
}

// Small batches with more threads than cores cost a scheduler wake-up per batch, so meshes of
// many thousands of triangles get the large-batch list.
std::vector<PipelineConfig> watertight_configs() {
    return {{1, 16, 0}, {2, 32, 1}, {3, 16, 7}, {8, 64, 1}, {2, 128, 1000}};
}
std::vector<PipelineConfig> big_mesh_configs() {
    return {{1, 16, 0}, {2, 32, 1}, {3, 16, 1000}, {8, 64, 0}, {2, 128, 7}};
}

std::vector<std::optional<Pipeline>> make_pipelines(const std::vector<PipelineConfig>& configs) {
    std::vector<std::optional<Pipeline>> out;
    for (const PipelineConfig& c : configs) out.push_back(make_pipeline(c));
    return out;
}

TEST(Watertight, TwoTrianglesSharingAnEdge) {
    const int w = 64, h = 64;
    const auto configs = watertight_configs();
    auto pipes = make_pipelines(configs);
    std::mt19937 rng(7);
    std::uniform_int_distribution<int64_t> along(0, w * 256);
    for (int trial = 0; trial < 60; ++trial) {
        // A quad over the whole target split along a line between random points of its top and
        // bottom sides; on odd trials the points are pixel-centre columns, so the shared edge
        // runs exactly through centres.
        Fixed2 top{along(rng), -256}, bottom{along(rng), (h + 1) * 256};
        if (trial % 2) {
            top.x = top.x / 256 * 256 + 128;
            bottom.x = std::min<int64_t>(top.x + 256 * (trial % 5), w * 256 + 128);
        }
        const Fixed2 tl{-256, -256}, tr{(w + 1) * 256, -256}, bl{-256, (h + 1) * 256},
            br{(w + 1) * 256, (h + 1) * 256};
        Mesh m;
        for (const Fixed2& p : {tl, bl, bottom, top, tr, br})
            m.vertices.push_back(fixed_vertex(p, w, h));
        m.indices = {0, 1, 2, 0, 2, 3, 3, 2, 5, 3, 5, 4};
        expect_every_pixel_once("shared edge trial " + std::to_string(trial), pipes, configs, w, h,
                                m);
        if (HasFatalFailure()) return;
    }
}

TEST(Watertight, FanAroundOneVertex) {
    const int w = 64, h = 32;
    const auto configs = watertight_configs();
    auto pipes = make_pipelines(configs);
    std::mt19937 rng(99);
    std::uniform_int_distribution<int64_t> cx(0, w * 256), cy(0, h * 256);
    for (int trial = 0; trial < 40; ++trial) {
        std::vector<Fixed2> points{{cx(rng), cy(rng)}};
        // Every third trial the centre sits exactly on a pixel centre.
        if (trial % 3 == 0) points[0] = {(trial % w) * 256 + 128, (trial % h) * 256 + 128};
        const int spokes = 7 + trial % 13;
        for (int i = 0; i < spokes; ++i) {
            const double a = 2.0 * M_PI * i / spokes + 0.1 * trial;
            points.push_back({int64_t(w * 128 + std::cos(a) * w * 256),
                              int64_t(h * 128 - std::sin(a) * w * 256)});
        }
        Mesh m;
        for (const Fixed2& p : points) m.vertices.push_back(fixed_vertex(p, w, h));
        for (int i = 0; i < spokes; ++i)
            m.indices.insert(m.indices.end(),
                             {0u, uint32_t(1 + i), uint32_t(1 + (i + 1) % spokes)});
        expect_every_pixel_once("fan trial " + std::to_string(trial), pipes, configs, w, h, m);
        if (HasFatalFailure()) return;
    }
}

TEST(Watertight, DenseGridMeshes) {
    const int w = 128, h = 64;
    const auto configs = big_mesh_configs();
    auto pipes = make_pipelines(configs);
    // The finest grids have up to 90,000 triangles: batches of one or seven would be tens of
    // thousands of batches, each a few thread hand-overs, which under ThreadSanitizer takes
    // minutes and tests nothing the coarser grids do not. They get batches of 97 instead (still
    // hundreds of batches, and not a divisor of a row's triangles).
    std::vector<PipelineConfig> fine_configs = configs;
    for (PipelineConfig& c : fine_configs)
        if (c.batch_triangles != 0 && c.batch_triangles < 97) c.batch_triangles = 97;
    auto fine_pipes = make_pipelines(fine_configs);
    // Cells of several pixels, of about one pixel, and of a fraction of a pixel.
    for (auto [columns, rows] :
         {std::pair{13, 7}, std::pair{40, 20}, std::pair{130, 66}, std::pair{300, 150}}) {
        const Mesh m = jittered_grid(uint32_t(columns * 31 + rows), w, h, columns, rows);
        const bool fine = columns * rows > 5000;
        expect_every_pixel_once("grid " + std::to_string(columns) + "x" + std::to_string(rows),
                                fine ? fine_pipes : pipes, fine ? fine_configs : configs, w, h, m);
        if (HasFatalFailure()) return;
    }
}

// The grid through u16 indices, compared with the reference picture too.
TEST(Watertight, GridThroughU16IndicesMatchesTheReference) {
    const int w = 128, h = 64;
    const Mesh m = jittered_grid(5, w, h, 40, 20);
    const std::vector<uint16_t> i16 = m.indices16();
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, m.vertices, i16, counting_state());
    };
    expect_matches_reference("u16 grid", w, h, scene, big_mesh_configs());
}

// A camera inside a closed box whose six faces are grids sharing their border vertices: every
// pixel sees exactly one wall. Walls beside and behind the camera are clipped at the near plane
// and the guard band, so this is watertightness through clipping.
Mesh box_around(const Camera& cam, int w, int h, int n) {
    const mat4 vp = cam.view_projection(w, h);
    auto lattice = [n](int i) { return float(-5.0 + 10.0 * double(i) / double(n)); };
    Mesh m;
    for (int axis = 0; axis < 3; ++axis) {
        for (float side : {-5.0f, 5.0f}) {
            const uint32_t base = uint32_t(m.vertices.size());
            for (int j = 0; j <= n; ++j) {
                for (int i = 0; i <= n; ++i) {
                    vec3 p;
                    p[axis] = side;
                    p[(axis + 1) % 3] = lattice(i);
                    p[(axis + 2) % 3] = lattice(j);
                    m.vertices.push_back({vp * vec4(p, 1.0f),
                                          {0, float(i) / float(n), float(j) / float(n), 0, 0, 0}});
                }
            }
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i) {
                    const uint32_t a = base + uint32_t(j * (n + 1) + i), b = a + 1,
                                   c = a + uint32_t(n) + 1, d = c + 1;
                    m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
                }
            }
        }
    }
    return m;
}

TEST(Watertight, InsideAClosedBoxThroughClipping) {
    const int w = 128, h = 96;
    const auto configs = big_mesh_configs();
    auto pipes = make_pipelines(configs);
    std::mt19937 rng(404);
    std::uniform_real_distribution<float> d(-1.0f, 1.0f);
    for (int trial = 0; trial < 6; ++trial) {
        const vec3 eye{0.4f * d(rng), 0.4f * d(rng), 0.4f * d(rng)};
        const Camera cam{eye, eye + vec3(d(rng), d(rng) * 0.8f, d(rng))};
        const Mesh m = box_around(cam, w, h, 10 + trial);
        int behind = 0;
        for (const SceneVertex& v : m.vertices) behind += v.position.w < 0.0f;
        ASSERT_GT(behind, 0);
        // The test's own premise, through the oracle: every pixel once.
        const Frame ref = render_reference(
            w, h,
            [&](auto& c) {
                SceneShader s;
                s.record = c.record();
                c.draw(s, m.vertices, m.indices, counting_state());
            },
            false);
        int not_once = 0;
        for (uint32_t n : ref.record.count) not_once += n != 1;
        ASSERT_EQ(not_once, 0) << "the reference itself does not see the box watertight";
        ASSERT_GT(ref.stats.triangles_clipped, 0u);
        expect_every_pixel_once("box trial " + std::to_string(trial), pipes, configs, w, h, m);
        if (HasFatalFailure()) return;
    }
}

// Clip-space corners exactly on the target's border: on any target size every pixel is shaded
// once, the border pixels of partial tiles included.
class FullScreenQuad : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(FullScreenQuad, CoversEveryPixelOnce) {
    const auto [w, h] = GetParam();
    Mesh m;
    for (vec4 p : {vec4(-1, -1, 0, 1), vec4(1, -1, 0, 1), vec4(1, 1, 0, 1), vec4(-1, 1, 0, 1)})
        m.vertices.push_back({p, {0, 0.5f, 0.5f, 0, 0, 0}});
    m.indices = {0, 1, 2, 0, 2, 3};
    const bool big = size_t(w) * size_t(h) > 1000000;
    const std::vector<PipelineConfig> configs =
        big ? std::vector<PipelineConfig>{{2, 64, 0}, {3, 16, 1}, {8, 128, 1}}
            : watertight_configs();
    auto pipes = make_pipelines(configs);
    expect_every_pixel_once("full-screen quad", pipes, configs, w, h, m);
}

INSTANTIATE_TEST_SUITE_P(Sizes, FullScreenQuad,
                         ::testing::Values(std::pair{1, 1}, std::pair{1, 1000}, std::pair{1000, 1},
                                           std::pair{1921, 1081}, std::pair{37, 23},
                                           std::pair{17, 129}),
                         [](const auto& info) {
                             return std::to_string(info.param.first) + "x" +
                                    std::to_string(info.param.second);
                         });

}  // namespace
}  // namespace tessera::test
