// Pipeline creation and its errors, draw errors identical to the reference's, non-finite and
// absurd input, and the plausibility of PipelineCounters.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <thread>
#include <type_traits>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

TEST(Create, RejectsConfigurationsOutsideTheDocumentedRanges) {
    const PipelineConfig bad[] = {
        {-1, 64, 0},
        {-100, 64, 0},
        {257, 64, 0},
        {100000, 64, 0},
        {1, 0, 0},
        {1, 48, 0},
        {1, 512, 0},
        {1, 4, 0},
        {1, 7, 0},
        {1, 15, 0},
        {1, 17, 0},
        {1, 100, 0},
        {1, -64, 0},
        {1, 1024, 0},
        {1, 64, -1},
        {1, 64, -1000},
        // Faces are named by 24 bits per worker and a triangle clips into at most 7.
        {1, 64, (1 << 21) + 1},
    };
    for (const PipelineConfig& c : bad) {
        Result<Pipeline> r = Pipeline::create(c);
        EXPECT_FALSE(r.ok()) << describe(c);
        if (!r.ok()) {
            EXPECT_EQ(r.status().code(), ErrorCode::invalid_argument) << describe(c);
            EXPECT_FALSE(r.status().message().empty()) << describe(c);
        }
    }
}

TEST(Create, AcceptsTheLargestBatch) {
    Result<Pipeline> r = Pipeline::create({1, 64, 1 << 21});
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(r->batch_triangles(), 1 << 21);
}

TEST(Create, AcceptsTheDocumentedRangesAndReportsThem) {
    for (int tile : {8, 16, 32, 64, 128, 256}) {
        Result<Pipeline> r = Pipeline::create({2, tile, 7});
        ASSERT_TRUE(r.ok()) << tile << ": " << r.status().message();
        EXPECT_EQ(r->tile_size(), tile);
        EXPECT_EQ(r->thread_count(), 2);
        EXPECT_EQ(r->batch_triangles(), 7);
    }
    Result<Pipeline> defaults = Pipeline::create();
    ASSERT_TRUE(defaults.ok()) << defaults.status().message();
    EXPECT_EQ(defaults->tile_size(), 64);
    // threads = 0 means the hardware's threads; batch 0 means a size the pipeline picks.
    const int hardware = int(std::thread::hardware_concurrency());
    EXPECT_EQ(defaults->thread_count(), hardware > 0 ? hardware : defaults->thread_count());
    EXPECT_GE(defaults->thread_count(), 1);
    // Either the 0 it was given or the size it picked.
    EXPECT_GE(defaults->batch_triangles(), 0);

    Result<Pipeline> most = Pipeline::create({256, 16, 100000});
    ASSERT_TRUE(most.ok()) << most.status().message();
    EXPECT_EQ(most->thread_count(), 256);
}

// Starting and stopping pools without drawing, and after one draw, must neither hang nor leak
// running threads into the next test.
TEST(Create, PipelinesStartAndStopCleanly) {
    for (int i = 0; i < 20; ++i) {
        std::optional<Pipeline> p = make_pipeline({8, 32, 0});
        ASSERT_TRUE(p);
        if (i % 2) {
            Targets t(40, 40);
            SceneShader s;
            const Mesh m = soup_2d(uint32_t(i), 40, 40, 20);
            ASSERT_TRUE(p->draw(s, std::span<const SceneVertex>(m.vertices),
                                std::span<const uint32_t>(m.indices), DrawState{}, t.framebuffer())
                            .ok());
        }
    }
}

