// The fast pipeline's long-lived state: tile grid, per-worker buffers, and their bookkeeping
// between batches.
#include "pipeline/pipeline_context.h"

#include "raster/rasterizer.h"

namespace tessera::detail {

void TileGrid::resize(int target_width, int target_height) {
    width = target_width;
    height = target_height;
    columns = columns_for(width);
    rows = rows_for(height);
    const int n = tile_count();
    queued = std::make_unique<std::atomic<uint8_t>[]>(size_t(n));
    for (int i = 0; i < n; ++i) queued[i].store(0, std::memory_order_relaxed);
    masks = std::vector<std::vector<CoverageSpan>>(size_t(n));
    queue = std::vector<uint32_t>(size_t(n), 0);
    queue_size.store(0);
    next_tile.store(0);
}

PipelineContext::PipelineContext(const PipelineConfig& c, simd::Isa kernel_isa)
    : config(c),
      isa(kernel_isa),
      rasterizer(rasterizer_for(kernel_isa)),
      pool(c.threads),
      workers(size_t(c.threads)) {
    grid.tile_size = c.tile_size;
    grid.tile_shift = 0;
    while ((1 << grid.tile_shift) < c.tile_size) ++grid.tile_shift;
    for (const WorkerState& w : workers) worker_faces.push_back(&w.faces);
}

void begin_batch(PipelineContext& context) {
    for (WorkerState& w : context.workers) {
        for (uint32_t tile : w.binned_tiles) w.bins[tile].clear();
        w.binned_tiles.clear();
        w.faces.clear();
        w.coverage.clear();
    }
    TileGrid& grid = context.grid;
    const uint32_t active = grid.queue_size.load();
    for (uint32_t i = 0; i < active; ++i) {
        const uint32_t tile = grid.queue[i];
        grid.queued[tile].store(0, std::memory_order_relaxed);
        grid.masks[tile].clear();
    }
    grid.queue_size.store(0);
    grid.next_tile.store(0);
}

TileStats* prepare_tile_stats(PipelineContext& context, const Framebuffer& target) {
    TileStatsState& t = context.tile_stats;
    const TileGrid& grid = context.grid;
    if (t.color != target.color || t.depth != target.depth || t.width != grid.width ||
        t.height != grid.height || t.tiles.size() != size_t(grid.tile_count())) {
        t.tiles.assign(size_t(grid.tile_count()), TileStats{});
        t.color = target.color;
        t.depth = target.depth;
        t.width = grid.width;
        t.height = grid.height;
        t.columns = grid.columns;
        t.rows = grid.rows;
    }
    return t.tiles.data();
}

size_t held_memory_bytes(const PipelineContext& context) {
    size_t bytes = 0;
    for (const WorkerState& w : context.workers) {
        bytes += w.faces.raster.capacity() * sizeof(RasterFace) + w.faces.shading.capacity();
        bytes += w.bins.capacity() * sizeof(w.bins[0]) + w.binned_tiles.capacity() * 4;
        for (const auto& bin : w.bins) bytes += bin.capacity() * sizeof(uint32_t);
        bytes += w.coverage.segment_count() * kCoverageSegmentBytes;
        bytes += w.cache_tags.capacity() * 4 + w.cache_data.capacity() * sizeof(float);
        bytes += w.cache_class.capacity() * sizeof(VertexClass);
    }
    bytes += context.tile_stats.tiles.capacity() * sizeof(TileStats);
    const TileGrid& grid = context.grid;
    bytes += grid.queue.capacity() * 4 + size_t(grid.tile_count()) * sizeof(grid.queued[0]);
    bytes += grid.masks.capacity() * sizeof(grid.masks[0]);
    for (const auto& spans : grid.masks) bytes += spans.capacity() * sizeof(spans[0]);
    return bytes;
}

void release_draw_buffers(PipelineContext& context) {
    for (WorkerState& w : context.workers) {
        const size_t stride = w.faces.stride;
        w = WorkerState{};
        w.faces.stride = stride;
    }
    TileGrid& grid = context.grid;
    grid.width = grid.height = grid.columns = grid.rows = 0;  // the next draw builds a new grid
    grid.queued.reset();
    // Move-assigned, not `= {}`, which would keep the capacity.
    grid.masks = std::vector<std::vector<CoverageSpan>>();
    grid.queue = std::vector<uint32_t>();
    grid.queue_size.store(0);
    grid.next_tile.store(0);
    context.tile_stats.tiles = std::vector<TileStats>();
    context.tile_stats.width = context.tile_stats.height = 0;
    context.tile_stats.columns = context.tile_stats.rows = 0;
}

}  // namespace tessera::detail
