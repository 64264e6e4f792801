// The pool under abrupt use: pipelines destroyed right after creation, right after a draw and
// in loops; shaders that throw in any worker thread (the exception reaches the caller, every
// worker leaves the phase, the pipeline draws correctly afterwards); std::bad_alloc half-way
// through a draw; moves while idle. Each test runs under a watchdog: a hang aborts with a name.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <tuple>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"
#include "pipeline/watchdog.h"

namespace tessera::test {
namespace {

using namespace std::chrono_literals;

struct ShaderFault : std::runtime_error {
    using std::runtime_error::runtime_error;
};

enum class Fault {
    none,
    vertex_of_one_triangle,  // in whichever worker's slice holds the triangle
    fragment_at_one_pixel,   // in whichever worker shades that pixel's tile
    every_fragment,          // in every worker at once
    bad_alloc_at_one_pixel,  // the shader runs out of memory half-way through the fragments
};

// SceneShader, throwing where `fault` says.
struct FaultyShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 6;
    SceneShader inner;
    Fault fault = Fault::none;
    uint32_t triangle = 0;
    int x = 0, y = 0;

    VertexOutput<6> vertex(const Vertex& v) const {
        if (fault == Fault::vertex_of_one_triangle && uint32_t(v.attr[0]) == triangle)
            throw ShaderFault("vertex of triangle " + std::to_string(triangle));
        return inner.vertex(v);
    }
    template <int N>
    void fragment(const FragmentInput<N, 6>& in, FragmentOutput<N>& out) const {
        if (fault == Fault::every_fragment) throw ShaderFault("fragment");
        if (fault == Fault::fragment_at_one_pixel || fault == Fault::bad_alloc_at_one_pixel) {
            for (int l = 0; l < N; ++l) {
                if (in.active.lane(l) && int(in.position.x.lane(l)) == x &&
                    int(in.position.y.lane(l)) == y) {
                    if (fault == Fault::bad_alloc_at_one_pixel) throw std::bad_alloc();
                    throw ShaderFault("fragment at pixel " + std::to_string(x) + "," +
                                      std::to_string(y));
                }
            }
        }
        inner.fragment(in, out);
    }
};

constexpr int kWidth = 96, kHeight = 64;

Result<DrawStats> draw(Pipeline& p, const FaultyShader& s, const Mesh& m, Targets& t) {
    return p.draw(s, std::span<const SceneVertex>(m.vertices), std::span<const uint32_t>(m.indices),
                  DrawState{}, t.framebuffer());
}

bool same_pixels(const Targets& a, const Targets& b) {
    return std::equal(a.color.pixels().begin(), a.color.pixels().end(), b.color.pixels().begin()) &&
           std::equal(a.depth.depths().begin(), a.depth.depths().end(), b.depth.depths().begin());
}

bool same_stats(const DrawStats& a, const DrawStats& b) {
    return a.triangles_in == b.triangles_in && a.triangles_culled == b.triangles_culled &&
           a.triangles_clipped == b.triangles_clipped && a.fragments_shaded == b.fragments_shaded &&
           a.fragments_discarded == b.fragments_discarded;
}

// A pixel the scene draws (alpha 255 on a cleared target), at or after (x, y) in row order.
std::pair<int, int> drawn_pixel(const Targets& t, int x, int y) {
    for (int i = y * t.color.width() + x; i < t.color.width() * t.color.height(); ++i)
        if (t.color.pixels()[size_t(i)].a == 255) return {i % t.color.width(), i / t.color.width()};
    ADD_FAILURE() << "the scene draws nothing after " << x << "," << y;
    return {0, 0};
}

TEST(ShaderExceptions, ReachTheCallerFromAnyWorkerAndThePipelineGoesOn) {
    Watchdog watchdog("ShaderExceptions", 60s);
    const Mesh m = soup_2d(11, kWidth, kHeight, 400, true);
    Targets expected(kWidth, kHeight);
    DrawStats expected_stats;
    {
        std::optional<Pipeline> fresh = make_pipeline({1, 64, 0});
        ASSERT_TRUE(fresh);
        Result<DrawStats> r = draw(*fresh, FaultyShader{}, m, expected);
        ASSERT_TRUE(r.ok());
        expected_stats = *r;
    }
    for (int threads : {1, 2, 3, 4, 8}) {
        for (int batch : {0, 50}) {
            std::optional<Pipeline> p = make_pipeline({threads, 16, batch});
            ASSERT_TRUE(p);
            for (Fault fault : {Fault::vertex_of_one_triangle, Fault::fragment_at_one_pixel,
                                Fault::every_fragment, Fault::vertex_of_one_triangle}) {
                SCOPED_TRACE("threads " + std::to_string(threads) + " batch " +
                             std::to_string(batch) + " fault " + std::to_string(int(fault)));
                FaultyShader faulty;
                faulty.fault = fault;
                faulty.triangle = 390;  // in the last worker's slice of the last batch
                std::tie(faulty.x, faulty.y) = drawn_pixel(expected, 40, 30);
                Targets t(kWidth, kHeight);
                try {
                    (void)draw(*p, faulty, m, t);
                    ADD_FAILURE() << "the shader's exception did not reach the caller";
                } catch (const ShaderFault& e) {
                    EXPECT_NE(std::string(e.what()).find(fault == Fault::vertex_of_one_triangle
                                                             ? "vertex of triangle 390"
                                                             : "fragment"),
                              std::string::npos)
                        << e.what();
                }
                // The same pipeline draws the full picture and counts as a fresh one does.
                Targets again(kWidth, kHeight);
                const Result<DrawStats> r = draw(*p, FaultyShader{}, m, again);
                ASSERT_TRUE(r.ok()) << r.status().message();
                EXPECT_TRUE(same_pixels(again, expected));
                EXPECT_TRUE(same_stats(*r, expected_stats));
            }
        }
    }
}

TEST(ShaderExceptions, BadAllocHalfWayIsOutOfMemoryAndThePoolStaysUsable) {
    Watchdog watchdog("BadAllocHalfWay", 60s);
    const Mesh m = soup_2d(12, kWidth, kHeight, 300, true);
    Targets expected(kWidth, kHeight);
    {
        std::optional<Pipeline> fresh = make_pipeline({1, 64, 0});
        ASSERT_TRUE(fresh);
        ASSERT_TRUE(draw(*fresh, FaultyShader{}, m, expected).ok());
    }
    for (int threads : {1, 2, 4, 7}) {
        SCOPED_TRACE(threads);
        std::optional<Pipeline> p = make_pipeline({threads, 16, 40});
        ASSERT_TRUE(p);
        FaultyShader faulty;
        faulty.fault = Fault::bad_alloc_at_one_pixel;
        std::tie(faulty.x, faulty.y) = drawn_pixel(expected, 70, 20);
        Targets t(kWidth, kHeight);
        const Result<DrawStats> r = draw(*p, faulty, m, t);
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.status().code(), ErrorCode::out_of_memory) << r.status().message();
        EXPECT_EQ(p->internal_memory_bytes(), 0u);  // the buffers were released
        Targets again(kWidth, kHeight);
        ASSERT_TRUE(draw(*p, FaultyShader{}, m, again).ok());
        EXPECT_TRUE(same_pixels(again, expected));
        // And destroyed right after a failed draw.
        ASSERT_FALSE(draw(*p, faulty, m, t).ok());
        p.reset();
    }
}