TEST(Create, MovedPipelinesKeepWorking) {
    const int w = 64, h = 48;
    const Mesh m = soup_2d(3, w, h, 100, true);
    auto scene = [&](auto& c) {
        SceneShader s;
        c.draw(s, m.vertices, m.indices, DrawState{});
    };
    const Frame expected = render_reference(w, h, scene, false);
    std::optional<Pipeline> a = make_pipeline({3, 16, 7});
    ASSERT_TRUE(a);
    Pipeline b(std::move(*a));
    a.reset();
    Frame got = render_fast(b, w, h, scene, false);
    EXPECT_TRUE(images_match(expected.targets, got.targets, kPromised));
    std::optional<Pipeline> c = make_pipeline({2, 64, 0});
    ASSERT_TRUE(c);
    b = std::move(*c);  // the pool b had is stopped, c's is taken over
    EXPECT_EQ(b.thread_count(), 2);
    got = render_fast(b, w, h, scene, false);
    EXPECT_TRUE(images_match(expected.targets, got.targets, kPromised));
}

// ---------------------------------------------------------------------------------------------

std::vector<SceneVertex> quad_vertices() {
    Mesh m;
    for (vec4 p : {vec4(-1, -1, 0, 1), vec4(1, -1, 0, 1), vec4(1, 1, 0, 1), vec4(-1, 1, 0, 1)})
        m.vertices.push_back({p, {0, 0.5f, 0.5f, 0, 0, 0}});
    return m.vertices;
}

