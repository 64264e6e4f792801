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

size_t DrawMemoryPlan::grid_bytes() const {
    const size_t n = size_t(tiles);
    size_t bytes =
        n * (sizeof(std::atomic<uint8_t>) + sizeof(std::vector<CoverageSpan>) + sizeof(uint32_t));
    if (tile_stats) bytes += n * sizeof(TileStats);
    return bytes;
}

size_t DrawMemoryPlan::worker_fixed_bytes() const {
    const size_t n = size_t(tiles);
    return n * (sizeof(std::vector<uint32_t>) + sizeof(uint32_t)) +
           kVertexCacheSize * (sizeof(uint32_t) + sizeof(VertexClass)) +
           cache_floats() * sizeof(float);
}

size_t DrawMemoryPlan::bytes_per_triangle() const { return sizeof(RasterFace) + shading_stride; }

size_t DrawMemoryPlan::fixed_bytes() const {
    return grid_bytes() + size_t(workers) * worker_fixed_bytes();
}

DrawMemoryPlan plan_draw_memory(const PipelineContext& context, int width, int height, size_t batch,
                                size_t triangles, int varying_count, size_t shading_stride) {
    DrawMemoryPlan plan;
    plan.workers = int(context.workers.size());
    plan.tiles = context.grid.columns_for(width) * context.grid.rows_for(height);
    plan.batch_triangles = batch;
    plan.reserved_triangles = std::min(batch, triangles);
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

void prepare_draw(PipelineContext& context, int width, int height, int varying_count,
                  size_t shading_stride, size_t reserved_triangles) {
    const DrawMemoryPlan plan = plan_draw_memory(context, width, height, reserved_triangles,
                                                 reserved_triangles, varying_count, shading_stride);
    TileGrid& grid = context.grid;
    if (grid.width != width || grid.height != height) {
        begin_batch(context);  // clears bins indexed by the old grid
        grid.resize(width, height);
        // New vectors rather than assign(): the old grid's capacity is released.
        for (WorkerState& w : context.workers) {
            w.bins = std::vector<std::vector<uint32_t>>(size_t(plan.tiles));
            w.binned_tiles = std::vector<uint32_t>();
            w.binned_tiles.reserve(size_t(plan.tiles));  // a tile is listed once per batch
        }
    }
    for (size_t i = 0; i < context.workers.size(); ++i) {
        WorkerState& w = context.workers[i];
        w.faces.stride = shading_stride;
        w.cache_tags.assign(kVertexCacheSize, kNoVertex);
        if (w.cache_data.size() != plan.cache_floats())
            w.cache_data = std::vector<float>(plan.cache_floats());
        if (w.cache_class.size() != kVertexCacheSize)
            w.cache_class = std::vector<VertexClass>(kVertexCacheSize);
        const size_t slice = plan.slice(int(i));
        w.faces.raster.reserve(slice);
        w.faces.shading.reserve(slice * shading_stride);
    }
}

}  // namespace tessera::detail
