// Batches that overlap (src/pipeline/overlapped_batches.cpp): a tile of batch k + 1 may be
// shaded while other tiles of batch k still are, and the front end of the next batch runs
// beside both. Each pixel must still see its fragments in submission order, which a scene
// where the last face wins every pixel (no depth test) shows directly: any tile shaded out of
// order shows an earlier face.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

std::vector<PipelineConfig> overlapping_configs() {
    std::vector<PipelineConfig> configs;
    for (int threads : {1, 2, 3, 4, 6})
        for (int batch : {1, 3, 17, 64})
            for (int tile : {8, 32}) configs.push_back({threads, tile, batch});
    return configs;
}

TEST(OverlappedBatches, TinyBatchesKeepEveryPixelsOrderAtEveryThreadCount) {
    const int w = 150, h = 90;
    const Mesh soup = soup_2d(77, w, h, 500);
    const DrawState state = last_face_wins();
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, soup.vertices, soup.indices, state);
    };
    expect_matches_reference("last face wins", w, h, scene, overlapping_configs());
}

// Runs of batches with nothing on screen between batches that cover the whole target: a batch
// without an active tile is done as soon as its front end is, and the batches after it must not
// overtake the ones before it.
TEST(OverlappedBatches, BatchesWithoutTilesBetweenFullOnesKeepTheOrder) {
    const int w = 97, h = 61;
    std::mt19937 rng(5);
    Mesh m;
    const vec4 off[3] = {{3.0f, 3.0f, 0, 1}, {4.0f, 3.0f, 0, 1}, {3.0f, 4.0f, 0, 1}};
    for (uint32_t id = 1; id <= 120; ++id) {
        if (id % 7 < 4) {
            m.add_triangle(off[0], off[1], off[2], id, rng);  // outside the clip volume
        } else {
            // Alternate halves of a screen-covering triangle pair, so every tile sees many.
            const bool upper = id % 2 == 0;
            m.add_triangle({-1.2f, -1.2f, 0, 1}, {upper ? -1.2f : 3.5f, 3.5f, 0, 1},
                           {upper ? 3.5f : 1.2f, upper ? 1.2f : -1.2f, 0, 1}, id, rng);
        }
    }
    const DrawState state = last_face_wins();
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        c.draw(s, m.vertices, m.indices, state);
        c.draw(s, m.vertices, m.indices, state);  // the tiles' sequences go on over draws
    };
    expect_matches_reference("runs of empty batches", w, h, scene, overlapping_configs());
}

}  // namespace
}  // namespace tessera::test