TEST(DrawErrors, SameCodesAsTheReferenceAndNothingDrawn) {
    std::optional<Pipeline> pipeline = make_pipeline({2, 16, 0});
    ASSERT_TRUE(pipeline);
    const std::vector<SceneVertex> v = quad_vertices();
    SceneShader shader;
    Targets t(20, 20), other(21, 20), same(20, 20);
    ColorImage empty;
    DepthImage empty_depth;
    struct Case {
        const char* what;
        std::vector<uint32_t> indices;
        Framebuffer target;
    };
    const Case cases[] = {
        {"index out of range", {0, 1, 2, 0, 2, 4}, t.framebuffer()},
        {"index far out of range", {0, 1, 0xffffffffu}, t.framebuffer()},
        {"count not a multiple of 3", {0, 1, 2, 0}, t.framebuffer()},
        {"count not a multiple of 3 (1)", {0}, t.framebuffer()},
        {"no target", {0, 1, 2}, Framebuffer{}},
        {"mismatched sizes", {0, 1, 2}, Framebuffer{&t.color, &other.depth}},
        {"empty colour image", {0, 1, 2}, Framebuffer{&empty, nullptr}},
        {"empty depth image", {0, 1, 2}, Framebuffer{nullptr, &empty_depth}},
        {"empty colour with depth", {0, 1, 2}, Framebuffer{&empty, &t.depth}},
    };
    for (const Case& c : cases) {
        const Result<DrawStats> ref =
            reference::draw(shader, std::span<const SceneVertex>(v),
                            std::span<const uint32_t>(c.indices), DrawState{}, c.target);
        const Result<DrawStats> fast =
            pipeline->draw(shader, std::span<const SceneVertex>(v),
                           std::span<const uint32_t>(c.indices), DrawState{}, c.target);
        ASSERT_FALSE(ref.ok()) << c.what;  // the premise
        EXPECT_FALSE(fast.ok()) << c.what;
        EXPECT_EQ(fast.status().code(), ref.status().code())
            << c.what << ": reference says \"" << ref.status().message() << "\", fast says \""
            << fast.status().message() << "\"";
        EXPECT_FALSE(fast.status().message().empty()) << c.what;
    }
    // Nothing was drawn into the valid targets by any failing draw.
    EXPECT_TRUE(images_match(same, t, kExact, "untouched", "after errors"));

    // u16 indices out of range.
    const std::vector<uint16_t> i16{0, 1, 7};
    const Result<DrawStats> r16 =
        pipeline->draw(shader, std::span<const SceneVertex>(v), std::span<const uint16_t>(i16),
                       DrawState{}, t.framebuffer());
    EXPECT_EQ(r16.status().code(), ErrorCode::out_of_range);

    // One index out of range at every position of long index lists of both types (the check
    // runs over many indices at once), and its message names that position; the largest index
    // in range is accepted.
    for (const uint32_t bad : {4u, 5u, 0x7fffffffu, 0x80000000u, 0xffffffffu}) {
        for (size_t length : {size_t(3), size_t(48), size_t(99)}) {
            for (size_t at = 0; at < length; at += 7) {
                std::vector<uint32_t> i32(length, 3u);
                std::vector<uint16_t> i16(length, uint16_t(3));
                i32[at] = bad;
                i16[at] = uint16_t(bad > 0xffffu ? 0xffffu : bad);
                const std::string named = "index " + std::to_string(at) + " is";
                auto expect_refused = [&](const auto& indices) {
                    using Index = typename std::decay_t<decltype(indices)>::value_type;
                    const Result<DrawStats> r = pipeline->draw(
                        shader, std::span<const SceneVertex>(v), std::span<const Index>(indices),
                        DrawState{}, t.framebuffer());
                    EXPECT_EQ(r.status().code(), ErrorCode::out_of_range)
                        << bad << " at " << at << " (" << sizeof(Index) << "-byte indices)";
                    EXPECT_NE(r.status().message().find(named), std::string::npos)
                        << r.status().message();
                };
                expect_refused(i32);
                expect_refused(i16);
            }
        }
    }
    const std::vector<uint32_t> largest(99, 3u);
    EXPECT_TRUE(pipeline
                    ->draw(shader, std::span<const SceneVertex>(v),
                           std::span<const uint32_t>(largest), DrawState{}, t.framebuffer())
                    .ok());

    // No indices, or no vertices and no indices: nothing to do, not an error.
    const std::vector<uint32_t> none;
    const Result<DrawStats> empty_draw =
        pipeline->draw(shader, std::span<const SceneVertex>(v), std::span<const uint32_t>(none),
                       DrawState{}, t.framebuffer());
    ASSERT_TRUE(empty_draw.ok()) << empty_draw.status().message();
    EXPECT_TRUE(stats_match(DrawStats{}, empty_draw.value()));
    const Result<DrawStats> nothing =
        pipeline->draw(shader, std::span<const SceneVertex>(), std::span<const uint32_t>(none),
                       DrawState{}, t.framebuffer());
    EXPECT_TRUE(nothing.ok()) << nothing.status().message();
    EXPECT_TRUE(images_match(same, t, kExact, "untouched", "after empty draws"));

    // The pipeline still draws correctly after all of that.
    const std::vector<uint32_t> quad{0, 1, 2, 0, 2, 3};
    const Result<DrawStats> ok =
        pipeline->draw(shader, std::span<const SceneVertex>(v), std::span<const uint32_t>(quad),
                       DrawState{}, t.framebuffer());
    ASSERT_TRUE(ok.ok()) << ok.status().message();
    EXPECT_EQ(ok->fragments_shaded, 400u);
}

TEST(BadInput, NonFiniteVertexDropsOnlyItsTriangle) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (vec4 bad : {vec4(nan, 0, 0, 1), vec4(0, inf, 0, 1), vec4(0, 0, 0, nan),
                     vec4(0, 0, -inf, 1), vec4(nan, nan, nan, nan)}) {
        std::vector<SceneVertex> v = quad_vertices();
        v.push_back({bad, {}});
        // Triangle 0 uses the bad vertex; triangles 1 and 2 are the full-screen quad.
        const std::vector<uint32_t> indices{4, 0, 1, 0, 1, 2, 0, 2, 3};
        auto scene = [&](auto& c) {
            SceneShader s;
            s.record = c.record();
            c.draw(s, v, indices, DrawState{});
        };
        const Frame ref = render_reference(17, 13, scene);
        ASSERT_EQ(ref.stats.triangles_invalid, 1u);
        expect_matches_reference("non-finite vertex", 17, 13, scene, some_configs());
    }
}

