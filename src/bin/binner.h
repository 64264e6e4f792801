// Binning (seed section 3.2): the faces of a worker's slice into that worker's bins.
#pragma once

#include <cstdint>

#include "pipeline/pipeline_context.h"

namespace tessera::detail {

// Puts the face (already in worker `w`'s face buffer at `index`) into the bins of every tile its
// bounding box touches that the three edges do not reject, marking tiles it covers entirely.
// The first face binned to a tile in a batch puts the tile on the queue.
void bin_face(const RasterFace& face, uint32_t index, WorkerState& worker, TileGrid& grid);

}  // namespace tessera::detail
