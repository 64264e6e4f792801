// PipelineConfig::memory_budget_bytes and allocation failure: a draw whose buffers would exceed
// the budget is refused before allocating and draws nothing; one whose geometry grows the
// buffers past it stops before shading; the automatic batch shrinks to fit; the buffers a draw
// sizes up front are exactly what required_memory_bytes says; a real allocation failure (a
// child process with little address space) is reported as out_of_memory.
#include <gtest/gtest.h>

#include <string>

#include "pipeline/compare.h"
#include "pipeline/pipeline_context.h"  // kCoverageSegmentBytes
#include "pipeline/scenes.h"
#include "texture/address_space_limit.h"

namespace tessera::test {
namespace {

struct Picture {
    std::vector<Rgba8> color;
    std::vector<float> depth;
    bool operator==(const Picture&) const = default;
};

Picture picture_of(const Targets& t) {
    return {{t.color.pixels().begin(), t.color.pixels().end()},
            {t.depth.depths().begin(), t.depth.depths().end()}};
}

Result<DrawStats> draw_mesh(Pipeline& p, const Mesh& m, Targets& t,
                            const DrawState& state = DrawState{}) {
    SceneShader shader;
    return p.draw(shader, std::span<const SceneVertex>(m.vertices),
                  std::span<const uint32_t>(m.indices), state, t.framebuffer());
}

// Everything back-facing under CullMode::back: the draw sizes its buffers and grows none.
Mesh culled_mesh(int count) {
    Mesh m;
    std::mt19937 rng(5);
    for (int i = 0; i < count; ++i)
        m.add_triangle({-0.5f, -0.5f, 0, 1}, {0, 0.5f, 0, 1}, {0.5f, -0.5f, 0, 1}, uint32_t(i),
                       rng);
    return m;
}
DrawState cull_back() {
    DrawState s;
    s.cull = CullMode::back;
    return s;
}

size_t required(const Pipeline& p, int w, int h, size_t triangles) {
    Result<size_t> r = p.required_memory_bytes<SceneShader>(w, h, triangles);
    EXPECT_TRUE(r.ok()) << r.status().message();
    return r.ok() ? *r : 0;
}

bool names(const Status& s, size_t bytes) {
    return s.message().find(std::to_string(bytes)) != std::string::npos;
}

TEST(MemoryBudget, CreateRefusesABudgetTooSmallForAnyDraw) {
    for (int threads : {1, 4}) {
        Result<Pipeline> tiny = Pipeline::create({threads, 64, 0, 1000});
        ASSERT_FALSE(tiny.ok());
        EXPECT_EQ(tiny.status().code(), ErrorCode::invalid_argument);
        EXPECT_NE(tiny.status().message().find("1000"), std::string::npos)
            << tiny.status().message();
        EXPECT_TRUE(Pipeline::create({threads, 64, 0, 0}).ok());        // no limit
        EXPECT_TRUE(Pipeline::create({threads, 64, 0, 1 << 20}).ok());  // a megabyte is plenty
    }
}

TEST(MemoryBudget, RequiredBytesAreExactlyWhatADrawSizesUpFront) {
    for (PipelineConfig c : {PipelineConfig{1, 64, 0}, PipelineConfig{3, 16, 100},
                             PipelineConfig{4, 32, 7}, PipelineConfig{2, 8, 0}}) {
        for (bool stats : {false, true}) {
            SCOPED_TRACE(describe(c) + (stats ? " with tile stats" : ""));
            std::optional<Pipeline> p = make_pipeline(c);
            ASSERT_TRUE(p);
            p->set_tile_stats_enabled(stats);
            const int w = 150, h = 70;
            const Mesh m = culled_mesh(250);
            const size_t need = required(*p, w, h, m.triangles());
            Targets t(w, h);
            const Result<DrawStats> culled = draw_mesh(*p, m, t, cull_back());
            ASSERT_TRUE(culled.ok()) << culled.status().message();
            ASSERT_EQ(culled->triangles_culled, m.triangles());
            EXPECT_EQ(p->internal_memory_bytes(), need);
            // Visible geometry grows bins and masks beyond the plan, never below it.
            const Mesh visible = soup_2d(9, w, h, 250);
            ASSERT_TRUE(draw_mesh(*p, visible, t).ok());
            EXPECT_GT(p->internal_memory_bytes(), need);
        }
    }
    // The plan scales with what the draw needs: a larger target, more triangles per batch.
    std::optional<Pipeline> p = make_pipeline({2, 16, 1000});
    ASSERT_TRUE(p);
    EXPECT_LT(required(*p, 64, 64, 10), required(*p, 512, 512, 10));
    EXPECT_LT(required(*p, 64, 64, 10), required(*p, 64, 64, 500));
    // One batch's worth, and with several (they overlap) one per batch up to four.
    EXPECT_LT(required(*p, 64, 64, 1000), required(*p, 64, 64, 1001));
    EXPECT_LT(required(*p, 64, 64, 1001), required(*p, 64, 64, 3001));
    EXPECT_EQ(required(*p, 64, 64, 3001), required(*p, 64, 64, 100000));
    EXPECT_FALSE(p->required_memory_bytes<SceneShader>(0, 64, 1).ok());
    EXPECT_FALSE(p->required_memory_bytes<SceneShader>(64, kMaxImageSize + 1, 1).ok());
}

TEST(MemoryBudget, ADrawOverTheBudgetIsRefusedBeforeAllocatingAndDrawsNothing) {
    const int w = 200, h = 120;
    // Enough triangles that the faces reserved for them outweigh the coverage segments (96 KiB
    // per worker) a smaller draw then takes within the same budget.
    const Mesh m = soup_2d(2, w, h, 1500);
    for (PipelineConfig c : {PipelineConfig{1, 16, 2000}, PipelineConfig{3, 64, 2000}}) {
        SCOPED_TRACE(describe(c));
        std::optional<Pipeline> open = make_pipeline(c);
        ASSERT_TRUE(open);
        const size_t need = required(*open, w, h, m.triangles());

        c.memory_budget_bytes = need - 1;
        std::optional<Pipeline> tight = make_pipeline(c);
        ASSERT_TRUE(tight);
        EXPECT_EQ(required(*tight, w, h, m.triangles()), need);  // an explicit batch stays
        Targets t(w, h);
        t.color.clear(Rgba8{1, 2, 3, 4});
        const Picture before = picture_of(t);
        const Result<DrawStats> r = draw_mesh(*tight, m, t);
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.status().code(), ErrorCode::out_of_memory);
        EXPECT_TRUE(names(r.status(), need) && names(r.status(), need - 1)) << r.status().message();
        EXPECT_TRUE(picture_of(t) == before);
        EXPECT_EQ(tight->internal_memory_bytes(), 0u);  // refused before allocating anything

        // Still usable: a smaller draw (fewer faces reserved) fits the same budget and draws
        // what an unconstrained pipeline draws.
        const Mesh few = soup_2d(3, w, h, 4);
        Targets expected(w, h), got(w, h);
        ASSERT_TRUE(draw_mesh(*open, few, expected).ok());
        const Result<DrawStats> small = draw_mesh(*tight, few, got);
        ASSERT_TRUE(small.ok()) << small.status().message();
        EXPECT_TRUE(picture_of(got) == picture_of(expected));
        EXPECT_LE(tight->internal_memory_bytes(), need - 1);

        // Exactly the need: accepted (the culled draw grows nothing past the plan).
        c.memory_budget_bytes = need;
        std::optional<Pipeline> exact = make_pipeline(c);
        ASSERT_TRUE(exact);
        const Mesh culled = culled_mesh(int(m.triangles()));
        EXPECT_TRUE(draw_mesh(*exact, culled, t, cull_back()).ok());
        EXPECT_EQ(exact->internal_memory_bytes(), need);
    }
}

// The buffers that grow with the geometry: measured after an unconstrained draw (one thread,
// one batch, so that the growth is deterministic), a budget one byte short stops the draw
// before shading, and the measured bytes suffice.
TEST(MemoryBudget, GeometryThatGrowsTheBuffersPastTheBudgetStopsBeforeShading) {
    const int w = 256, h = 192;
    const Mesh m = soup_2d(4, w, h, 400);
    for (int tile : {8, 64}) {
        SCOPED_TRACE(tile);
        PipelineConfig c{1, tile, 1000};
        std::optional<Pipeline> open = make_pipeline(c);
        ASSERT_TRUE(open);
        Targets expected(w, h);
        ASSERT_TRUE(draw_mesh(*open, m, expected).ok());
        const size_t measured = open->internal_memory_bytes();
        ASSERT_GT(measured, required(*open, w, h, m.triangles()));

        c.memory_budget_bytes = measured;
        std::optional<Pipeline> enough = make_pipeline(c);
        ASSERT_TRUE(enough);
        Targets got(w, h);
        const Result<DrawStats> ok = draw_mesh(*enough, m, got);
        ASSERT_TRUE(ok.ok()) << ok.status().message();
        EXPECT_TRUE(picture_of(got) == picture_of(expected));

        c.memory_budget_bytes = measured - 1;
        std::optional<Pipeline> short_one = make_pipeline(c);
        ASSERT_TRUE(short_one);
        Targets untouched(w, h);
        const Picture before = picture_of(untouched);
        const Result<DrawStats> r = draw_mesh(*short_one, m, untouched);
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.status().code(), ErrorCode::out_of_memory);
        EXPECT_TRUE(names(r.status(), measured - 1)) << r.status().message();
        EXPECT_TRUE(picture_of(untouched) == before);
        EXPECT_LE(short_one->internal_memory_bytes(), measured - 1);  // released
        // And the pipeline goes on: the same draw in halves fits (fewer masks at once).
        const size_t half = m.indices.size() / 6 * 3;
        SceneShader shader;
        const std::span<const SceneVertex> v(m.vertices);
        const std::span<const uint32_t> all(m.indices);
        Targets halves(w, h);
        ASSERT_TRUE(
            short_one->draw(shader, v, all.first(half), DrawState{}, halves.framebuffer()).ok());
        ASSERT_TRUE(
            short_one->draw(shader, v, all.subspan(half), DrawState{}, halves.framebuffer()).ok());
        EXPECT_TRUE(picture_of(halves) == picture_of(expected));
    }
}

