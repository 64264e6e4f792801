// Binning (seed section 3.2): a face goes into its chunk's bin of every tile in its bounding
// box that the three half-spaces do not reject.
#include "bin/binner.h"

#include <algorithm>

#include "geometry/edge_bounds.h"

namespace tessera::detail {

namespace {

// kSamples: bounds over the tiles' samples (sample_reach), compiled apart so that one-sample
// draws pay nothing for it (a million small faces bin 20% slower with the spread computed).
template <bool kSamples>
void bin_face_to_tiles(const RasterFace& face, uint32_t index, const TileGrid& grid,
                       BinnedChunk& chunk, TileQueue& queue, WorkerState& worker) {
    const int shift = grid.tile_shift, size = grid.tile_size;
    const int tx0 = face.min_x >> shift, tx1 = face.max_x >> shift;
    const int ty0 = face.min_y >> shift, ty1 = face.max_y >> shift;
    auto add = [&](int tx, int ty, bool accepted) __attribute__((always_inline)) {
        const uint32_t tile = uint32_t(ty * grid.columns + tx);
        std::vector<uint32_t>& bin = chunk.bins[tile];
        if (bin.empty()) chunk.binned_tiles.push_back(tile);
        bin.push_back(index | (accepted ? kBinAccepted : 0u));
        ++worker.bin_entries;
        // Read before the exchange: after its first face a tile is already queued, and a
        // plain load keeps the workers from fighting over the flag's cache line.
        std::atomic<uint8_t>& queued = queue.queued[tile];
        if (queued.load(std::memory_order_relaxed) == 0 &&
            queued.exchange(1, std::memory_order_relaxed) == 0)
            queue.tiles[queue.size.fetch_add(1, std::memory_order_relaxed)] = tile;
    };
    // A face whose box lies in one tile, smaller than the tile (most faces of a detailed
    // scene): binned there without testing its edges on the tile. A tile the edges would
    // reject holds no pixel of the face, which the rasterizer then finds; the bins stay a
    // superset of the coverage, as they must.
    if (tx0 == tx1 && ty0 == ty1 &&
        (face.max_x - face.min_x < size - 1 || face.max_y - face.min_y < size - 1)) {
        add(tx0, ty0, false);
        ++worker.binned;
        return;
    }
    bool any = false;
    for (int ty = ty0; ty <= ty1; ++ty) {
        const int py0 = ty << shift, py1 = std::min(py0 + size, grid.height) - 1;
        for (int tx = tx0; tx <= tx1; ++tx) {
            const int px0 = tx << shift, px1 = std::min(px0 + size, grid.width) - 1;
            // A tile cut by the target's border is never "whole": its blocks are tested. Nor is
            // one the face's box does not cover (a pixel centre outside the box is outside the
            // face), which spares small faces the test.
            bool accepted = px1 - px0 + 1 == size && py1 - py0 + 1 == size && face.min_x <= px0 &&
                            face.max_x >= px1 && face.min_y <= py0 && face.max_y >= py1;
            bool rejected = false;
            // With samples, bounds over the tile's samples: accepted means every sample.
            for (const EdgeFunction& e : face.edge) {
                const int64_t spread = kSamples ? sample_spread(e, grid.sample_reach) : 0;
                if (edge_max(e, px0, py0, px1, py1) + spread < 0) rejected = true;
                if (accepted && edge_min(e, px0, py0, px1, py1) - spread < 0) accepted = false;
            }
            if (rejected) continue;
            add(tx, ty, accepted);
            any = true;
        }
    }
    if (any) ++worker.binned;
}

}  // namespace

void bin_face(const RasterFace& face, uint32_t index, const TileGrid& grid, BinnedChunk& chunk,
              TileQueue& queue, WorkerState& worker) {
    if (grid.sample_reach == 0)
        bin_face_to_tiles<false>(face, index, grid, chunk, queue, worker);
    else
        bin_face_to_tiles<true>(face, index, grid, chunk, queue, worker);
}

}  // namespace tessera::detail
