// A long run: thousands of frames of draws of random sizes (triangle counts, target sizes,
// shaders with 0, 6 and 16 varyings, some geometry crossing the near plane) on pipelines of
// 1 to 4 threads and tile sizes 8 and 64, under a watchdog. After a warm-up that reaches the
// largest sizes, the resident set stays flat: a leak of one target per frame, of a tile grid
// per resize or of a face buffer per draw would show within the measured frames.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <random>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"
#include "pipeline/watchdog.h"

namespace tessera::test {
namespace {

using namespace std::chrono_literals;

size_t resident_bytes() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    unsigned long size = 0, resident = 0;
    const int n = std::fscanf(f, "%lu %lu", &size, &resident);
    std::fclose(f);
    return n == 2 ? size_t(resident) * size_t(sysconf(_SC_PAGESIZE)) : 0;
}

// No varyings: colour from the position.
template <int N>
Float<N> fraction(Float<N> x) {
    return x - floor(x);
}

struct FlatShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 0;
    VertexOutput<0> vertex(const Vertex& v) const { return {v.position, {}}; }
    template <int N>
    void fragment(const FragmentInput<N, 0>& in, FragmentOutput<N>& out) const {
        out.color = {fraction(in.position.x * Float<N>(0.1f)), in.depth, Float<N>(0.5f),
                     Float<N>(1.0f)};
    }
};

// Sixteen varyings, all summed into the colour so none is optimised away.
struct WideShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 16;
    VertexOutput<16> vertex(const Vertex& v) const {
        VertexOutput<16> out{v.position, {}};
        for (int i = 0; i < 16; ++i) out.varyings[i] = v.attr[size_t(i % 6)] * float(i + 1);
        return out;
    }
    template <int N>
    void fragment(const FragmentInput<N, 16>& in, FragmentOutput<N>& out) const {
        Float<N> sum(0.0f);
        for (int i = 0; i < 16; ++i) sum = sum + in[i];
        out.color = {fraction(sum * Float<N>(0.01f)), Float<N>(0.2f), Float<N>(0.7f),
                     Float<N>(1.0f)};
    }
};

// Triangles of a few pixels up to a quarter of the target, depth across the near and far
// planes, w of either sign now and then (behind the eye).
Mesh random_mesh(std::mt19937& rng, int w, int h, int count) {
    std::uniform_real_distribution<float> cx(-0.2f * float(w), 1.2f * float(w)),
        cy(-0.2f * float(h), 1.2f * float(h)), angle(0.0f, 6.2831853f), depth(-1.3f, 1.3f),
        unit(0.0f, 1.0f);
    Mesh m;
    const float largest = 0.25f * float(std::max(w, h)) + 1.0f;
    for (int t = 0; t < count; ++t) {
        const float r = log_uniform(rng, 0.3f, largest);
        const float x0 = cx(rng), y0 = cy(rng);
        const float wv = unit(rng) < 0.05f ? -1.0f : 1.0f;
        vec4 p[3];
        for (vec4& q : p) {
            const float a = angle(rng);
            const float x = x0 + r * std::cos(a), y = y0 + r * std::sin(a);
            q = vec4(2.0f * x / float(w) - 1.0f, 1.0f - 2.0f * y / float(h), depth(rng), 1.0f) *
                (unit(rng) < 0.1f ? wv : 1.0f);
        }
        m.add_triangle(p[0], p[1], p[2], uint32_t(t), rng);
    }
    return m;
}

TEST(LongRun, ThousandsOfRandomFramesLeakNothingAndNeverHang) {
    Watchdog watchdog("LongRun", 120s);
    // Sanitizer builds are ten to thirty times slower, and their allocators hold freed memory
    // in quarantine, so they check only that the run finishes (and their own leak checks).
    const int frames = kSanitized ? 120 : 1200;
    constexpr int kMaxSize = 160, kMaxTriangles = 240;

    std::vector<Pipeline> pipelines;
    for (int threads = 1; threads <= 4; ++threads)
        for (int tile : {8, 64}) {
            std::optional<Pipeline> p = make_pipeline({threads, tile, threads % 2 ? 0 : 64});
            ASSERT_TRUE(p);
            pipelines.push_back(std::move(*p));
        }

    std::mt19937 rng(2024);
    size_t rss_warm = 0, rss_middle = 0;
    const int warm_up = frames / 3;
    for (int frame = 0; frame < frames; ++frame) {
        Pipeline& p = pipelines[size_t(frame) % pipelines.size()];
        // The warm-up's first round uses the largest sizes, so that every buffer has reached
        // its largest capacity before the measured frames.
        const bool largest = frame < int(pipelines.size()) * 3;
        std::uniform_int_distribution<int> size(1, kMaxSize), count(1, kMaxTriangles);
        const int w = largest ? kMaxSize : size(rng), h = largest ? kMaxSize : size(rng);
        Targets t(w, h);
        const int draws = 1 + frame % 3;
        for (int d = 0; d < draws; ++d) {
            const Mesh m = random_mesh(rng, w, h, largest ? kMaxTriangles : count(rng));
            const std::span<const SceneVertex> v(m.vertices);
            const std::span<const uint32_t> i(m.indices);
            Result<DrawStats> r = Status::success();
            switch ((frame + d) % 3) {
                case 0:
                    r = p.draw(SceneShader{}, v, i, DrawState{}, t.framebuffer());
                    break;
                case 1:
                    r = p.draw(FlatShader{}, v, i, DrawState{}, t.framebuffer());
                    break;
                default:
                    r = p.draw(WideShader{}, v, i, DrawState{}, t.framebuffer());
                    break;
            }
            ASSERT_TRUE(r.ok()) << "frame " << frame << ": " << r.status().message();
        }
        if (frame + 1 == warm_up) rss_warm = resident_bytes();
        if (frame + 1 == 2 * warm_up) rss_middle = resident_bytes();
    }
    const size_t rss_end = resident_bytes();
    if (kSanitized) return;
    // Slack for the allocator's own bookkeeping and fragmentation from targets of random sizes
    // (up to 200 KiB each; about 0.1 MiB of growth measured): a leak of one target per frame
    // would be tens of MiB, of a tile grid per resize a few MiB.
    constexpr size_t kSlack = size_t(3) << 19;
    EXPECT_LE(rss_middle, rss_warm + kSlack) << rss_warm << " -> " << rss_middle;
    EXPECT_LE(rss_end, rss_warm + kSlack) << rss_warm << " -> " << rss_middle << " -> " << rss_end;
    std::printf("resident set after %d, %d, %d frames: %zu, %zu, %zu KiB\n", warm_up, 2 * warm_up,
                frames, rss_warm >> 10, rss_middle >> 10, rss_end >> 10);
}

}  // namespace
}  // namespace tessera::test
