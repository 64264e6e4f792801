// One draw through the fast pipeline, whatever the shader: the draw cut into batches, each
// batch's front end (vertex stage and binning) cut into chunks that the workers take from a
// shared counter, and each batch's active tiles rasterized and shaded. With several batches and
// no memory budget the batches overlap (pipeline/overlapped_batches.cpp); otherwise each batch
// runs as the seed's phases with a barrier between them (front end, rasterization, fragments).
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "pipeline/pipeline_context.h"
#include "tessera/kernel/shader_kernels.h"
#include "tessera/status.h"

namespace tessera::detail {

Result<DrawStats> run_draw(PipelineContext& context, const PendingDraw& draw);

// The draws in order, each draw's stats or the first error (the draws before it are done, the
// ones after it are not). Consecutive draws to the same target run as one overlapped schedule
// (no memory budget): the batches of the next draw start while the last tiles of the one
// before are shaded. A draw to another target waits for every draw before it, as it may
// sample their target.
Result<std::vector<DrawStats>> run_draws(PipelineContext& context,
                                         std::span<const PendingDraw> draws);

// The vertex stage and binning of triangles [begin, end) into `chunk` (its faces and bins) and
// the batch's tile queue, timed into the worker's vertex_ms and binning_ms.
void vertex_and_bin(const ShaderKernels& kernels, const void* shader, const void* vertices,
                    const Indices& indices, size_t begin, size_t end, uint32_t instance,
                    const DrawState& state, const TargetShape& shape, const TileGrid& grid,
                    BinnedChunk& chunk, TileQueue& queue, WorkerState& worker, DrawStats& stats);

// The fragment kernel for the draw's state: depth mode (none without a depth target or for
// `always` without writes, less on its own, any other function through DepthTest's masks) and
// the depth and colour writes.
ShaderKernels::TileKernel choose_tile_kernel(const ShaderKernels& kernels, const DrawState& state,
                                             const Framebuffer& target);

// What the batch loops need of a draw.
struct DrawWork {
    const ShaderKernels& kernels;
    const void* shader;
    const void* vertices;
    const Indices& indices;
    const DrawState& state;
    TargetShape shape;
    const Framebuffer* target;
    ShaderKernels::TileKernel shade_tile;
    TileStats* tile_stats;  // null unless enabled
    size_t triangles, batch_triangles, batches;
    size_t index;  // in the run of draws: the workers' run_stats entry
    // An instance of the draw: given to the vertex shader, and the vertex caches' key (unique
    // in the run: the instances of one draw share `index`, not their vertices).
    uint32_t instance = 0;
    size_t cache_key = 0;

    // Triangles [begin, end) of chunk c of batch k (of `chunks`).
    void chunk_range(size_t k, int c, int chunks, size_t& begin, size_t& end) const {
        const size_t first = k * batch_triangles;
        const size_t count = std::min(batch_triangles, triangles - first);
        begin = first + count * size_t(c) / size_t(chunks);
        end = first + count * size_t(c + 1) / size_t(chunks);
    }
    // The front end of chunk c of batch k into `slot`.
    void front_end(size_t k, int c, const TileGrid& grid, BatchSlot& slot,
                   WorkerState& worker) const;
    // Rasterizes and shades one tile of the batch in `slot` (its masks in the worker's buffer
    // only meanwhile), timed into the worker's raster_ms and fragment_ms.
    void back_end(const PipelineContext& context, uint32_t tile, BatchSlot& slot,
                  WorkerState& worker) const;
    // What the fragment stage needs to shade the tiles of the batch in `slot`.
    TileJob tile_job(const BatchSlot& slot, int tile_size) const;
};

// Every batch of the draws (to one target), in order, with the batches overlapping: the front
// end of batch k + 1 runs while batch k's tiles are shaded, and a tile of batch k + 1 is
// rasterized and shaded as soon as that tile of batch k is done, so no worker waits at a
// barrier while another holds work. Per pixel the draws' order is kept. Returns the active
// tiles of all batches; rethrows the first exception of any worker after all have stopped.
uint64_t run_batches_overlapped(PipelineContext& context, std::span<const DrawWork> draws);

// Adds the workers' counters to the pipeline's (and clears them): the stages'
// times are the largest of any worker's unless the phase times are given.
void collect_counters(PipelineContext& context, size_t batches, uint64_t tiles_active,
                      const double* raster_ms = nullptr, const double* fragment_ms = nullptr);

}  // namespace tessera::detail
