// Pipeline::flush: recorded commands run on the pipeline's submission thread while the caller
// goes on, and give the pictures and stats of the same commands made one at a time (draw(),
// which the rest of the suite holds to the reference). Also: a render-to-texture pass is done
// before the draw that samples it and not overwritten before that draw ran; destroying, moving
// or reallocating a target or a texture that pending work uses waits for that work; a shader's
// debug builds refuse a draw whose vertices changed after submit. (A shader's exception in
// background work: submit_test.cpp.)
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"
#include "tessera/texture.h"

namespace tessera::test {
namespace {

constexpr int kW = 121, kH = 83;

// True once the pipeline has done every flushed draw, polled without finish(): the work ran
// without the caller taking part. Fails after 60 s.
bool done_without_the_caller(const Pipeline& p) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (p.pending_draws() != 0) {
        if (std::chrono::steady_clock::now() > give_up) return false;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return true;
}

using DrawFn =
    std::function<void(const SceneShader&, const Mesh&, const DrawState&, const Framebuffer&)>;

// Draws and clears to two targets, as a frame with a shadow pass would have them.
struct Frame {
    Mesh soup = soup_2d(41, kW, kH, 300);
    Mesh layers = soup_2d(42, kW, kH, 200, true, 1000);
    SceneShader gradient, ids;
    Frame() { ids.paint = Paint::id; }
    void each(Targets& a, Targets& b, const DrawFn& draw,
              const std::function<void(const Framebuffer&, vec4, float)>& clear) {
        clear(a.framebuffer(), vec4(0.1f, 0.2f, 0.3f, 1), 1.0f);
        draw(gradient, soup, DrawState{}, a.framebuffer());
        draw(gradient, layers, DrawState{}, Framebuffer{nullptr, &b.depth});
        draw(ids, layers, last_face_wins(), a.framebuffer());
        clear(Framebuffer{nullptr, &b.depth}, vec4(0, 0, 0, 0), 0.25f);
        draw(ids, soup, DrawState{}, b.framebuffer());
    }
};

TEST(Background, FlushedCommandsRunWithoutTheCallerAndMatchDrawsMadeOneByOne) {
    Frame frame;
    for (const PipelineConfig& config : {PipelineConfig{1, 64, 0}, PipelineConfig{2, 16, 0},
                                         PipelineConfig{2, 8, 9}, PipelineConfig{3, 32, 0}}) {
        SCOPED_TRACE(describe(config));
        std::optional<Pipeline> p = make_pipeline(config);
        ASSERT_TRUE(p);
        Targets a(kW, kH), b(kW, kH), got_a(kW, kH), got_b(kW, kH);
        std::vector<DrawStats> expected;
        frame.each(a, b, drawing_with(*p, expected), [&](const Framebuffer& t, vec4 c, float d) {
            ASSERT_TRUE(p->clear(t, c, d).ok());
        });
        (void)p->finish();
        frame.each(got_a, got_b, submitting_to(*p), [&](const Framebuffer& t, vec4 c, float d) {
            ASSERT_TRUE(p->submit_clear(t, c, d).ok());
        });
        EXPECT_EQ(p->pending_draws(), expected.size());
        p->flush();
        ASSERT_TRUE(done_without_the_caller(*p));
        const Result<std::vector<DrawStats>> r = p->finish();
        ASSERT_TRUE(r.ok()) << r.status().message();
        ASSERT_EQ(r->size(), expected.size());
        for (size_t i = 0; i < expected.size(); ++i)
            EXPECT_TRUE(stats_match(expected[i], (*r)[i])) << "draw " << i;
        EXPECT_TRUE(images_match(a, got_a, kExact));
        EXPECT_TRUE(images_match(b, got_b, kExact));
    }
}

// Flushes while earlier flushed work still runs, and a draw() and a clear() behind them.
TEST(Background, FlushesQueueBehindEachOtherAndSynchronousCallsWaitForThem) {
    const Mesh soup = soup_2d(43, kW, kH, 600);
    const std::span<const SceneVertex> v(soup.vertices);
    const std::span<const uint32_t> all(soup.indices);
    SceneShader s;
    std::optional<Pipeline> reference_order = make_pipeline({1, 64, 0});
    std::optional<Pipeline> p = make_pipeline({2, 16, 0});
    ASSERT_TRUE(reference_order && p);
    Targets expected(kW, kH), got(kW, kH);
    std::vector<DrawStats> expected_stats;
    for (size_t t = 0; t < soup.triangles(); t += 7) {
        const auto part = all.subspan(3 * t, 3 * std::min<size_t>(7, soup.triangles() - t));
        const Result<DrawStats> r =
            reference_order->draw(s, v, part, last_face_wins(), expected.framebuffer());
        ASSERT_TRUE(r.ok());
        expected_stats.push_back(*r);
        ASSERT_TRUE(p->submit(s, v, part, last_face_wins(), got.framebuffer()).ok());
        if ((t / 7) % 10 == 9) p->flush();
    }
    p->flush();
    // A draw() behind the flushed work returns its own stats; the others wait for finish().
    const Result<DrawStats> own = p->draw(s, v, all.first(30), DrawState{}, got.framebuffer());
    const Result<DrawStats> own_expected =
        reference_order->draw(s, v, all.first(30), DrawState{}, expected.framebuffer());
    ASSERT_TRUE(own.ok() && own_expected.ok());
    EXPECT_TRUE(stats_match(*own_expected, *own));
    EXPECT_TRUE(images_match(expected, got, kExact));
    const Result<std::vector<DrawStats>> r = p->finish();
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->size(), expected_stats.size());
    for (size_t i = 0; i < expected_stats.size(); ++i)
        ASSERT_TRUE(stats_match(expected_stats[i], (*r)[i])) << "draw " << i;
    // clear() behind flushed work clears after it.
    ASSERT_TRUE(p->submit(s, v, all, DrawState{}, got.framebuffer()).ok());
    p->flush();
    ASSERT_TRUE(p->clear(got.framebuffer(), vec4(1, 0, 0, 1), 0.75f).ok());
    for (const Rgba8& c : got.color.pixels()) ASSERT_TRUE(c.r == 255 && c.g == 0 && c.b == 0);
    for (float d : got.depth.depths()) ASSERT_EQ(d, 0.75f);
    EXPECT_EQ(p->finish()->size(), 1u);
}

// Samples the colour of the texel under the pixel (a copy when the sizes agree).
struct CopyShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 6;
    TextureView source;
    VertexOutput<6> vertex(const Vertex& v) const { return {v.position, v.attr}; }
    template <int N>
    void fragment(const FragmentInput<N, 6>& in, FragmentOutput<N>& out) const {
        const Int<N> x = truncate_to_int(in.position.x), y = truncate_to_int(in.position.y);
        out.color = fetch<N>(source, 0, x, y);
    }
};

