// The fast pipeline's long-lived state: tile grid, batch slots, per-worker buffers, and their
// bookkeeping between batches.
#include "pipeline/pipeline_context.h"

#include "pipeline/submission.h"
#include "raster/rasterizer.h"

namespace tessera::detail {

PipelineContext::PipelineContext(const PipelineConfig& c, simd::Isa kernel_isa)
    : config(c),
      isa(kernel_isa),
      rasterizer(rasterizer_for(kernel_isa)),
      pool(c.threads),
      workers(size_t(c.threads)) {
    grid.tile_size = c.tile_size;
    grid.tile_shift = 0;
    while ((1 << grid.tile_shift) < c.tile_size) ++grid.tile_shift;
    submission = std::make_unique<Submission>(*this);
}

PipelineContext::~PipelineContext() { submission.reset(); }

void reset_slot(BatchSlot& slot, size_t batch) {
    for (BinnedChunk& chunk : slot.chunks) {
        for (uint32_t tile : chunk.binned_tiles) chunk.bins[tile].clear();
        chunk.binned_tiles.clear();
        chunk.faces.clear();
    }
    TileQueue& queue = slot.queue;
    const uint32_t active = queue.size.load();
    for (uint32_t i = 0; i < active; ++i) {
        const uint32_t tile = queue.tiles[i];
        queue.queued[tile].store(0, std::memory_order_relaxed);
        queue.masks[tile].clear();
    }
    queue.size.store(0);
    queue.next.store(0);
    slot.chunks_done.store(0);
    slot.active.store(0);
    slot.tiles_done.store(0);
    slot.claim.store(uint64_t(batch) << 32);
    slot.holds.store(batch, std::memory_order_release);
}

void reset_batches(PipelineContext& context) {
    for (WorkerState& w : context.workers) w.coverage.clear();
    for (size_t i = 0; i < context.slots.size(); ++i) reset_slot(*context.slots[i], i);
    const int tiles = context.grid.tile_count();
    if (context.tile_completed) {
        for (int t = 0; t < tiles; ++t) {
            context.tile_activations[size_t(t)] = 0;
            context.tile_completed[t].store(0, std::memory_order_relaxed);
        }
    }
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
        bytes += w.coverage.segment_count() * kCoverageSegmentBytes;
        bytes += w.cache_tags.capacity() * 4 + w.cache_data.capacity() * sizeof(float);
        bytes += w.cache_class.capacity() * sizeof(VertexClass);
    }
    const size_t tiles = size_t(context.grid.tile_count());
    for (const std::unique_ptr<BatchSlot>& slot : context.slots) {
        for (const BinnedChunk& c : slot->chunks) {
            bytes += c.faces.raster.capacity() * sizeof(RasterFace) + c.faces.shading.capacity();
            bytes += c.bins.capacity() * sizeof(c.bins[0]) + c.binned_tiles.capacity() * 4;
            for (const auto& bin : c.bins) bytes += bin.capacity() * sizeof(uint32_t);
        }
        bytes += slot->chunks.capacity() * sizeof(BinnedChunk);
        bytes += slot->chunk_faces.capacity() * sizeof(const FaceBuffer*);
        const TileQueue& q = slot->queue;
        bytes += q.tiles.capacity() * 4 + slot->ticket.capacity() * 4;
        if (q.queued) bytes += tiles * sizeof(q.queued[0]);
        bytes += q.masks.capacity() * sizeof(q.masks[0]);
        for (const auto& spans : q.masks) bytes += spans.capacity() * sizeof(spans[0]);
    }
    bytes += context.slots.capacity() * sizeof(context.slots[0]);
    bytes += context.slots.size() * sizeof(BatchSlot);
    bytes += context.tile_activations.capacity() * 4;
    if (context.tile_completed) bytes += tiles * sizeof(context.tile_completed[0]);
    bytes += context.tile_stats.tiles.capacity() * sizeof(TileStats);
    return bytes;
}

void release_draw_buffers(PipelineContext& context) {
    for (WorkerState& w : context.workers) w = WorkerState{};
    TileGrid& grid = context.grid;
    grid.width = grid.height = grid.columns = grid.rows = 0;  // the next draw builds a new grid
    // Move-assigned, not `= {}`, which would keep the capacity.
    context.slots = std::vector<std::unique_ptr<BatchSlot>>();
    context.tile_activations = std::vector<uint32_t>();
    context.tile_completed.reset();
    context.tile_stats.tiles = std::vector<TileStats>();
    context.tile_stats.width = context.tile_stats.height = 0;
    context.tile_stats.columns = context.tile_stats.rows = 0;
}

}  // namespace tessera::detail
