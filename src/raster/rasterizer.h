// Rasterization (seed section 3.3) of one tile of the active-tile queue, compiled once per ISA
// (rasterizer_<isa>.cpp around rasterize_tile.h); the pipeline picks one at creation.
#pragma once

#include <cstdint>

#include "pipeline/pipeline_context.h"
#include "tessera/simd/isa.h"

namespace tessera::detail {

// Every chunk's bin of the tile in the batch, in chunk order (submission order), emitting
// coverage masks into `out` and recording their spans in the batch's queue. All of them emit the
// same masks.
// No mask holds a pixel outside the draw's drawable rectangle (TargetShape::drawable). With
// `exact_boxes` (lines and points: LineSetup) none holds a pixel outside its face's box either.
// On a multisampled target (TargetShape::samples) triangles are tested at the samples: a block
// whose samples differ gets a samples mask and its sample masks (MaskKind); lines and points
// cover every sample of the pixels they cover.
using RasterizeTile = void (*)(uint32_t tile, const TileGrid& grid, const TargetShape& shape,
                               bool exact_boxes, BatchSlot& batch, WorkerState& out);

void rasterize_tile_scalar(uint32_t tile, const TileGrid& grid, const TargetShape& shape,
                           bool exact_boxes, BatchSlot& batch, WorkerState& out);
void rasterize_tile_sse4(uint32_t tile, const TileGrid& grid, const TargetShape& shape,
                         bool exact_boxes, BatchSlot& batch, WorkerState& out);
void rasterize_tile_avx2(uint32_t tile, const TileGrid& grid, const TargetShape& shape,
                         bool exact_boxes, BatchSlot& batch, WorkerState& out);
void rasterize_tile_avx512(uint32_t tile, const TileGrid& grid, const TargetShape& shape,
                           bool exact_boxes, BatchSlot& batch, WorkerState& out);

inline RasterizeTile rasterizer_for(simd::Isa isa) {
    switch (isa) {
        case simd::Isa::scalar:
            return &rasterize_tile_scalar;
        case simd::Isa::sse4:
            return &rasterize_tile_sse4;
        case simd::Isa::avx2:
            return &rasterize_tile_avx2;
        case simd::Isa::avx512:
            return &rasterize_tile_avx512;
    }
    return &rasterize_tile_scalar;
}

// With the pipeline's rasterizer.
inline void rasterize_tile(const PipelineContext& context, uint32_t tile, const TargetShape& shape,
                           bool exact_boxes, BatchSlot& batch, WorkerState& out) {
    context.rasterizer(tile, context.grid, shape, exact_boxes, batch, out);
}

}  // namespace tessera::detail
