// How much memory a draw takes before its first batch, and the batch size that fits: the one
// description that both prepare_draw allocates from and the memory budget is checked against.
#pragma once

#include <cstddef>

#include "pipeline/pipeline_context.h"
#include "tessera/status.h"

namespace tessera::detail {

// The buffers a draw sizes before its first batch, from the target size, the batch and the
// shader's varyings: the one description that both prepare_draw allocates from and the memory
// budget is checked against. Per worker: bins (one vector per tile), the list of binned tiles,
// the vertex cache, and face and shading buffers for one face per triangle of its slice of the
// batch; shared: the tile grid (queue flags, mask spans, queue) and tile statistics. What grows
// past this during a batch depends on the geometry: triangles clipped into several faces, bin
// entries (faces x tiles touched), coverage masks and their spans.
struct DrawMemoryPlan {
    int workers = 0, tiles = 0;
    size_t batch_triangles = 0;     // the batch size of the draw
    size_t reserved_triangles = 0;  // faces reserved per batch: min(batch, the draw's triangles)
    int varying_count = 0;
    size_t shading_stride = 0;
    bool tile_stats = false;

    // Triangles of worker w's slice of a full batch (the draw's split of a batch).
    size_t slice(int w) const {
        const size_t n = reserved_triangles, k = size_t(workers);
        return n * size_t(w + 1) / k - n * size_t(w) / k;
    }
    size_t cache_floats() const;
    size_t grid_bytes() const;          // shared by the workers
    size_t worker_fixed_bytes() const;  // per worker, whatever the batch
    size_t bytes_per_triangle() const;  // faces and shading of one reserved triangle
    size_t fixed_bytes() const;         // all but the faces: grid_bytes + workers x fixed
    size_t total_bytes() const { return fixed_bytes() + reserved_triangles * bytes_per_triangle(); }
};

// The plan of a draw of `triangles` triangles in batches of `batch` to a width x height target.
DrawMemoryPlan plan_draw_memory(const PipelineContext& context, int width, int height, size_t batch,
                                size_t triangles, int varying_count, size_t shading_stride);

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

// Sizes the buffers as plan_draw_memory describes them: the grid and the workers' per-tile bins
// for the target, the vertex caches (reset), and face and shading buffers for
// `reserved_triangles` per batch. Throws std::bad_alloc.
void prepare_draw(PipelineContext& context, int width, int height, int varying_count,
                  size_t shading_stride, size_t reserved_triangles = 0);

}  // namespace tessera::detail
