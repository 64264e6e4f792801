// Which pixels the reference pipeline covers: fill rule, shared edges, fans, target sizes.
#include <gtest/gtest.h>

#include <random>

#include "reference/support.h"

namespace tessera::test {
namespace {

struct CoverageRun {
    int width, height;
    std::vector<int> hits;
    Targets targets;
    CoverageRun(int w, int h) : width(w), height(h), hits(size_t(w) * h, 0), targets(w, h) {}

    DrawStats draw(const std::vector<ClipSpaceVertex>& vertices,
                   const std::vector<uint32_t>& indices, CullMode cull = CullMode::none) {
        CountingShader shader;
        shader.hits = &hits;
        shader.width = width;
        DrawState state;
        state.cull = cull;
        state.depth_func = DepthFunc::always;
        state.depth_write = false;
        auto result = reference::draw(shader, std::span<const ClipSpaceVertex>(vertices),
                                      std::span<const uint32_t>(indices), state,
                                      Framebuffer{&targets.color, nullptr});
        EXPECT_TRUE(result.ok()) << result.status().message();
        return result.ok() ? result.value() : DrawStats{};
    }
    int at(int x, int y) const { return hits[size_t(y) * width + x]; }
};

std::vector<ClipSpaceVertex> fixed_vertices(const std::vector<Fixed2>& points, int w, int h) {
    std::vector<ClipSpaceVertex> v;
    for (const Fixed2& p : points) v.push_back({window_fixed_to_clip(p.x, p.y, w, h), {}});
    return v;
}

TEST(Coverage, RandomTrianglesMatchTheIndependentRule) {
    const int size = 64;
    std::mt19937 rng(1234);
    // Coordinates on a coarse grid of pixel centres and edges hit the tie cases often; fully
    // random sub-pixel ones cover the rest.
    std::uniform_int_distribution<int> coarse(-8, 8 * 9);
    std::uniform_int_distribution<int64_t> fine(-2000, size * 256 + 2000);
    for (int trial = 0; trial < 600; ++trial) {
        Fixed2 p[3];
        for (auto& q : p) {
            if (trial % 2) {
                q = {int64_t(coarse(rng)) * 64 + (trial % 4 == 1 ? 128 : 0),
                     int64_t(coarse(rng)) * 64 + (trial % 4 == 1 ? 128 : 0)};
            } else {
                q = {fine(rng), fine(rng)};
            }
        }
        CoverageRun run(size, size);
        run.draw(fixed_vertices({p[0], p[1], p[2]}, size, size), {0, 1, 2});
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x)
                ASSERT_EQ(run.at(x, y), oracle_covers(p[0], p[1], p[2], x, y) ? 1 : 0)
                    << "trial " << trial << " pixel " << x << "," << y << " triangle (" << p[0].x
                    << "," << p[0].y << ") (" << p[1].x << "," << p[1].y << ") (" << p[2].x << ","
                    << p[2].y << ")";
    }
}

TEST(Coverage, TwoTrianglesSharingAnEdgeCoverEveryPixelOnce) {
    const int size = 32;
    std::mt19937 rng(7);
    std::uniform_int_distribution<int64_t> inside(0, size * 256);
    for (int trial = 0; trial < 200; ++trial) {
        // A quad over the whole target, split along a random diagonal through two random
        // points on opposite sides (so the shared edge crosses pixel centres at odd angles).
        const Fixed2 top{inside(rng), -256}, bottom{inside(rng), (size + 1) * 256};
        const Fixed2 tl{-256, -256}, tr{(size + 1) * 256, -256};
        const Fixed2 bl{-256, (size + 1) * 256}, br{(size + 1) * 256, (size + 1) * 256};
        CoverageRun run(size, size);
        // Left part: tl, top, bottom, bl (CCW in the picture: tl -> bl -> bottom -> top).
        run.draw(fixed_vertices({tl, bl, bottom, top, tr, br}, size, size),
                 {0, 1, 2, 0, 2, 3, 3, 2, 5, 3, 5, 4});
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) ASSERT_EQ(run.at(x, y), 1) << x << "," << y;
    }
}

