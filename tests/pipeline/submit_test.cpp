// Pipeline::submit and finish: recorded draws run together (consecutive draws to one target in
// one schedule, the next draw's batches beside the last tiles of the one before) and give the
// pictures and stats of the same draws made one at a time with draw(), which the rest of the
// suite holds to the reference. Also: a draw to another target waits for the draws before it;
// draw() and clear() with draws recorded run them first; bad arguments are refused at submit;
// a shader's exception reaches finish() and the pipeline goes on.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

constexpr int kW = 133, kH = 77;

// A scene of several draws with different shaders' settings and states to one target, a
// depth-only draw to a second one, then more draws to the first.
struct Scene {
    Mesh soup = soup_2d(3, kW, kH, 300);
    Mesh layers = soup_2d(4, kW, kH, 200, true, 1000);
    Mesh small = slivers(5, kW, kH, 400);
    SceneShader gradient, ids, lit;
    Scene() {
        ids.paint = Paint::id;
        lit.paint = Paint::lit;
    }
    // draw(shader, mesh, state, target) for each draw in order.
    template <class DrawFn>
    void each(Targets& a, Targets& b, DrawFn&& draw) {
        draw(gradient, soup, DrawState{}, a.framebuffer());
        draw(ids, small, last_face_wins(), a.framebuffer());
        draw(gradient, layers, DrawState{}, Framebuffer{nullptr, &b.depth});
        draw(lit, layers, DrawState{}, a.framebuffer());
        draw(ids, soup, last_face_wins(), a.framebuffer());
    }
};

TEST(Submit, RecordedDrawsGiveTheSequentialPicturesAndStats) {
    Scene scene;
    for (const PipelineConfig& config :
         {PipelineConfig{1, 64, 0}, PipelineConfig{2, 16, 0}, PipelineConfig{2, 8, 7},
          PipelineConfig{3, 32, 50}, PipelineConfig{4, 64, 1}}) {
        SCOPED_TRACE(describe(config));
        std::optional<Pipeline> p = make_pipeline(config);
        ASSERT_TRUE(p);
        Targets a(kW, kH), b(kW, kH), sa(kW, kH), sb(kW, kH);
        std::vector<DrawStats> expected;
        scene.each(a, b, drawing_with(*p, expected));
        scene.each(sa, sb, submitting_to(*p));
        EXPECT_EQ(p->pending_draws(), 5u);
        const Result<std::vector<DrawStats>> got = p->finish();
        ASSERT_TRUE(got.ok()) << got.status().message();
        EXPECT_EQ(p->pending_draws(), 0u);
        ASSERT_EQ(got->size(), expected.size());
        for (size_t d = 0; d < expected.size(); ++d)
            EXPECT_TRUE(stats_match(expected[d], (*got)[d])) << "draw " << d;
        EXPECT_TRUE(images_match(a, sa, kExact));
        EXPECT_TRUE(images_match(b, sb, kExact));
    }
}

// Hundreds of one-triangle draws in flight at once, each a batch of its own.
TEST(Submit, ManySmallDrawsInFlightKeepTheirOrder) {
    const Mesh soup = soup_2d(9, kW, kH, 400);
    for (int threads : {2, 3}) {
        std::optional<Pipeline> p = make_pipeline({threads, 16, 0});
        ASSERT_TRUE(p);
        SceneShader s;
        Targets one_by_one(kW, kH), recorded(kW, kH);
        const std::span<const SceneVertex> v(soup.vertices);
        const std::span<const uint32_t> all(soup.indices);
        for (size_t t = 0; t < soup.triangles(); ++t)
            ASSERT_TRUE(
                p->draw(s, v, all.subspan(3 * t, 3), last_face_wins(), one_by_one.framebuffer())
                    .ok());
        for (size_t t = 0; t < soup.triangles(); ++t)
            ASSERT_TRUE(
                p->submit(s, v, all.subspan(3 * t, 3), last_face_wins(), recorded.framebuffer())
                    .ok());
        const Result<std::vector<DrawStats>> r = p->finish();
        ASSERT_TRUE(r.ok()) << r.status().message();
        EXPECT_EQ(r->size(), soup.triangles());
        EXPECT_TRUE(images_match(one_by_one, recorded, kExact));
    }
}