// A clip-space quad over the whole target.
Mesh full_screen() {
    Mesh m;
    for (vec2 c : {vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, 1)})
        m.vertices.push_back(SceneVertex{vec4(c.x, c.y, 0, 1), {}});
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

TEST(Background, ARenderToTexturePassIsDoneBeforeTheDrawThatSamplesIt) {
    const Mesh first = soup_2d(44, kW, kH, 250), second = soup_2d(45, kW, kH, 250);
    const Mesh quad = full_screen();
    SceneShader ids;
    ids.paint = Paint::id;
    DrawState copy_state;
    copy_state.depth_func = DepthFunc::always;
    for (bool flush : {false, true}) {
        for (const PipelineConfig& config : {PipelineConfig{2, 16, 0}, PipelineConfig{3, 64, 40}}) {
            SCOPED_TRACE(describe(config) + (flush ? " flushed" : " at finish"));
            std::optional<Pipeline> p = make_pipeline(config);
            ASSERT_TRUE(p);
            // texture <- first; copy <- texture; texture <- second, all in one submission.
            Targets texture(kW, kH), copy(kW, kH);
            CopyShader copier;
            copier.source = texture.color.as_texture();
            auto submit = [&](const auto& shader, const Mesh& m, const DrawState& st, Targets& t) {
                ASSERT_TRUE(p->submit(shader, std::span<const SceneVertex>(m.vertices),
                                      std::span<const uint32_t>(m.indices), st, t.framebuffer())
                                .ok());
            };
            submit(ids, first, DrawState{}, texture);
            submit(copier, quad, copy_state, copy);
            submit(ids, second, DrawState{}, texture);
            if (flush) p->flush();
            ASSERT_TRUE(p->finish().ok());

            // Expected: the first pass alone, then both, drawn one at a time.
            Targets after_first(kW, kH), after_both(kW, kH);
            std::optional<Pipeline> q = make_pipeline({1, 64, 0});
            for (Targets* t : {&after_first, &after_both})
                ASSERT_TRUE(q->draw(ids, std::span<const SceneVertex>(first.vertices),
                                    std::span<const uint32_t>(first.indices), DrawState{},
                                    t->framebuffer())
                                .ok());
            ASSERT_TRUE(q->draw(ids, std::span<const SceneVertex>(second.vertices),
                                std::span<const uint32_t>(second.indices), DrawState{},
                                after_both.framebuffer())
                            .ok());
            EXPECT_TRUE(images_match(after_both, texture, kExact));
            for (int y = 0; y < kH; ++y)
                for (int x = 0; x < kW; ++x)
                    ASSERT_EQ(copy.color.at(x, y), after_first.color.at(x, y))
                        << "at " << x << "," << y;
        }
    }
}