// A soup where one triangle in seven has a non-finite vertex, spread over batches and threads.
TEST(BadInput, NonFiniteVerticesInASoup) {
    const int w = 96, h = 64;
    Mesh m = soup_2d(111, w, h, 210);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (size_t t = 0; t < m.triangles(); t += 7) {
        vec4& p = m.vertices[3 * t + t % 3].position;
        p[int(t % 4)] = (t % 2) ? nan : ((t % 3) ? inf : -inf);
    }
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        DrawState st;
        st.cull = CullMode::none;
        st.depth_func = DepthFunc::always;
        c.draw(s, m.vertices, m.indices, st);
    };
    const Frame ref = render_reference(w, h, scene);
    ASSERT_EQ(ref.stats.triangles_invalid, 30u);
    expect_matches_reference("non-finite soup", w, h, scene, some_configs());
}

TEST(BadInput, HugeCoordinatesMatchTheReference) {
    const int w = 32, h = 32;
    for (float big : {1e30f, -1e30f, 3e38f, 1e7f}) {
        Mesh m;
        for (vec4 p : {vec4(big, 0, 0, 1), vec4(0, big, 0, 1), vec4(-big, -big, 0, 1),
                       vec4(big, big, 0, 1e-30f), vec4(0.3f, -0.2f, 0.1f, 1e-20f)})
            m.vertices.push_back({p, {0, 0.25f, 0.75f, 0, 0, 0}});
        m.indices = {0, 1, 2, 1, 2, 3, 0, 3, 2, 4, 0, 1, 4, 2, 3};
        auto scene = [&](auto& c) {
            SceneShader s;
            s.record = c.record();
            DrawState st;
            st.cull = CullMode::none;
            st.depth_func = DepthFunc::always;
            c.draw(s, m.vertices, m.indices, st);
        };
        expect_matches_reference("huge coordinates " + std::to_string(big), w, h, scene,
                                 some_configs());
    }
}

// ---------------------------------------------------------------------------------------------
// Counters.

void expect_all_zero(const PipelineCounters& c) {
    EXPECT_EQ(c.vertex_ms, 0.0);
    EXPECT_EQ(c.binning_ms, 0.0);
    EXPECT_EQ(c.raster_ms, 0.0);
    EXPECT_EQ(c.fragment_ms, 0.0);
    EXPECT_EQ(c.draws, 0u);
    EXPECT_EQ(c.batches, 0u);
    EXPECT_EQ(c.triangles_in, 0u);
    EXPECT_EQ(c.triangles_invalid, 0u);
    EXPECT_EQ(c.triangles_culled, 0u);
    EXPECT_EQ(c.triangles_clipped, 0u);
    EXPECT_EQ(c.triangles_binned, 0u);
    EXPECT_EQ(c.bin_entries, 0u);
    EXPECT_EQ(c.tiles_active, 0u);
    EXPECT_EQ(c.masks_tile, 0u);
    EXPECT_EQ(c.masks_block, 0u);
    EXPECT_EQ(c.masks_partial, 0u);
    EXPECT_EQ(c.fragments_shaded, 0u);
    EXPECT_EQ(c.fragments_discarded, 0u);
    EXPECT_EQ(c.vertex_cache_lookups, 0u);
    EXPECT_EQ(c.vertex_cache_hits, 0u);
    EXPECT_EQ(c.vertex_cache_hit_rate(), 0.0);
}

void expect_times_plausible(const PipelineCounters& c) {
    for (double ms : {c.vertex_ms, c.binning_ms, c.raster_ms, c.fragment_ms}) {
        EXPECT_TRUE(std::isfinite(ms));
        EXPECT_GE(ms, 0.0);
        EXPECT_LT(ms, 60000.0);
    }
}

