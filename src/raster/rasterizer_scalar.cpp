// rasterize_tile for any x86-64: one pixel at a time, in the lanes' scalar form.
#include "raster/rasterizer.h"

#include "raster/rasterize_tile.h"

namespace tessera::detail {

void rasterize_tile_scalar(uint32_t tile, const TileGrid& grid, const TargetShape& shape,
                           bool exact_boxes, BatchSlot& batch, WorkerState& out) {
    rasterize_tile_for_lanes<1>(tile, grid, shape, exact_boxes, batch, out);
}

}  // namespace tessera::detail