TEST(MemoryBudget, TheAutomaticBatchShrinksToFitAndTheExplicitOneIsRefused) {
    const int w = 96, h = 64;
    const Mesh m = jittered_grid(6, w, h, 40, 30);  // 2400 small triangles
    const int threads = 2;
    std::optional<Pipeline> open = make_pipeline({threads, 32, 0});
    ASSERT_TRUE(open);
    Targets expected(w, h);
    ASSERT_TRUE(draw_mesh(*open, m, expected).ok());
    const size_t automatic = size_t(open->batch_triangles());

    // The documented rule: half of what the budget leaves after the fixed buffers (the plan of
    // a draw of no triangles) and one coverage segment per worker.
    const size_t fixed = required(*open, w, h, 0);
    const size_t per_triangle = required(*open, w, h, 1) - fixed;
    const size_t segment = detail::kCoverageSegmentBytes;
    const size_t target_batch = 300;
    ASSERT_LT(target_batch, automatic);
    const size_t budget = fixed + threads * segment * 3 + 2 * per_triangle * target_batch;
    const size_t expected_batch = (budget - fixed - threads * segment) / 2 / per_triangle;
    ASSERT_LT(expected_batch, automatic);

    std::optional<Pipeline> fitted = make_pipeline({threads, 32, 0, budget});
    ASSERT_TRUE(fitted);
    Targets got(w, h);
    const Result<DrawStats> r = draw_mesh(*fitted, m, got);
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(size_t(fitted->batch_triangles()), expected_batch);
    EXPECT_GT(fitted->counters().batches, 1u);
    EXPECT_TRUE(picture_of(got) == picture_of(expected));
    EXPECT_LE(fitted->internal_memory_bytes(), budget);

    // An explicit batch that cannot fit is refused, but only for draws long enough to need it.
    std::optional<Pipeline> explicit_batch = make_pipeline({threads, 32, 100000, budget});
    ASSERT_TRUE(explicit_batch);
    Targets refused(w, h);
    const Mesh longer = jittered_grid(6, w, h, 80, 60);
    ASSERT_GT(required(*explicit_batch, w, h, longer.triangles()), budget);
    const Result<DrawStats> too_big = draw_mesh(*explicit_batch, longer, refused);
    ASSERT_FALSE(too_big.ok());
    EXPECT_EQ(too_big.status().code(), ErrorCode::out_of_memory);
    EXPECT_TRUE(picture_of(refused) == picture_of(Targets(w, h)));
    EXPECT_TRUE(draw_mesh(*explicit_batch, soup_2d(1, w, h, 50), refused).ok());

    // A target whose tile grid alone exceeds the budget is refused whatever the batch.
    Targets large(512, 512);
    std::optional<Pipeline> small_budget = make_pipeline({threads, 8, 0, fixed * 2});
    ASSERT_TRUE(small_budget);
    const Result<DrawStats> grid = draw_mesh(*small_budget, soup_2d(1, 512, 512, 3), large);
    EXPECT_EQ(grid.status().code(), ErrorCode::out_of_memory) << grid.status().message();
}