TEST(Counters, StartAtZeroAndResetToZero) {
    std::optional<Pipeline> p = make_pipeline({2, 32, 0});
    ASSERT_TRUE(p);
    expect_all_zero(p->counters());
    Targets t(64, 64);
    const Mesh m = jittered_grid(1, 64, 64, 10, 10);
    SceneShader s;
    ASSERT_TRUE(p->draw(s, std::span<const SceneVertex>(m.vertices),
                        std::span<const uint32_t>(m.indices), counting_state(), t.framebuffer())
                    .ok());
    EXPECT_EQ(p->counters().draws, 1u);
    p->reset_counters();
    expect_all_zero(p->counters());
}

TEST(Counters, MatchTheReferenceDrawStatsWithoutDepthTest) {
    const int w = 128, h = 96;
    Camera cam{{0.0f, 0.5f, 4.0f}, {0.2f, 0.0f, -3.0f}};
    const Mesh soup = soup_perspective(121, w, h, 300, cam);
    for (const PipelineConfig& config : some_configs()) {
        std::optional<Pipeline> p = make_pipeline(config);
        ASSERT_TRUE(p);
        auto scene = [&](auto& c) {
            SceneShader s;
            s.discard_pattern = true;
            DrawState st;
            st.cull = CullMode::back;
            st.depth_func = DepthFunc::always;
            c.draw(s, soup.vertices, soup.indices, st);
        };
        const Frame ref = render_reference(w, h, scene, false);
        ASSERT_GT(ref.stats.triangles_clipped, 0u);
        ASSERT_GT(ref.stats.triangles_culled, 0u);
        ASSERT_GT(ref.stats.fragments_discarded, 0u);
        const Frame got = render_fast(*p, w, h, scene, false);
        ASSERT_TRUE(got.status.ok()) << got.status.message();
        const PipelineCounters& c = p->counters();
        const DrawStats& r = ref.stats;
        const std::string where = describe(config);
        EXPECT_TRUE(stats_match(r, got.stats)) << where;
        EXPECT_EQ(c.draws, 1u) << where;
        EXPECT_EQ(c.triangles_in, r.triangles_in) << where;
        EXPECT_EQ(c.triangles_invalid, r.triangles_invalid) << where;
        EXPECT_EQ(c.triangles_culled, r.triangles_culled) << where;
        EXPECT_EQ(c.triangles_clipped, r.triangles_clipped) << where;
        EXPECT_EQ(c.fragments_shaded, r.fragments_shaded) << where;
        EXPECT_EQ(c.fragments_discarded, r.fragments_discarded) << where;
        // Binning sees post-clip triangles; a triangle that reached a tile was rasterized.
        EXPECT_GT(c.triangles_binned, 0u) << where;
        EXPECT_LE(c.triangles_binned, r.triangles_rasterized) << where;
        EXPECT_GE(c.bin_entries, c.triangles_binned) << where;
        EXPECT_GT(c.tiles_active, 0u) << where;
        EXPECT_GT(c.masks_tile + c.masks_block + c.masks_partial, 0u) << where;
        // Every shaded fragment came from some mask, and no mask covers more than a tile.
        EXPECT_GE((c.masks_tile + c.masks_block + c.masks_partial) * uint64_t(config.tile_size) *
                      uint64_t(config.tile_size),
                  c.fragments_shaded)
            << where;
        const uint64_t batch = uint64_t(config.batch_triangles);
        EXPECT_GE(c.batches, batch ? (r.triangles_in + batch - 1) / batch : 1) << where;
        EXPECT_LE(c.batches, r.triangles_in) << where;
        // Every index is distinct in a soup: there is nothing to hit in a vertex cache.
        EXPECT_EQ(c.vertex_cache_hits, 0u) << where;
        EXPECT_LE(c.vertex_cache_lookups, 3 * r.triangles_in) << where;
        expect_times_plausible(c);
    }
}