// Hundreds of pools started and stopped at every point of use: idle, right after a draw,
// right after a draw stopped by an exception.
TEST(Shutdown, CreateDrawDestroyInALoop) {
    Watchdog watchdog("Shutdown.CreateDrawDestroyInALoop", 60s);
    const int rounds = kSanitized ? 60 : 300;
    const Mesh m = soup_2d(13, 48, 40, 60);
    for (int i = 0; i < rounds; ++i) {
        const int threads = 2 + i % 7;
        const int tile = (i / 7) % 2 ? 8 : 32;
        std::optional<Pipeline> p = make_pipeline({threads, tile, i % 3 ? 0 : 7});
        ASSERT_TRUE(p);
        Targets t(48, 40);
        FaultyShader shader;
        switch (i % 4) {
            case 0:  // destroyed unused
                break;
            case 1:
                ASSERT_TRUE(draw(*p, shader, m, t).ok());
                break;
            case 2:
                shader.fault = Fault::every_fragment;
                EXPECT_THROW((void)draw(*p, shader, m, t), ShaderFault);
                break;
            case 3:
                shader.fault = Fault::vertex_of_one_triangle;
                shader.triangle = 50;
                EXPECT_THROW((void)draw(*p, shader, m, t), ShaderFault);
                break;
        }
    }
}

TEST(Shutdown, MovesWhileIdleKeepOnePoolRunning) {
    Watchdog watchdog("Shutdown.MovesWhileIdle", 60s);
    const Mesh m = soup_2d(14, kWidth, kHeight, 100, true);
    Targets expected(kWidth, kHeight);
    {
        std::optional<Pipeline> fresh = make_pipeline({1, 64, 0});
        ASSERT_TRUE(fresh);
        ASSERT_TRUE(draw(*fresh, FaultyShader{}, m, expected).ok());
    }
    for (int round = 0; round < 20; ++round) {
        std::optional<Pipeline> a = make_pipeline({4, 16, 0});
        ASSERT_TRUE(a);
        Targets t(kWidth, kHeight);
        ASSERT_TRUE(draw(*a, FaultyShader{}, m, t).ok());
        std::optional<Pipeline> b(std::move(*a));
        a.reset();  // the moved-from one goes first
        std::optional<Pipeline> c = make_pipeline({3, 32, 9});
        ASSERT_TRUE(c);
        *c = std::move(*b);  // c's own pool stops; b's moves in
        b.reset();
        Targets got(kWidth, kHeight);
        ASSERT_TRUE(draw(*c, FaultyShader{}, m, got).ok());
        EXPECT_TRUE(same_pixels(got, expected));
        EXPECT_EQ(c->thread_count(), 4);
    }
}

}  // namespace
}  // namespace tessera::test