// The real thing: with little address space left, a draw whose buffers cannot be allocated
// reports out_of_memory, and the pipeline then draws a small scene correctly.
TEST(AllocationFailure, ADrawThatCannotAllocateReportsOutOfMemoryAndThePipelineGoesOn) {
    TESSERA_SKIP_UNDER_SANITIZERS();
    for (int threads : {1, 3}) {
        SCOPED_TRACE(threads);
        // The largest batch, 2^21 triangles, reserves about 2^21 x (face + shading) bytes: half a
        // GiB, three times the child's margin. The margin is wider than a malloc arena's
        // reservation (64 MiB of address space, 128 transiently), should a thread of the child
        // make one despite expect_in_limited_child's M_ARENA_MAX.
        const size_t margin = size_t(160) << 20;
        const PipelineConfig config{threads, 64, 1 << 21};
        const std::vector<uint32_t> indices(size_t(3) << 21, 0);  // 2^21 degenerate triangles
        const Mesh small = soup_2d(7, 64, 64, 30);
        Targets expected(64, 64), t(64, 64);
        {
            std::optional<Pipeline> open = make_pipeline(config);
            ASSERT_TRUE(open);
            ASSERT_TRUE(draw_mesh(*open, small, expected).ok());
            ASSERT_GT(required(*open, 64, 64, indices.size() / 3), 3 * margin);
        }
        expect_in_limited_child(margin, [&]() -> std::string {
            // Made in the child: a forked child has none of its parent's pool threads.
            Result<Pipeline> p = Pipeline::create(config);
            if (!p.ok()) return "create: " + p.status().message();
            SceneShader shader;
            const Result<DrawStats> r =
                p->draw(shader, std::span<const SceneVertex>(small.vertices),
                        std::span<const uint32_t>(indices), DrawState{}, t.framebuffer());
            if (r.ok()) return "the draw succeeded under the limit";
            if (r.status().code() != ErrorCode::out_of_memory) return r.status().message();
            if (p->internal_memory_bytes() > (8u << 20))
                return "the buffers were not released: " +
                       std::to_string(p->internal_memory_bytes());
            Targets again(64, 64);
            const Result<DrawStats> next = draw_mesh(*p, small, again);
            if (!next.ok()) return "the next draw failed: " + next.status().message();
            if (!(picture_of(again) == picture_of(expected))) return "the next draw differs";
            return "";
        });
    }
}

}  // namespace
}  // namespace tessera::test