// Destroying a target, moving it away or assigning to it, or destroying a texture a pending
// draw samples, waits for the work (recorded work is started): never a write or read of freed
// memory (AddressSanitizer's run checks that), and the pictures are those of finished draws.
TEST(Background, ResourcesThatPendingWorkUsesWaitForItBeforeTheyGo) {
    const Mesh soup = soup_2d(46, kW, kH, 400);
    const std::span<const SceneVertex> v(soup.vertices);
    const std::span<const uint32_t> i(soup.indices);
    SceneShader s;
    Targets expected(kW, kH);
    {
        std::optional<Pipeline> q = make_pipeline({1, 64, 0});
        ASSERT_TRUE(q->draw(s, v, i, DrawState{}, expected.framebuffer()).ok());
    }
    for (bool flush : {false, true}) {
        SCOPED_TRACE(flush ? "flushed" : "recorded");
        std::optional<Pipeline> p = make_pipeline({2, 16, 0});
        ASSERT_TRUE(p);
        // Destroyed.
        auto doomed = std::make_unique<Targets>(kW, kH);
        ASSERT_TRUE(p->submit(s, v, i, DrawState{}, doomed->framebuffer()).ok());
        if (flush) p->flush();
        doomed.reset();
        EXPECT_EQ(p->pending_draws(), 0u);
        // Moved away: the draw wrote the image before it moved.
        Targets source(kW, kH);
        ASSERT_TRUE(p->submit(s, v, i, DrawState{}, source.framebuffer()).ok());
        if (flush) p->flush();
        Targets moved(1, 1);
        moved.color = std::move(source.color);
        moved.depth = std::move(source.depth);
        moved.stencil = std::move(source.stencil);
        EXPECT_EQ(p->pending_draws(), 0u);
        EXPECT_TRUE(images_match(expected, moved, kExact));
        EXPECT_TRUE(source.color.empty() && source.color.width() == 0);
        // Assigned to.
        Targets overwritten(kW, kH);
        ASSERT_TRUE(p->submit(s, v, i, DrawState{}, overwritten.framebuffer()).ok());
        if (flush) p->flush();
        overwritten.color = ColorImage::create(3, 3).value();
        EXPECT_EQ(p->pending_draws(), 0u);
        // A sampled texture destroyed.
        auto texture = std::make_unique<Texture>(
            Texture::from_image(expected.color, /*build_mips=*/false).value());
        CopyShader copier;
        copier.source = texture->view();
        const Mesh quad = full_screen();
        Targets copy(kW, kH);
        DrawState always;
        always.depth_func = DepthFunc::always;
        ASSERT_TRUE(p->submit(copier, std::span<const SceneVertex>(quad.vertices),
                              std::span<const uint32_t>(quad.indices), always, copy.framebuffer())
                        .ok());
        if (flush) p->flush();
        texture.reset();
        EXPECT_EQ(p->pending_draws(), 0u);
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x)
                ASSERT_EQ(copy.color.at(x, y), expected.color.at(x, y)) << x << "," << y;
        const Result<std::vector<DrawStats>> r = p->finish();
        ASSERT_TRUE(r.ok());
        EXPECT_EQ(r->size(), 4u);
    }
}

