// Per-tile statistics of the fast pipeline (Pipeline::set_tile_stats_enabled): fragment counts
// per tile against the reference pipeline's fragments inside each tile's rectangle, their sum
// against the draw's counters, the grid they describe, resets, and that gathering them changes
// neither the picture nor anything while disabled.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

DrawState less_state() {
    DrawState s;
    s.cull = CullMode::none;
    s.depth_func = DepthFunc::less;
    return s;
}

// Two draws of flat layers (distinct depths, so the depth test has one answer) with discards.
struct TwoDraws {
    Mesh a, b;
    TwoDraws(int w, int h) : a(soup_2d(5, w, h, 120, true)), b(soup_2d(6, w, h, 60, true, 500)) {}
    template <class C>
    void operator()(C& c) const {
        SceneShader s;
        s.record = c.record();
        c.draw(s, a.vertices, a.indices, less_state());
        s.discard_pattern = true;
        c.draw(s, b.vertices, b.indices, less_state());
    }
};

// Fragments the reference pipeline shaded inside the tile's rectangle.
uint64_t reference_tile_count(const PixelRecord& record, int tx, int ty, int tile) {
    uint64_t n = 0;
    for (int y = ty * tile; y < std::min((ty + 1) * tile, record.height); ++y)
        for (int x = tx * tile; x < std::min((tx + 1) * tile, record.width); ++x)
            n += record.count[record.index(x, y)];
    return n;
}

TEST(TileStats, DisabledByDefaultAndEmpty) {
    std::optional<Pipeline> p = make_pipeline({2, 32, 0});
    ASSERT_TRUE(p);
    EXPECT_FALSE(p->tile_stats_enabled());
    const TwoDraws scene(100, 70);
    const Frame f = render_fast(*p, 100, 70, scene, false);
    ASSERT_TRUE(f.status.ok()) << f.status.message();
    EXPECT_GT(f.stats.fragments_shaded, 0u);
    EXPECT_TRUE(p->tile_stats().empty());
    EXPECT_EQ(p->tile_columns(), 0);
    EXPECT_EQ(p->tile_rows(), 0);

    // Enabled, then disabled again: empty, and nothing is gathered by later draws.
    p->set_tile_stats_enabled(true);
    EXPECT_TRUE(p->tile_stats().empty());  // nothing drawn since
    (void)render_fast(*p, 100, 70, scene, false);
    EXPECT_FALSE(p->tile_stats().empty());
    p->set_tile_stats_enabled(false);
    EXPECT_TRUE(p->tile_stats().empty());
    (void)render_fast(*p, 100, 70, scene, false);
    EXPECT_TRUE(p->tile_stats().empty());
    EXPECT_EQ(p->tile_columns(), 0);
}

TEST(TileStats, EachTileCountsTheReferenceFragmentsOfItsRectangle) {
    const int w = 150, h = 97;  // tiles cut at the right and bottom edges
    const TwoDraws scene(w, h);
    const Frame reference = render_reference(w, h, scene, false);
    ASSERT_TRUE(reference.status.ok()) << reference.status.message();
    ASSERT_GT(reference.stats.fragments_shaded, 0u);
    for (const PipelineConfig& config : some_configs()) {
        SCOPED_TRACE(describe(config));
        std::optional<Pipeline> p = make_pipeline(config);
        ASSERT_TRUE(p);
        p->set_tile_stats_enabled(true);
        const Frame f = render_fast(*p, w, h, scene, false);
        ASSERT_TRUE(f.status.ok()) << f.status.message();
        const int tile = p->tile_size();
        ASSERT_EQ(p->tile_columns(), (w + tile - 1) / tile);
        ASSERT_EQ(p->tile_rows(), (h + tile - 1) / tile);
        const std::span<const TileStats> stats = p->tile_stats();
        ASSERT_EQ(stats.size(), size_t(p->tile_columns() * p->tile_rows()));

        uint64_t sum = 0;
        for (int ty = 0; ty < p->tile_rows(); ++ty) {
            for (int tx = 0; tx < p->tile_columns(); ++tx) {
                const TileStats& t = stats[size_t(ty * p->tile_columns() + tx)];
                EXPECT_EQ(t.fragments, reference_tile_count(reference.record, tx, ty, tile))
                    << "tile " << tx << "," << ty;
                EXPECT_TRUE(std::isfinite(t.raster_ms) && t.raster_ms >= 0.0);
                EXPECT_TRUE(std::isfinite(t.shade_ms) && t.shade_ms >= 0.0);
                sum += t.fragments;
            }
        }
        EXPECT_EQ(sum, f.stats.fragments_shaded);
        EXPECT_EQ(sum, p->counters().fragments_shaded);
        EXPECT_EQ(f.stats.fragments_shaded, reference.stats.fragments_shaded);
    }
}