TEST(Submit, DrawAndClearRunTheRecordedDrawsFirst) {
    const Mesh soup = soup_2d(21, kW, kH, 150);
    std::optional<Pipeline> p = make_pipeline({2, 32, 20});
    ASSERT_TRUE(p);
    SceneShader s;
    const std::span<const SceneVertex> v(soup.vertices);
    const std::span<const uint32_t> all(soup.indices);
    const std::span<const uint32_t> first = all.first(150), second = all.subspan(150);
    Targets expected(kW, kH), got(kW, kH);
    DrawStats stats_first, stats_second;
    {
        const Result<DrawStats> r1 = p->draw(s, v, first, DrawState{}, expected.framebuffer());
        const Result<DrawStats> r2 = p->draw(s, v, second, DrawState{}, expected.framebuffer());
        ASSERT_TRUE(r1.ok() && r2.ok());
        stats_first = *r1;
        stats_second = *r2;
    }
    ASSERT_TRUE(p->submit(s, v, first, DrawState{}, got.framebuffer()).ok());
    const Result<DrawStats> own = p->draw(s, v, second, DrawState{}, got.framebuffer());
    ASSERT_TRUE(own.ok());
    EXPECT_TRUE(stats_match(stats_second, *own));
    EXPECT_TRUE(images_match(expected, got, kExact));
    const Result<std::vector<DrawStats>> rest = p->finish();  // the recorded draw's stats
    ASSERT_TRUE(rest.ok());
    ASSERT_EQ(rest->size(), 1u);
    EXPECT_TRUE(stats_match(stats_first, rest->front()));

    // A clear after recorded draws comes after them: only the clear's values remain.
    ASSERT_TRUE(p->submit(s, v, all, DrawState{}, got.framebuffer()).ok());
    ASSERT_TRUE(p->clear(got.framebuffer(), vec4(0, 0, 1, 1), 0.5f).ok());
    EXPECT_EQ(p->pending_draws(), 0u);
    for (const Rgba8& c : got.color.pixels()) ASSERT_TRUE(c.b == 255 && c.r == 0);
    for (float d : got.depth.depths()) ASSERT_EQ(d, 0.5f);
    const Result<std::vector<DrawStats>> cleared = p->finish();
    ASSERT_TRUE(cleared.ok());
    EXPECT_EQ(cleared->size(), 1u);
}

TEST(Submit, BadArgumentsAreRefusedAtSubmitAndNothingIsRecorded) {
    std::optional<Pipeline> p = make_pipeline({2, 64, 0});
    ASSERT_TRUE(p);
    const Mesh soup = soup_2d(2, kW, kH, 10);
    SceneShader s;
    Targets t(kW, kH);
    const std::vector<uint32_t> out_of_range = {0, 1, 99999};
    const Status bad =
        p->submit(s, std::span<const SceneVertex>(soup.vertices),
                  std::span<const uint32_t>(out_of_range), DrawState{}, t.framebuffer());
    EXPECT_EQ(bad.code(), ErrorCode::out_of_range);
    const Status no_target =
        p->submit(s, std::span<const SceneVertex>(soup.vertices),
                  std::span<const uint32_t>(soup.indices), DrawState{}, Framebuffer{});
    EXPECT_EQ(no_target.code(), ErrorCode::invalid_argument);
    EXPECT_EQ(p->pending_draws(), 0u);
    const Result<std::vector<DrawStats>> none = p->finish();
    ASSERT_TRUE(none.ok());
    EXPECT_TRUE(none->empty());
}

// With the draws run at finish() and flushed to the submission thread (the draw after the
// failing one flushed on its own, after the failure).
TEST(Submit, AShadersExceptionReachesFinishAndThePipelineGoesOn) {
    const Mesh soup = soup_2d(31, kW, kH, 200);
    const std::span<const SceneVertex> v(soup.vertices);
    const std::span<const uint32_t> i(soup.indices);
    SceneShader good;
    ThrowingShader bad;
    Targets expected(kW, kH);
    std::optional<Pipeline> fresh = make_pipeline({1, 64, 0});
    ASSERT_TRUE(fresh->draw(good, v, i, DrawState{}, expected.framebuffer()).ok());
    for (bool flush : {false, true}) {
        for (int threads : {1, 2, 4}) {
            SCOPED_TRACE(std::to_string(threads) + (flush ? " threads, flushed" : " threads"));
            std::optional<Pipeline> p = make_pipeline({threads, 16, 30});
            ASSERT_TRUE(p);
            Targets t(kW, kH);
            ASSERT_TRUE(p->submit(good, v, i, DrawState{}, t.framebuffer()).ok());
            ASSERT_TRUE(p->submit(bad, v, i, last_face_wins(), t.framebuffer()).ok());
            if (flush) p->flush();
            ASSERT_TRUE(p->submit(good, v, i, DrawState{}, t.framebuffer()).ok());
            if (flush) p->flush();
            try {
                (void)p->finish();
                ADD_FAILURE() << "finish() did not rethrow the shader's exception";
            } catch (const std::runtime_error& e) {
                EXPECT_STREQ(e.what(), "fragment failed");
            }
            EXPECT_EQ(p->pending_draws(), 0u);
            Targets again(kW, kH);
            ASSERT_TRUE(p->submit(good, v, i, DrawState{}, again.framebuffer()).ok());
            if (flush) p->flush();
            const Result<std::vector<DrawStats>> r = p->finish();
            ASSERT_TRUE(r.ok());
            EXPECT_EQ(r->size(), 1u);
            EXPECT_TRUE(images_match(expected, again, kExact));
        }
    }
}

}  // namespace
}  // namespace tessera::test
