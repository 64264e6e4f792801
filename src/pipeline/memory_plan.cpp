// A draw's memory plan and batch size, and the buffers sized from them.
#include "pipeline/memory_plan.h"

#include <unistd.h>

#include <algorithm>
#include <string>

namespace tessera::detail {

size_t default_batch_triangles(int workers, size_t bytes_per_triangle) {
    long l2 = sysconf(_SC_LEVEL2_CACHE_SIZE);
    if (l2 <= 0) l2 = 1 << 20;
    const size_t per_worker = size_t(l2) / std::max<size_t>(bytes_per_triangle, 1);
    return std::clamp<size_t>(per_worker * size_t(workers), 256, 1 << 20);
}

size_t DrawMemoryPlan::cache_floats() const {
    return size_t(kVertexCacheSize) * size_t(4 + varying_count);
}

size_t DrawMemoryPlan::shared_bytes() const {
    const size_t n = size_t(tiles);
    size_t bytes = n * (sizeof(uint32_t) + sizeof(std::atomic<uint32_t>));
    if (tile_stats) bytes += n * sizeof(TileStats);
    return bytes + size_t(slots) * (sizeof(std::unique_ptr<BatchSlot>) + sizeof(BatchSlot));
}

size_t DrawMemoryPlan::slot_fixed_bytes() const {
    const size_t n = size_t(tiles), k = size_t(chunks);
    const size_t chunk_bytes = n * (sizeof(std::vector<uint32_t>) + sizeof(uint32_t));
    const size_t queue_bytes = n * (sizeof(std::atomic<uint8_t>) +
                                    sizeof(std::vector<CoverageSpan>) + 2 * sizeof(uint32_t));
    return k * (sizeof(BinnedChunk) + sizeof(const FaceBuffer*) + chunk_bytes) + queue_bytes;
}

size_t DrawMemoryPlan::worker_fixed_bytes() const {
    return kVertexCacheSize * (sizeof(uint32_t) + sizeof(VertexClass)) +
           cache_floats() * sizeof(float);
}

size_t DrawMemoryPlan::bytes_per_triangle() const { return sizeof(RasterFace) + shading_stride; }

size_t DrawMemoryPlan::fixed_bytes() const {
    return shared_bytes() + size_t(slots) * slot_fixed_bytes() +
           size_t(workers) * worker_fixed_bytes();
}

int batch_slots(const PipelineContext& context, size_t batches, size_t reserved,
                size_t batch_triangles) {
    // Overlap needs a second worker and a second batch; a budget keeps the batches apart.
    if (context.config.memory_budget_bytes != 0 || context.workers.size() < 2) return 1;
    const size_t slots =
        std::clamp<size_t>(kFullBatchSlots * batch_triangles / std::max<size_t>(reserved, 1),
                           kFullBatchSlots, kMaxBatchSlots);
    return int(std::clamp<size_t>(batches, 1, slots));
}

int chunks_per_batch(int workers, size_t batch_triangles) {
    if (workers == 1) return 1;
    constexpr size_t kLeastChunk = 1024;  // triangles
    const size_t by_size = std::max<size_t>(1, batch_triangles / kLeastChunk);
    // A mask names its face's chunk in the 8 bits above kFaceIndexBits.
    return int(
        std::clamp<size_t>(by_size, size_t(workers), std::min<size_t>(4 * size_t(workers), 255)));
}

DrawMemoryPlan plan_draw_memory(const PipelineContext& context, int width, int height, size_t batch,
                                size_t triangles, int varying_count, size_t shading_stride) {
    DrawMemoryPlan plan;
    plan.workers = int(context.workers.size());
    plan.tiles = context.grid.columns_for(width) * context.grid.rows_for(height);
    plan.batch_triangles = batch;
    plan.reserved_triangles = std::min(batch, triangles);
    plan.slots = batch_slots(context, (triangles + batch - 1) / std::max<size_t>(batch, 1),
                             plan.reserved_triangles, batch);
    plan.chunks = chunks_per_batch(plan.workers, plan.reserved_triangles);
    plan.varying_count = varying_count;
    plan.shading_stride = shading_stride;
    plan.tile_stats = context.tile_stats.enabled;
    return plan;
}

Status choose_draw_plan(const PipelineContext& context, int width, int height, size_t triangles,
                        int varying_count, size_t shading_stride, DrawMemoryPlan& plan) {
    const size_t budget = context.config.memory_budget_bytes;
    const int workers = int(context.workers.size());
    size_t batch = size_t(context.config.batch_triangles);
    plan = plan_draw_memory(context, width, height, std::max<size_t>(batch, 1), triangles,
                            varying_count, shading_stride);
    if (batch == 0) {
        batch = default_batch_triangles(
            workers, plan.bytes_per_triangle() + 3 * sizeof(float) * size_t(4 + varying_count));
        // Under a budget the automatic batch shrinks to take at most half of what the fixed
        // buffers and one coverage segment per worker (the least a rasterizing worker takes)
        // leave, the other half kept for what else grows with the geometry (bin entries, more
        // coverage masks, clipped faces).
        const size_t reserve = plan.fixed_bytes() + size_t(workers) * kCoverageSegmentBytes;
        if (budget != 0 && budget > reserve)
            batch =
                std::clamp<size_t>((budget - reserve) / 2 / plan.bytes_per_triangle(), 1, batch);
        plan = plan_draw_memory(context, width, height, batch, triangles, varying_count,
                                shading_stride);
    }
    if (budget != 0 && plan.total_bytes() > budget) {
        return {ErrorCode::out_of_memory,
                "draw: the pipeline's buffers need " + std::to_string(plan.total_bytes()) +
                    " bytes (a " + std::to_string(width) + "x" + std::to_string(height) +
                    " target in " + std::to_string(plan.tiles) + " tiles, batches of " +
                    std::to_string(plan.reserved_triangles) + " triangles, " +
                    std::to_string(workers) + " workers), over the memory budget of " +
                    std::to_string(budget) + " bytes; nothing was drawn"};
    }
    return Status::success();
}

Result<size_t> required_memory_bytes(const PipelineContext& context, int width, int height,
                                     size_t triangles, int varying_count, size_t shading_stride) {
    if (Status s = check_image_size(width, height, "target"); !s.ok()) return s;
    DrawMemoryPlan plan;
    // Over the budget or not, the plan is what the draw would need.
    (void)choose_draw_plan(context, width, height, triangles, varying_count, shading_stride, plan);
    return plan.total_bytes();
}

void prepare_draw(PipelineContext& context, int width, int height, const DrawMemoryPlan& plan) {
    TileGrid& grid = context.grid;
    const size_t tiles = size_t(plan.tiles);
    const bool new_grid = grid.width != width || grid.height != height;
    if (new_grid) {
        grid.width = width;
        grid.height = height;
        grid.columns = grid.columns_for(width);
        grid.rows = grid.rows_for(height);
        // New arrays rather than assign(): the old grid's capacity is released.
        context.slots = std::vector<std::unique_ptr<BatchSlot>>();
        // Kept from draw to draw: after a draw every tile has as many batches done as active.
        context.tile_activations = std::vector<uint32_t>(tiles, 0);
        context.tile_completed = std::make_unique<std::atomic<uint32_t>[]>(tiles);
    }
    if (context.slots.size() != size_t(plan.slots)) {
        std::vector<std::unique_ptr<BatchSlot>> slots(size_t(plan.slots));
        for (size_t s = 0; s < slots.size(); ++s)
            slots[s] = s < context.slots.size() ? std::move(context.slots[s])
                                                : std::make_unique<BatchSlot>();
        context.slots = std::move(slots);
    }
    for (std::unique_ptr<BatchSlot>& slot : context.slots) {
        TileQueue& q = slot->queue;
        if (!q.queued) {
            q.queued = std::make_unique<std::atomic<uint8_t>[]>(tiles);
            q.masks = std::vector<std::vector<CoverageSpan>>(tiles);
            q.tiles = std::vector<uint32_t>(tiles, 0);
            slot->ticket = std::vector<uint32_t>(tiles, 0);
        }
        if (slot->chunks.size() != size_t(plan.chunks)) {
            slot->chunks = std::vector<BinnedChunk>(size_t(plan.chunks));
            slot->chunk_faces = std::vector<const FaceBuffer*>(size_t(plan.chunks));
        }
        for (int c = 0; c < plan.chunks; ++c) {
            BinnedChunk& chunk = slot->chunks[size_t(c)];
            slot->chunk_faces[size_t(c)] = &chunk.faces;
            if (chunk.bins.size() != tiles) {
                chunk.bins = std::vector<std::vector<uint32_t>>(tiles);
                chunk.binned_tiles = std::vector<uint32_t>();
                chunk.binned_tiles.reserve(tiles);  // a tile is listed once per batch
            }
            chunk.faces.stride = plan.shading_stride;
            chunk.faces.shared = context.workers.size() > 1;
            chunk.faces.raster.reserve(plan.chunk(c));
            chunk.faces.shading.reserve(plan.chunk(c) * plan.shading_stride);
        }
    }
    for (WorkerState& w : context.workers) {
        w.cache_tags.assign(kVertexCacheSize, kNoVertex);
        if (w.cache_data.size() != plan.cache_floats())
            w.cache_data = std::vector<float>(plan.cache_floats());
        if (w.cache_class.size() != kVertexCacheSize)
            w.cache_class = std::vector<VertexClass>(kVertexCacheSize);
    }
    for (size_t s = 0; s < context.slots.size(); ++s) reset_slot(*context.slots[s], s);
}

}  // namespace tessera::detail
