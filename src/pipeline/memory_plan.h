// How much memory a draw takes before its first batch, and the batch size that fits: the one
// description that both prepare_draw allocates from and the memory budget is checked against.
#pragma once

#include <cstddef>

#include "pipeline/pipeline_context.h"
#include "tessera/status.h"

namespace tessera::detail {

// The buffers a draw sizes before its first batch, from the target size, the batch and the
// shader's varyings: the one description that both prepare_draw allocates from and the memory
// budget is checked against. Per worker: the vertex cache. Per batch slot (one batch in flight
// each): per chunk, bins (one vector per tile), the list of binned tiles, and face and shading
// buffers for one face per triangle of the chunk; the tile queue. Shared: the tiles' sequence
// counters and tile statistics. What grows past this during a batch depends on the geometry:
// triangles clipped into several faces, bin entries (faces x tiles touched), coverage masks and
// their spans.
struct DrawMemoryPlan {
    int workers = 0, tiles = 0;
    int slots = 1;                  // batches in flight (batch_slots)
    int chunks = 1;                 // front-end chunks of a batch
    size_t batch_triangles = 0;     // the batch size of the draw
    size_t reserved_triangles = 0;  // faces reserved per batch: min(batch, the draw's triangles)
    int varying_count = 0;
    size_t shading_stride = 0;
    bool tile_stats = false;

    // Triangles of chunk c of a full batch.
    size_t chunk(int c) const {
        const size_t n = reserved_triangles, k = size_t(chunks);
        return n * size_t(c + 1) / k - n * size_t(c) / k;
    }
    size_t cache_floats() const;
    size_t shared_bytes() const;        // the tiles' sequences, tile statistics, the slot list
    size_t slot_fixed_bytes() const;    // per slot, whatever the batch
    size_t worker_fixed_bytes() const;  // per worker, whatever the batch
    size_t bytes_per_triangle() const;  // faces and shading of one reserved triangle in a slot
    size_t fixed_bytes() const;         // all but the faces
    size_t total_bytes() const {
        return fixed_bytes() + size_t(slots) * reserved_triangles * bytes_per_triangle();
    }
};

// The plan of a draw of `triangles` triangles in batches of `batch` to a width x height target.
// Batches overlap (batch_slots) when there are several and no memory budget: under a budget each
// batch is rasterized whole before any of it is shaded, so that the growth is checked first.
DrawMemoryPlan plan_draw_memory(const PipelineContext& context, int width, int height, size_t batch,
                                size_t triangles, int varying_count, size_t shading_stride);

// Batches in flight at once when a run of draws has `batches` in all, each holding up to
// `reserved` of batches of `batch_triangles`: one with one worker or under a memory budget;
// else four, so that a worker another process holds up with a batch's last tile leaves the
// others three batches to go on with (a scene of many small draws, each a batch, needs that
// depth). Batches smaller than the batch size (instances or draws of fewer triangles) get more
// slots, up to kMaxBatchSlots, so that as many triangles are ahead as four full batches hold.
inline constexpr size_t kFullBatchSlots = 4;
inline constexpr size_t kMaxBatchSlots = 16;
int batch_slots(const PipelineContext& context, size_t batches, size_t reserved,
                size_t batch_triangles);

// Front-end chunks of a batch: one per worker alone; with several, enough that a worker slowed
// by another process leaves little for the others to wait for, but not so small that the
// vertex cache loses its reuse at each chunk's start.
int chunks_per_batch(int workers, size_t batch_triangles);

// Triangles per batch when the configuration leaves it open: enough that each worker's share
// of faces, bins and vertex cache fills about its L2 cache (seed Figure 4.1).
size_t default_batch_triangles(int workers, size_t bytes_per_triangle);

// The draw's batch size (the configured one, or automatic: L2-sized, shrunk to fit the memory
// budget) and its memory plan; out_of_memory when the plan exceeds the budget.
Status choose_draw_plan(const PipelineContext& context, int width, int height, size_t triangles,
                        int varying_count, size_t shading_stride, DrawMemoryPlan& plan);

// Pipeline::required_memory_bytes: the total of the plan choose_draw_plan makes.
Result<size_t> required_memory_bytes(const PipelineContext& context, int width, int height,
                                     size_t triangles, int varying_count, size_t shading_stride);

// Sizes the buffers as `plan` describes them: the grid, the slots with their chunks' per-tile
// bins and their queues for the target, the vertex caches (reset), and face and shading buffers
// for the plan's reserved triangles per batch. Throws std::bad_alloc.
void prepare_draw(PipelineContext& context, int width, int height, const DrawMemoryPlan& plan);

}  // namespace tessera::detail
