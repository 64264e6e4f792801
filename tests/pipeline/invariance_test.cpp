// Invariances that catch binning and tiling bugs: the same scene gives identical pixels for every
// tile size (8 to 64) and thread count (1 to 8), and the same pixels shifted when the geometry
// moves by exactly one pixel; and a sub-pixel sweep (-1/256, 0, +1/256 pixel) flips coverage
// exactly where the top-left rule says, with the expectations worked out by hand from the rule.
// (That every tile a triangle covers receives it is tested on the binner itself, tests/bin.)
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

// Power-of-two targets, where window_fixed_to_clip is exact: geometry is placed in 1/256 pixel.
constexpr int kSize = 128;

// Triangles from sub-pixel to larger than the target, on their own flat depth layers, given by
// window positions in 1/256 pixel and offset by (dx, dy) of those units.
Mesh fixed_soup(uint32_t seed, int count, int64_t dx, int64_t dy) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int64_t> centre(-20 * 256, (kSize + 20) * 256);
    std::uniform_int_distribution<int> octave(6, 16);
    Mesh m;
    for (int t = 0; t < count; ++t) {
        const int64_t cx = centre(rng), cy = centre(rng);
        const int64_t reach = int64_t(1) << octave(rng);
        std::uniform_int_distribution<int64_t> offset(-reach, reach);
        const float z = -0.9f + 1.8f * float((t * 37) % count) / float(count);
        const uint32_t base = uint32_t(m.vertices.size());
        for (int k = 0; k < 3; ++k) {
            SceneVertex v = fixed_vertex({cx + offset(rng) + dx, cy + offset(rng) + dy}, kSize,
                                         kSize, uint32_t(t + 1));
            v.position.z = z;
            m.vertices.push_back(v);
        }
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
    }
    return m;
}

DrawState depth_less() {
    DrawState s;
    s.cull = CullMode::none;
    return s;
}

TEST(Invariance, EveryTileSizeAndThreadCountGivesTheSamePixels) {
    const Mesh m = fixed_soup(41, 300, 0, 0);
    auto scene = [&](auto& canvas) {
        SceneShader s;
        s.paint = Paint::id;
        s.record = canvas.record();
        canvas.draw(s, m.vertices, m.indices, depth_less());
    };
    std::vector<PipelineConfig> configs;
    for (int tile : {8, 16, 32, 64})
        for (int threads = 1; threads <= 8; ++threads)
            configs.push_back({threads, tile, threads % 3 == 0 ? 7 : 0});
    // Against the reference too, and every configuration bit for bit against the first.
    expect_matches_reference("soup", kSize, kSize, scene, configs, {kExact, true, true});
}

// The scene moved by one pixel right and down: every pixel the shifted picture shows at
// (x + 1, y + 1) is the unshifted picture's (x, y), for the fast pipeline at several tile sizes
// (a shift moves triangles across tile borders) and for the reference.
TEST(Invariance, ShiftingGeometryByOnePixelShiftsThePicture) {
    const Mesh base = fixed_soup(42, 200, 0, 0), moved = fixed_soup(42, 200, 256, 256);
    auto scene_of = [](const Mesh& m) {
        return [&m](auto& canvas) {
            SceneShader s;
            s.paint = Paint::id;
            s.record = canvas.record();
            canvas.draw(s, m.vertices, m.indices, depth_less());
        };
    };
    auto expect_shifted = [](const Frame& a, const Frame& b, const std::string& where) {
        int bad = 0;
        for (int y = 0; y + 1 < kSize; ++y) {
            for (int x = 0; x + 1 < kSize; ++x) {
                const Rgba8 p = a.targets.color.at(x, y), q = b.targets.color.at(x + 1, y + 1);
                const bool same_colour = p.r == q.r && p.g == q.g && p.b == q.b && p.a == q.a;
                const bool same_count = a.record.count[a.record.index(x, y)] ==
                                        b.record.count[b.record.index(x + 1, y + 1)];
                if ((!same_colour || !same_count) && bad++ < 3)
                    ADD_FAILURE() << where << ": pixel (" << x << ", " << y << ") is " << rgba(p)
                                  << " shaded " << a.record.count[a.record.index(x, y)]
                                  << " times, but (" << x + 1 << ", " << y + 1
                                  << ") after the shift is " << rgba(q) << " shaded "
                                  << b.record.count[b.record.index(x + 1, y + 1)] << " times";
            }
        }
        EXPECT_EQ(bad, 0) << where;
    };
    expect_shifted(render_reference(kSize, kSize, scene_of(base), false),
                   render_reference(kSize, kSize, scene_of(moved), false), "reference");
    for (const PipelineConfig& config : {PipelineConfig{1, 8, 0}, PipelineConfig{2, 16, 7},
                                         PipelineConfig{3, 32, 0}, PipelineConfig{8, 64, 1}}) {
        std::optional<Pipeline> p = make_pipeline(config);
        ASSERT_TRUE(p);
        expect_shifted(render_fast(*p, kSize, kSize, scene_of(base), false),
                       render_fast(*p, kSize, kSize, scene_of(moved), false), describe(config));
    }
}