TEST(Coverage, FanAroundOneVertexCoversEveryPixelOnce) {
    const int size = 48;
    std::mt19937 rng(99);
    std::uniform_int_distribution<int64_t> centre(0, size * 256);
    for (int trial = 0; trial < 50; ++trial) {
        // Centre anywhere (often exactly on pixel centres), 16 outer vertices on a circle that
        // encloses the target; some outer vertices land exactly on pixel centres' rows.
        std::vector<Fixed2> points{{centre(rng), centre(rng)}};
        if (trial % 3 == 0) points[0] = {(trial % 48) * 256 + 128, (trial % 17) * 256 + 128};
        const int spokes = 16;
        for (int i = 0; i < spokes; ++i) {
            const double a = 2.0 * M_PI * i / spokes + 0.1 * trial;
            points.push_back({int64_t(size * 128 + std::cos(a) * size * 256),
                              int64_t(size * 128 - std::sin(a) * size * 256)});
        }
        std::vector<uint32_t> indices;
        for (int i = 0; i < spokes; ++i)
            indices.insert(indices.end(), {0u, uint32_t(1 + i), uint32_t(1 + (i + 1) % spokes)});
        CoverageRun run(size, size);
        const DrawStats stats = run.draw(fixed_vertices(points, size, size), indices);
        EXPECT_EQ(stats.triangles_in, uint64_t(spokes));
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) ASSERT_EQ(run.at(x, y), 1) << x << "," << y;
    }
}

// Hand-checked fill-rule cases: a right triangle whose edges pass exactly through pixel centres.
TEST(Coverage, TopLeftRuleOnPixelCentres) {
    const int size = 8;
    // Pixel centres of pixels (1,1), (5,1), (1,5): the top edge y = 1.5 and the left edge
    // x = 1.5 are included, the hypotenuse through centres (4,2), (3,3), (2,4) is not (it is a
    // right/bottom edge).
    auto c = [](int px, int py) { return Fixed2{px * 256 + 128, py * 256 + 128}; };
    CoverageRun run(size, size);
    run.draw(fixed_vertices({c(1, 1), c(1, 5), c(5, 1)}, size, size), {0, 1, 2});
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const bool expected = x >= 1 && y >= 1 && x + y < 6;
            EXPECT_EQ(run.at(x, y), expected ? 1 : 0) << x << "," << y;
        }
    }

    // The mirror image: top edge y = 1.5 included, right edge x = 5.5 excluded, and the
    // hypotenuse from (1,1) to (5,5) runs along pixel centres; it is a left edge (the
    // triangle lies to its right), so its centres are covered.
    CoverageRun mirror(size, size);
    mirror.draw(fixed_vertices({c(1, 1), c(5, 5), c(5, 1)}, size, size), {0, 1, 2});
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const bool expected = y >= 1 && x < 5 && x >= y;
            EXPECT_EQ(mirror.at(x, y), expected ? 1 : 0) << x << "," << y;
        }
    }

    // A bottom edge through centres is excluded, and so is the diagonal from (1,1) to (5,5),
    // which here is a right edge (the triangle lies to its left).
    CoverageRun bottom(size, size);
    bottom.draw(fixed_vertices({c(1, 1), c(1, 5), c(5, 5)}, size, size), {0, 1, 2});
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const bool expected = x >= 1 && y < 5 && y > x;
            EXPECT_EQ(bottom.at(x, y), expected ? 1 : 0) << x << "," << y;
        }
    }
}

TEST(Coverage, SubPixelTriangleCoversOnlyTheCentreItContains) {
    const int size = 4;
    CoverageRun run(size, size);
    // A tiny triangle around the centre of pixel (2,1), and one that misses every centre.
    run.draw(fixed_vertices({{2 * 256 + 120, 256 + 120},
                             {2 * 256 + 120, 256 + 140},
                             {2 * 256 + 140, 256 + 120},
                             {10, 10},
                             {10, 60},
                             {60, 10}},
                            size, size),
             {0, 1, 2, 3, 4, 5});
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) EXPECT_EQ(run.at(x, y), (x == 2 && y == 1) ? 1 : 0);
}