TEST(TileStats, AccumulateOverDrawsToOneTargetAndResetWithTheCounters) {
    const int w = 90, h = 64;
    const TwoDraws scene(w, h);
    std::optional<Pipeline> p = make_pipeline({3, 16, 7});
    ASSERT_TRUE(p);
    p->set_tile_stats_enabled(true);
    Frame frame(w, h, false);
    Canvas<FastBackend> canvas{FastBackend{&*p}, frame};
    scene(canvas);
    const std::vector<TileStats> once(p->tile_stats().begin(), p->tile_stats().end());
    uint64_t first = frame.stats.fragments_shaded;
    ASSERT_GT(first, 0u);

    // The same draws again onto the cleared target: every tile's count doubles.
    frame.targets.depth.clear(1.0f);
    scene(canvas);
    ASSERT_EQ(p->tile_stats().size(), once.size());
    for (size_t i = 0; i < once.size(); ++i)
        EXPECT_EQ(p->tile_stats()[i].fragments, 2 * once[i].fragments) << "tile " << i;

    p->reset_counters();
    ASSERT_EQ(p->tile_stats().size(), once.size());
    for (const TileStats& t : p->tile_stats()) {
        EXPECT_EQ(t.fragments, 0u);
        EXPECT_EQ(t.raster_ms, 0.0);
        EXPECT_EQ(t.shade_ms, 0.0);
    }
}

TEST(TileStats, ADrawToAnotherTargetStartsThemOver) {
    std::optional<Pipeline> p = make_pipeline({2, 32, 0});
    ASSERT_TRUE(p);
    p->set_tile_stats_enabled(true);
    const TwoDraws big(200, 120), small(40, 30);
    const Frame a = render_fast(*p, 200, 120, big, false);
    EXPECT_EQ(p->tile_columns(), 7);
    EXPECT_EQ(p->tile_rows(), 4);
    const Frame b = render_fast(*p, 40, 30, small, false);
    ASSERT_EQ(p->tile_columns(), 2);
    ASSERT_EQ(p->tile_rows(), 1);
    uint64_t sum = 0;
    for (const TileStats& t : p->tile_stats()) sum += t.fragments;
    EXPECT_EQ(sum, b.stats.fragments_shaded);

    // Same size, other images: also a new target.
    const Frame c = render_fast(*p, 40, 30, small, false);
    sum = 0;
    for (const TileStats& t : p->tile_stats()) sum += t.fragments;
    EXPECT_EQ(sum, c.stats.fragments_shaded);
    EXPECT_EQ(p->counters().fragments_shaded,
              a.stats.fragments_shaded + b.stats.fragments_shaded + c.stats.fragments_shaded);
}

TEST(TileStats, GatheringThemLeavesThePictureUnchanged) {
    const int w = 128, h = 96;
    const TwoDraws scene(w, h);
    for (const PipelineConfig& config : some_configs()) {
        SCOPED_TRACE(describe(config));
        std::optional<Pipeline> off = make_pipeline(config), on = make_pipeline(config);
        ASSERT_TRUE(off && on);
        on->set_tile_stats_enabled(true);
        const Frame a = render_fast(*off, w, h, scene, false);
        const Frame b = render_fast(*on, w, h, scene, false);
        EXPECT_TRUE(images_match(a.targets, b.targets, kExact, "stats off", "stats on"));
        EXPECT_EQ(a.stats.fragments_shaded, b.stats.fragments_shaded);
        EXPECT_EQ(a.stats.fragments_discarded, b.stats.fragments_discarded);
    }
}

}  // namespace
}  // namespace tessera::test
