// rasterize_tile for avx512: 16-lane pixel groups, compiled for sse4.1,avx2,fma,avx512f whatever
// the library's flags (Pipeline::create picks it when the CPU has them).
#include <algorithm>

#include "geometry/edge_bounds.h"
#include "pipeline/pipeline_context.h"
#include "raster/rasterizer.h"
#include "tessera/simd/avx512.h"
#include "tessera/simd/pixel_group.h"
#include "tessera/simd/target.h"

TESSERA_TARGET_PUSH("sse4.1,avx2,fma,avx512f")

#include "raster/rasterize_tile.h"

namespace tessera::detail {

void rasterize_tile_avx512(uint32_t tile, const TileGrid& grid, const TargetShape& shape,
                           bool exact_boxes, BatchSlot& batch, WorkerState& out) {
    rasterize_tile_for_lanes<16>(tile, grid, shape, exact_boxes, batch, out);
}

}  // namespace tessera::detail

TESSERA_TARGET_POP()