class FullScreenQuad : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(FullScreenQuad, CoversEveryPixelOnce) {
    const auto [w, h] = GetParam();
    CoverageRun run(w, h);
    // Clip-space corners exactly on the target's border: pixel centres are never on an edge
    // except the diagonal's.
    std::vector<ClipSpaceVertex> v{
        {{-1, -1, 0, 1}, {}}, {{1, -1, 0, 1}, {}}, {{1, 1, 0, 1}, {}}, {{-1, 1, 0, 1}, {}}};
    const DrawStats stats = run.draw(v, {0, 1, 2, 0, 2, 3}, CullMode::back);
    // On a 1x1 target the diagonal passes through the only centre, which belongs to one of the
    // two: the other covers no centre of its small box and is culled in setup (is_small_box).
    EXPECT_EQ(stats.triangles_rasterized, w == 1 && h == 1 ? 1u : 2u);
    int wrong = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) wrong += run.at(x, y) != 1;
    EXPECT_EQ(wrong, 0);
}

INSTANTIATE_TEST_SUITE_P(TargetSizes, FullScreenQuad,
                         ::testing::Values(std::pair{1, 1}, std::pair{1, 1000}, std::pair{1000, 1},
                                           std::pair{1921, 1081}, std::pair{7, 3}));

TEST(Coverage, HalfScreenTriangleOnOddTargets) {
    // The triangle (-1,-1), (1,-1), (-1,1) in NDC is the lower-left half of the picture; its
    // hypotenuse runs from the top-left to the bottom-right corner with the triangle on its
    // left, so it is a right edge and centres exactly on it are not covered.
    for (auto [w, h] : {std::pair{1, 1}, std::pair{1, 1000}, std::pair{1921, 1081}}) {
        CoverageRun run(w, h);
        std::vector<ClipSpaceVertex> v{
            {{-1, -1, 0, 1}, {}}, {{1, -1, 0, 1}, {}}, {{-1, 1, 0, 1}, {}}};
        run.draw(v, {0, 1, 2});
        int wrong = 0;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                // Centre (x+.5)/w + (1 - (y+.5)/h) < 1 in unit coordinates, i.e.
                // (x+.5) h < (y+.5) w; exact in integers after doubling.
                const bool expected = int64_t(2 * x + 1) * h < int64_t(2 * y + 1) * w;
                wrong += run.at(x, y) != (expected ? 1 : 0);
            }
        }
        EXPECT_EQ(wrong, 0) << w << "x" << h;
    }
}

TEST(Coverage, CullModes) {
    const int size = 16;
    // Counter-clockwise in the picture (NDC y up): front.
    std::vector<ClipSpaceVertex> ccw{
        {{-0.5f, -0.5f, 0, 1}, {}}, {{0.5f, -0.5f, 0, 1}, {}}, {{0, 0.5f, 0, 1}, {}}};
    std::vector<ClipSpaceVertex> cw{ccw[0], ccw[2], ccw[1]};
    struct Case {
        CullMode cull;
        bool front_drawn, back_drawn;
    };
    for (const Case& c : {Case{CullMode::none, true, true}, Case{CullMode::back, true, false},
                          Case{CullMode::front, false, true}}) {
        CoverageRun front(size, size), back(size, size);
        const DrawStats fs = front.draw(ccw, {0, 1, 2}, c.cull);
        const DrawStats bs = back.draw(cw, {0, 1, 2}, c.cull);
        EXPECT_EQ(fs.triangles_rasterized, c.front_drawn ? 1u : 0u);
        EXPECT_EQ(bs.triangles_rasterized, c.back_drawn ? 1u : 0u);
        EXPECT_EQ(front.at(8, 8), c.front_drawn ? 1 : 0);
        EXPECT_EQ(back.at(8, 8), c.back_drawn ? 1 : 0);
        // Both windings cover the same pixels when drawn.
        if (c.front_drawn && c.back_drawn) {
            EXPECT_EQ(front.hits, back.hits);
        }
    }
}

}  // namespace
}  // namespace tessera::test