TEST(Counters, AccumulateOverDraws) {
    std::optional<Pipeline> p = make_pipeline({3, 16, 7});
    ASSERT_TRUE(p);
    const int w = 64, h = 48;
    const Mesh a = soup_2d(131, w, h, 50), b = soup_2d(132, w, h, 23);
    Targets t(w, h);
    SceneShader s;
    auto draw = [&](const Mesh& m) {
        Result<DrawStats> r =
            p->draw(s, std::span<const SceneVertex>(m.vertices),
                    std::span<const uint32_t>(m.indices), counting_state(), t.framebuffer());
        EXPECT_TRUE(r.ok()) << r.status().message();
        return r.ok() ? r.value() : DrawStats{};
    };
    const DrawStats sa = draw(a);
    const uint64_t batches_a = p->counters().batches;
    const DrawStats sb = draw(b);
    const PipelineCounters& c = p->counters();
    EXPECT_EQ(c.draws, 2u);
    EXPECT_EQ(c.triangles_in, 73u);
    EXPECT_EQ(c.fragments_shaded, sa.fragments_shaded + sb.fragments_shaded);
    EXPECT_GE(batches_a, 8u);             // 50 triangles in batches of 7
    EXPECT_GE(c.batches, batches_a + 4);  // and 23 more
    p->reset_counters();
    expect_all_zero(p->counters());
    draw(b);
    EXPECT_EQ(p->counters().draws, 1u);
    EXPECT_EQ(p->counters().triangles_in, 23u);
}

TEST(Counters, VertexCacheHitsOnAnIndexedGrid) {
    std::optional<Pipeline> p = make_pipeline({2, 64, 0});
    ASSERT_TRUE(p);
    const int w = 128, h = 64;
    const Mesh m = jittered_grid(9, w, h, 40, 20);  // inner vertices are shared by 6 triangles
    Targets t(w, h);
    SceneShader s;
    ASSERT_TRUE(p->draw(s, std::span<const SceneVertex>(m.vertices),
                        std::span<const uint32_t>(m.indices), counting_state(), t.framebuffer())
                    .ok());
    const PipelineCounters& c = p->counters();
    EXPECT_GT(c.vertex_cache_hits, 0u);
    EXPECT_LE(c.vertex_cache_hits, c.vertex_cache_lookups);
    EXPECT_LE(c.vertex_cache_lookups, uint64_t(m.indices.size()));
    // 861 distinct vertices for 4800 indices: most lookups can hit.
    EXPECT_GT(c.vertex_cache_hit_rate(), 0.3);
    EXPECT_LE(c.vertex_cache_hit_rate(), 1.0);
}

TEST(Counters, FullScreenQuadProducesWholeTileMasks) {
    for (int tile : {16, 64}) {
        std::optional<Pipeline> p = make_pipeline({2, tile, 0});
        ASSERT_TRUE(p);
        Targets t(256, 256);
        SceneShader s;
        const std::vector<SceneVertex> v = quad_vertices();
        const std::vector<uint32_t> quad{0, 1, 2, 0, 2, 3};
        Result<DrawStats> r =
            p->draw(s, std::span<const SceneVertex>(v), std::span<const uint32_t>(quad),
                    counting_state(), t.framebuffer());
        ASSERT_TRUE(r.ok());
        const PipelineCounters& c = p->counters();
        EXPECT_GT(c.masks_tile, 0u) << "tile " << tile;
        EXPECT_EQ(c.fragments_shaded, 65536u) << "tile " << tile;
        EXPECT_EQ(r->fragments_shaded, 65536u) << "tile " << tile;
        EXPECT_EQ(c.triangles_binned, 2u) << "tile " << tile;
        // Every tile of the target is touched by at least one of the two triangles.
        const uint64_t tiles = uint64_t(256 / tile) * uint64_t(256 / tile);
        EXPECT_GE(c.tiles_active, tiles) << "tile " << tile;
        EXPECT_GE(c.bin_entries, tiles) << "tile " << tile;
        EXPECT_LE(c.bin_entries, 2 * tiles) << "tile " << tile;
    }
}

}  // namespace
}  // namespace tessera::test
