// The binner's promise: a face is put in the bin of every tile that holds a pixel it covers (the
// binned set is a superset of the exact coverage), and a tile is marked as covered entirely
// only when every one of its pixels is covered. Exact coverage comes from the geometric fill
// rule of tests/reference/support.h on the snapped vertices, not from the edge functions the
// binner tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "bin/binner.h"
#include "geometry/triangle_setup.h"
#include "reference/support.h"

namespace tessera::test {
namespace {

using detail::WindowVertex;

struct BinCase {
    Fixed2 v[3];
    int width, height;
};

void expect_superset_with(const BinCase& c, int tile_size, const std::vector<char>& exact);

std::string describe(const BinCase& c, int tile) {
    std::string s = std::to_string(c.width) + "x" + std::to_string(c.height) + " tile " +
                    std::to_string(tile) + ", vertices (1/256 px)";
    for (const Fixed2& p : c.v) s += " (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")";
    return s;
}

// Bins one triangle on a fresh grid per tile size and checks it against the exact coverage.
void expect_superset(const BinCase& c, std::initializer_list<int> tile_sizes) {
    std::vector<char> exact(size_t(c.width) * size_t(c.height));
    for (int y = 0; y < c.height; ++y)
        for (int x = 0; x < c.width; ++x)
            exact[size_t(y) * size_t(c.width) + size_t(x)] =
                oracle_covers(c.v[0], c.v[1], c.v[2], x, y);
    for (int tile_size : tile_sizes) expect_superset_with(c, tile_size, exact);
}
void expect_superset_with(const BinCase& c, int tile_size, const std::vector<char>& exact) {
    SCOPED_TRACE(describe(c, tile_size));
    WindowVertex w[3];
    for (int i = 0; i < 3; ++i) w[i] = {int32_t(c.v[i].x), int32_t(c.v[i].y), 0.5f, 1.0f};
    detail::TriangleSetup setup;
    if (detail::setup_triangle(w[0], w[1], w[2], CullMode::none, c.width, c.height, setup) !=
        detail::SetupResult::ok) {
        // Nothing to bin: then the triangle must cover no pixel either.
        for (int y = 0; y < c.height; ++y)
            for (int x = 0; x < c.width; ++x)
                ASSERT_FALSE(exact[size_t(y) * size_t(c.width) + size_t(x)])
                    << "set-up rejected a triangle that covers (" << x << ", " << y << ")";
        return;
    }
    detail::RasterFace face;
    for (int i = 0; i < 3; ++i) face.edge[i] = setup.edge[i];
    face.min_x = setup.min_x, face.min_y = setup.min_y;
    face.max_x = setup.max_x, face.max_y = setup.max_y;

    detail::TileGrid grid;
    grid.tile_size = tile_size;
    grid.tile_shift = 0;
    while ((1 << grid.tile_shift) < tile_size) ++grid.tile_shift;
    grid.width = c.width, grid.height = c.height;
    grid.columns = grid.columns_for(c.width), grid.rows = grid.rows_for(c.height);
    const size_t tiles = size_t(grid.tile_count());
    detail::BinnedChunk chunk;
    chunk.bins.resize(tiles);
    detail::TileQueue queue;
    queue.queued = std::make_unique<std::atomic<uint8_t>[]>(tiles);
    queue.tiles.resize(tiles);
    detail::WorkerState worker;
    detail::bin_face(face, 0, grid, chunk, queue, worker);

    std::vector<int> binned(tiles, 0);  // 0 no, 1 partial, 2 accepted
    for (uint32_t t : chunk.binned_tiles) {
        ASSERT_EQ(chunk.bins[t].size(), 1u);
        binned[t] = chunk.bins[t][0] & detail::kBinAccepted ? 2 : 1;
    }
    // Every binned tile is on the queue exactly once.
    ASSERT_EQ(queue.size.load(), uint32_t(chunk.binned_tiles.size()));

    for (int ty = 0; ty < grid.rows; ++ty) {
        for (int tx = 0; tx < grid.columns; ++tx) {
            const int t = ty * grid.columns + tx;
            int covered = 0, pixels = 0;
            for (int y = ty * tile_size; y < std::min((ty + 1) * tile_size, c.height); ++y) {
                for (int x = tx * tile_size; x < std::min((tx + 1) * tile_size, c.width); ++x) {
                    ++pixels;
                    covered += exact[size_t(y) * size_t(c.width) + size_t(x)];
                }
            }
            EXPECT_TRUE(covered == 0 || binned[size_t(t)] != 0)
                << "tile (" << tx << ", " << ty << ") holds " << covered
                << " covered pixels but did not get the triangle";
            EXPECT_TRUE(binned[size_t(t)] != 2 || covered == tile_size * tile_size)
                << "tile (" << tx << ", " << ty << ") was accepted whole with " << covered << " of "
                << pixels << " pixels covered";
        }
    }
}

Fixed2 random_point(std::mt19937& rng, int64_t lo_x, int64_t hi_x, int64_t lo_y, int64_t hi_y) {
    return {std::uniform_int_distribution<int64_t>(lo_x, hi_x)(rng),
            std::uniform_int_distribution<int64_t>(lo_y, hi_y)(rng)};
}

TEST(BinnerSuperset, RandomTrianglesOfEverySize) {
    std::mt19937 rng(2024);
    const int sizes[][2] = {{64, 64}, {77, 45}, {200, 9}, {1, 1}, {130, 129}};
    int cases = 0;
    for (const auto& size : sizes) {
        const int w = size[0], h = size[1];
        const int64_t W = int64_t(w) * 256, H = int64_t(h) * 256;
        for (int i = 0; i < 40; ++i) {
            BinCase c{{}, w, h};
            // Sizes from sub-pixel to far beyond the target (the guard band's 2^21 units).
            const int64_t reach = int64_t(1) << std::uniform_int_distribution<int>(4, 21)(rng);
            const Fixed2 centre = random_point(rng, -W / 4, W + W / 4, -H / 4, H + H / 4);
            for (Fixed2& p : c.v)
                p = random_point(rng, centre.x - reach, centre.x + reach, centre.y - reach,
                                 centre.y + reach);
            expect_superset(c, {8, 16, 32, 64, 128, 256});
            ++cases;
        }
    }
    EXPECT_EQ(cases, 200);
}

// Where a conservative test is most easily off by one: edges exactly through pixel centres and
// along tile borders, slivers along a row or column of centres, vertices at tile corners.
TEST(BinnerSuperset, EdgesOnPixelCentresAndTileBorders) {
    const int w = 96, h = 80;
    std::vector<BinCase> cases;
    for (int tile : {8, 16, 32}) {
        const int64_t border = int64_t(tile) * 256;  // a tile border: between two pixels
        const int64_t centre = border + 128;         // the centres of its first column / row
        for (const int64_t d : {-1, 0, 1}) {
            // Horizontal and vertical edges on a row / column of centres just past a border.
            cases.push_back({{{-500, centre + d}, {w * 256 + 500, centre + d}, {400, 7000}}, w, h});
            cases.push_back(
                {{{-500, centre + d}, {400, -7000}, {w * 256 + 500, centre + d}}, w, h});
            cases.push_back({{{centre + d, -500}, {7000, 300}, {centre + d, h * 256 + 500}}, w, h});
            cases.push_back(
                {{{centre + d, -500}, {centre + d, h * 256 + 500}, {-7000, 300}}, w, h});
            // Slivers one unit thick along the last row / column of centres before a border.
            cases.push_back({{{-900, border - 128 + d},
                              {w * 256 + 900, border - 128 + d},
                              {-900, border - 127 + d}},
                             w,
                             h});
            cases.push_back({{{border - 128 + d, -900},
                              {border - 127 + d, -900},
                              {border - 128 + d, h * 256 + 900}},
                             w,
                             h});
            // Vertices at tile corners and diagonals through centres.
            cases.push_back(
                {{{border + d, border}, {2 * border, border + d}, {border, 2 * border}}, w, h});
            cases.push_back(
                {{{128 + d, 128}, {centre + 256 * 9, centre + 256 * 9 + d}, {128, centre}}, w, h});
        }
    }
    // Tiny triangles around one pixel centre.
    for (int dx = -2; dx <= 2; ++dx)
        for (int dy = -2; dy <= 2; ++dy)
            cases.push_back({{{16 * 256 + 128 + dx, 16 * 256 + 128 + dy},
                              {16 * 256 + 130 + dx, 16 * 256 + 128 + dy},
                              {16 * 256 + 128 + dx, 16 * 256 + 131 + dy}},
                             w,
                             h});
    for (const BinCase& c : cases) expect_superset(c, {8, 16, 32, 64});
}

}  // namespace
}  // namespace tessera::test