// A recorded clear followed by draws to its target: every pixel is cleared, those no draw
// touches too, and also when a draw after it fails.
TEST(Background, ARecordedClearIsDoneWholeWhateverTheDrawsAfterItTouch) {
    Mesh corner;  // one small triangle near the top-left corner
    for (vec2 c : {vec2(-0.95f, 0.95f), vec2(-0.9f, 0.95f), vec2(-0.95f, 0.9f)})
        corner.vertices.push_back(SceneVertex{vec4(c.x, c.y, 0, 1), {}});
    corner.indices = {0, 2, 1};
    const std::span<const SceneVertex> v(corner.vertices);
    const std::span<const uint32_t> i(corner.indices);
    const Rgba8 cleared = to_rgba8(vec4(0.25f, 0.5f, 0.75f, 1));
    SceneShader good;
    ThrowingShader bad;
    for (const PipelineConfig& config : {PipelineConfig{1, 16, 0}, PipelineConfig{2, 8, 0}}) {
        SCOPED_TRACE(describe(config));
        std::optional<Pipeline> p = make_pipeline(config);
        ASSERT_TRUE(p);
        Targets expected(kW, kH), got(kW, kH), failed(kW, kH);
        ASSERT_TRUE(p->clear(expected.framebuffer(), vec4(0.25f, 0.5f, 0.75f, 1), 0.75f).ok());
        ASSERT_TRUE(p->draw(good, v, i, DrawState{}, expected.framebuffer()).ok());
        int touched = 0;
        for (const Rgba8& c : expected.color.pixels()) touched += !(c == cleared);
        ASSERT_GT(touched, 0);
        ASSERT_LT(touched, 40);
        ASSERT_TRUE(p->submit_clear(got.framebuffer(), vec4(0.25f, 0.5f, 0.75f, 1), 0.75f).ok());
        ASSERT_TRUE(p->submit(good, v, i, DrawState{}, got.framebuffer()).ok());
        p->flush();
        ASSERT_TRUE(p->finish().ok());
        EXPECT_TRUE(images_match(expected, got, kExact));

        ASSERT_TRUE(p->submit_clear(failed.framebuffer(), vec4(0.25f, 0.5f, 0.75f, 1), 0.75f).ok());
        ASSERT_TRUE(p->submit(bad, v, i, DrawState{}, failed.framebuffer()).ok());
        EXPECT_THROW((void)p->finish(), std::runtime_error);
        for (const Rgba8& c : failed.color.pixels()) ASSERT_EQ(c, cleared);
        for (float d : failed.depth.depths()) ASSERT_EQ(d, 0.75f);
    }
}

// A pipeline destroyed with flushed work waits for it; recorded work is dropped.
TEST(Background, APipelineDestroyedWithWorkInFlightWaitsForIt) {
    const Mesh soup = soup_2d(48, kW, kH, 300);
    SceneShader s;
    Targets expected(kW, kH), flushed(kW, kH), recorded(kW, kH);
    {
        std::optional<Pipeline> q = make_pipeline({1, 64, 0});
        ASSERT_TRUE(q->draw(s, std::span<const SceneVertex>(soup.vertices),
                            std::span<const uint32_t>(soup.indices), DrawState{},
                            expected.framebuffer())
                        .ok());
    }
    {
        std::optional<Pipeline> p = make_pipeline({2, 16, 0});
        ASSERT_TRUE(p->submit(s, std::span<const SceneVertex>(soup.vertices),
                              std::span<const uint32_t>(soup.indices), DrawState{},
                              flushed.framebuffer())
                        .ok());
        p->flush();
        ASSERT_TRUE(p->submit(s, std::span<const SceneVertex>(soup.vertices),
                              std::span<const uint32_t>(soup.indices), DrawState{},
                              recorded.framebuffer())
                        .ok());
    }
    EXPECT_TRUE(images_match(expected, flushed, kExact));
    for (const Rgba8& c : recorded.color.pixels()) ASSERT_EQ(c, (Rgba8{0, 0, 0, 0}));
}

TEST(Background, ChangedVerticesAreRefusedAtFinishInDebugBuilds) {
#ifdef NDEBUG
    GTEST_SKIP() << "the check is made in debug builds (the sanitizer runs' are)";
#else
    Mesh soup = soup_2d(49, kW, kH, 100);
    SceneShader s;
    std::optional<Pipeline> p = make_pipeline({2, 16, 0});
    ASSERT_TRUE(p);
    Targets t(kW, kH);
    ASSERT_TRUE(p->submit(s, std::span<const SceneVertex>(soup.vertices),
                          std::span<const uint32_t>(soup.indices), DrawState{}, t.framebuffer())
                    .ok());
    ASSERT_TRUE(p->submit(s, std::span<const SceneVertex>(soup.vertices),
                          std::span<const uint32_t>(soup.indices), DrawState{}, t.framebuffer())
                    .ok());
    soup.vertices[7].position.x += 1.0f;
    const Result<std::vector<DrawStats>> r = p->finish();
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::invalid_argument);
    EXPECT_NE(r.status().message().find("submitted draw 0 changed"), std::string::npos)
        << r.status().message();
    for (const Rgba8& c : t.color.pixels()) ASSERT_EQ(c, (Rgba8{0, 0, 0, 0}));
    // Indices too.
    ASSERT_TRUE(p->submit(s, std::span<const SceneVertex>(soup.vertices),
                          std::span<const uint32_t>(soup.indices), DrawState{}, t.framebuffer())
                    .ok());
    std::swap(soup.indices[0], soup.indices[1]);
    EXPECT_FALSE(p->finish().ok());
#endif
}

}  // namespace
}  // namespace tessera::test
