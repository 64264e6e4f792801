// Rasterization (seed section 3.3) of one tile of the active-tile queue.
#pragma once

#include <cstdint>

#include "pipeline/pipeline_context.h"

namespace tessera::detail {

// Every worker's bin of the tile in worker order (submission order), emitting coverage masks
// into `out` and recording their spans for the tile.
void rasterize_tile(uint32_t tile, PipelineContext& context, WorkerState& out);

}  // namespace tessera::detail