// ---------------------------------------------------------------------------------------------
// The sub-pixel sweep. Each case is a triangle given relative to the centre C of pixel (8, 8),
// in 1/256 pixel, moved by (sx, sy) in {-1, 0, 1}^2 units. After the move, C sits at (-sx, -sy)
// relative to the triangle. The rule: a centre strictly inside is covered; one exactly on an
// edge is covered only for a top edge (horizontal, the triangle below it; y grows downward) or a
// left edge (the triangle on its +x side).

constexpr int kSweepSize = 16;
constexpr int kPixel = 8;
constexpr int64_t kCentre = kPixel * 256 + 128;

struct SweepCase {
    const char* name;
    Fixed2 v[3];                      // relative to C
    std::vector<Fixed2> probes;       // pixels (relative to pixel (8, 8)) whose coverage is checked
    bool (*covered)(int sx, int sy);  // the rule, worked out by hand for this triangle
};

std::vector<Fixed2> along_x() { return {{-3, 0}, {-1, 0}, {0, 0}, {2, 0}, {3, 0}}; }
std::vector<Fixed2> along_y() { return {{0, -3}, {0, -1}, {0, 0}, {0, 2}, {0, 3}}; }
std::vector<Fixed2> along_diagonal() { return {{-3, -3}, {-1, -1}, {0, 0}, {2, 2}, {3, 3}}; }

const SweepCase kSweep[] = {
    // A top edge through a row of centres: on it (sy = 0) covered; moved down (sy = 1) the
    // centres lie above the triangle; moved up they lie inside.
    {"top edge",
     {{-1000, 0}, {1000, 0}, {0, 1000}},
     along_x(),
     [](int, int sy) { return sy <= 0; }},
    // A bottom edge (the triangle above it): on it not covered; moved down, inside.
    {"bottom edge",
     {{-1000, 0}, {0, -1000}, {1000, 0}},
     along_x(),
     [](int, int sy) { return sy > 0; }},
    // A left edge (the triangle to its right): on it covered; moved right, outside.
    {"left edge",
     {{0, -1000}, {0, 1000}, {1000, 0}},
     along_y(),
     [](int sx, int) { return sx <= 0; }},
    // A right edge: on it not covered; moved right, inside.
    {"right edge",
     {{0, -1000}, {-1000, 0}, {0, 1000}},
     along_y(),
     [](int sx, int) { return sx > 0; }},
    // The diagonal y = x with the triangle below-left of it (x < y: its -x side), a right edge:
    // C at (-sx, -sy) is inside when -sx < -sy, on the edge (not covered) when sx == sy.
    {"diagonal, triangle on its -x side",
     {{-1000, -1000}, {1000, 1000}, {-1000, 1000}},
     along_diagonal(),
     [](int sx, int sy) { return sy < sx; }},
    // The same diagonal with the triangle above-right (x > y), a left edge: covered on it.
    {"diagonal, triangle on its +x side",
     {{-1000, -1000}, {1000, -1000}, {1000, 1000}},
     along_diagonal(),
     [](int sx, int sy) { return sx <= sy; }},
    // A tiny right triangle with its right angle on C: x >= 0 (left edge, inclusive), y >= 0
    // (top edge, inclusive), x + y < 2 (the hypotenuse has the triangle on its -x side: a right
    // edge, exclusive). With C at (-sx, -sy): sx <= 0, sy <= 0, and not both -1.
    {"tiny, right angle on the centre",
     {{0, 0}, {2, 0}, {0, 2}},
     {{0, 0}, {1, 0}, {0, 1}},
     [](int sx, int sy) { return sx <= 0 && sy <= 0 && !(sx == -1 && sy == -1); }},
    // Its mirror image: x < 0 (a right edge), y < 0 (a bottom edge), x + y >= -2 (a left edge):
    // covered only when moved by (+1, +1).
    {"tiny, mirrored",
     {{0, 0}, {-2, 0}, {0, -2}},
     {{0, 0}, {-1, 0}, {0, -1}},
     [](int sx, int sy) { return sx == 1 && sy == 1; }},
    // A sliver one unit high under C: its top edge (inclusive) runs through C, so it covers C
    // when not moved vertically; moved up by one unit C meets only the apex, where a left and a
    // right edge meet (the right one excludes it); moved down, C lies above it.
    {"one unit sliver",
     {{-3, 0}, {3, 0}, {0, 1}},
     {{0, 0}, {1, 0}, {-1, 0}},
     [](int, int sy) { return sy == 0; }},
};

