// Binning (seed section 3.2): the faces of a chunk of a batch into that chunk's bins.
#pragma once

#include <cstdint>

#include "pipeline/pipeline_context.h"

namespace tessera::detail {

// Puts the face (already in the chunk's face buffer at `index`) into the chunk's bins of every
// tile its bounding box touches that the three edges do not reject, marking tiles it covers
// entirely, and counts it in `worker`. The first face binned to a tile in a batch puts the tile
// on the batch's queue. On a multisampled target (TileGrid::sample_reach) the edges are bounded
// over the tiles' samples (for lines and points, whose boxes are exact, that only keeps a tile
// their rasterization then finds empty).
void bin_face(const RasterFace& face, uint32_t index, const TileGrid& grid, BinnedChunk& chunk,
              TileQueue& queue, WorkerState& worker);

}  // namespace tessera::detail