TEST(Invariance, SubPixelSweepFlipsCoverageWhereTheTopLeftRuleSays) {
    std::vector<std::optional<Pipeline>> pipelines;
    for (const PipelineConfig& c : {PipelineConfig{1, 8, 0}, PipelineConfig{3, 16, 1}})
        pipelines.push_back(make_pipeline(c));
    for (const SweepCase& c : kSweep) {
        for (int sx = -1; sx <= 1; ++sx) {
            for (int sy = -1; sy <= 1; ++sy) {
                SCOPED_TRACE(std::string(c.name) + ", moved by (" + std::to_string(sx) + ", " +
                             std::to_string(sy) + ")/256 px");
                std::vector<SceneVertex> vertices;
                for (const Fixed2& p : c.v)
                    vertices.push_back(fixed_vertex({kCentre + p.x + sx, kCentre + p.y + sy},
                                                    kSweepSize, kSweepSize, 1));
                const std::vector<uint32_t> indices = {0, 1, 2};
                auto scene = [&](auto& canvas) {
                    SceneShader s;
                    s.record = canvas.record();
                    canvas.draw(s, vertices, indices, counting_state());
                };
                std::vector<Frame> frames;
                frames.push_back(render_reference(kSweepSize, kSweepSize, scene, false));
                for (auto& p : pipelines)
                    if (p) frames.push_back(render_fast(*p, kSweepSize, kSweepSize, scene, false));
                // Only the centre pixel moves onto or off an edge; the other probes lie on the
                // same edge and must follow it.
                const bool expected = c.covered(sx, sy);
                for (size_t f = 0; f < frames.size(); ++f) {
                    for (const Fixed2& probe : c.probes) {
                        const int x = kPixel + int(probe.x), y = kPixel + int(probe.y);
                        const bool on_edge = probe.x == 0 && probe.y == 0;
                        if (!on_edge && c.probes.size() == 3) continue;  // tiny cases: see below
                        EXPECT_EQ(frames[f].record.count[frames[f].record.index(x, y)],
                                  expected ? 1u : 0u)
                            << (f == 0 ? "reference" : "fast") << " pipeline, pixel (" << x << ", "
                            << y << ")";
                    }
                    // A tiny triangle covers at most its one centre: nothing else anywhere.
                    if (c.probes.size() == 3) {
                        uint32_t elsewhere = 0;
                        for (int y = 0; y < kSweepSize; ++y)
                            for (int x = 0; x < kSweepSize; ++x)
                                if (x != kPixel || y != kPixel)
                                    elsewhere +=
                                        frames[f].record.count[frames[f].record.index(x, y)];
                        EXPECT_EQ(elsewhere, 0u);
                    }
                }
            }
        }
    }
}

}  // namespace
}  // namespace tessera::test
