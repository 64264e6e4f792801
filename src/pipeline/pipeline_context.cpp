// The fast pipeline's long-lived state and the Pipeline class around it.
#include <algorithm>
#include <string>
#include <thread>

#include "tessera/pipeline.h"

namespace tessera {
namespace detail {

void TileGrid::resize(int target_width, int target_height) {
    width = target_width;
    height = target_height;
    columns = columns_for(width);
    rows = rows_for(height);
    const int n = tile_count();
    queued = std::make_unique<std::atomic<uint8_t>[]>(size_t(n));
    for (int i = 0; i < n; ++i) queued[i].store(0, std::memory_order_relaxed);
    masks = std::vector<std::vector<CoverageBuffer::Span>>(size_t(n));
    queue = std::vector<uint32_t>(size_t(n), 0);
    queue_size.store(0);
    next_tile.store(0);
}

PipelineContext::PipelineContext(const PipelineConfig& c)
    : config(c), pool(c.threads), workers(size_t(c.threads)) {
    grid.tile_size = c.tile_size;
    grid.tile_shift = 0;
    while ((1 << grid.tile_shift) < c.tile_size) ++grid.tile_shift;
}

void begin_batch(PipelineContext& context) {
    for (WorkerState& w : context.workers) {
        for (uint32_t tile : w.binned_tiles) w.bins[tile].clear();
        w.binned_tiles.clear();
        w.faces.clear();
        w.shading.clear();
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
        bytes += w.faces.capacity() * sizeof(RasterFace) + w.shading.capacity();
        bytes += w.bins.capacity() * sizeof(w.bins[0]) + w.binned_tiles.capacity() * 4;
        for (const auto& bin : w.bins) bytes += bin.capacity() * sizeof(uint32_t);
        bytes += w.coverage.segment_count() * kCoverageSegmentBytes;
        bytes += w.cache_tags.capacity() * 4 + w.cache_data.capacity() * sizeof(float);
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
        const size_t stride = w.shading_stride;
        w = WorkerState{};
        w.shading_stride = stride;
    }
    TileGrid& grid = context.grid;
    grid.width = grid.height = grid.columns = grid.rows = 0;  // the next draw builds a new grid
    grid.queued.reset();
    // Move-assigned, not `= {}`, which would keep the capacity.
    grid.masks = std::vector<std::vector<CoverageBuffer::Span>>();
    grid.queue = std::vector<uint32_t>();
    grid.queue_size.store(0);
    grid.next_tile.store(0);
    context.tile_stats.tiles = std::vector<TileStats>();
    context.tile_stats.width = context.tile_stats.height = 0;
    context.tile_stats.columns = context.tile_stats.rows = 0;
}

}  // namespace detail

Result<Pipeline> Pipeline::create(const PipelineConfig& requested) {
    PipelineConfig config = requested;
    if (config.threads < 0 || config.threads > 256)
        return {ErrorCode::invalid_argument,
                "pipeline: threads must be 0 (all hardware threads) to 256, got " +
                    std::to_string(config.threads)};
    const int t = config.tile_size;
    if (t < 8 || t > 256 || (t & (t - 1)) != 0)
        return {
            ErrorCode::invalid_argument,
            "pipeline: tile size must be a power of two from 8 to 256, got " + std::to_string(t)};
    // Clipping makes up to 7 faces of a triangle, and a face is named by 24 bits per worker.
    constexpr int kMaxBatch = 1 << 21;
    if (config.batch_triangles < 0 || config.batch_triangles > kMaxBatch)
        return {ErrorCode::invalid_argument, "pipeline: batch size must be 0 (automatic) to " +
                                                 std::to_string(kMaxBatch) + " triangles, got " +
                                                 std::to_string(config.batch_triangles)};
    if (config.threads == 0)
        config.threads = int(std::max(1u, std::thread::hardware_concurrency()));
    try {
        auto context = std::make_unique<detail::PipelineContext>(config);
        // A budget that cannot hold the smallest draw (one triangle without varyings to a 1x1
        // target) would refuse every draw: a configuration error, reported here.
        const size_t smallest =
            detail::plan_draw_memory(*context, 1, 1, 1, 1, 0, detail::shading_stride<0>())
                .total_bytes();
        if (config.memory_budget_bytes != 0 && config.memory_budget_bytes < smallest)
            return {ErrorCode::invalid_argument,
                    "pipeline: a memory budget of " + std::to_string(config.memory_budget_bytes) +
                        " bytes cannot hold the smallest draw's buffers (" +
                        std::to_string(smallest) + " bytes for " + std::to_string(config.threads) +
                        " threads); 0 means no limit"};
        return Pipeline(std::move(context));
    } catch (const std::exception& e) {
        return {ErrorCode::out_of_memory, std::string("pipeline: cannot start: ") + e.what()};
    }
}

Pipeline::Pipeline(std::unique_ptr<detail::PipelineContext> context)
    : context_(std::move(context)) {}
Pipeline::Pipeline(Pipeline&&) noexcept = default;
Pipeline& Pipeline::operator=(Pipeline&&) noexcept = default;
Pipeline::~Pipeline() = default;

int Pipeline::thread_count() const { return context_->config.threads; }
int Pipeline::tile_size() const { return context_->config.tile_size; }
int Pipeline::batch_triangles() const {
    return context_->config.batch_triangles > 0 ? context_->config.batch_triangles
                                                : int(context_->last_batch_triangles);
}
const PipelineCounters& Pipeline::counters() const { return context_->counters; }
void Pipeline::reset_counters() {
    context_->counters = {};
    for (TileStats& t : context_->tile_stats.tiles) t = {};
}

void Pipeline::set_tile_stats_enabled(bool enabled) {
    detail::TileStatsState& t = context_->tile_stats;
    if (enabled == t.enabled) return;
    t = {};  // enabling starts from nothing; disabling releases the entries
    t.enabled = enabled;
}
bool Pipeline::tile_stats_enabled() const { return context_->tile_stats.enabled; }
std::span<const TileStats> Pipeline::tile_stats() const { return context_->tile_stats.tiles; }
int Pipeline::tile_columns() const { return context_->tile_stats.columns; }
int Pipeline::tile_rows() const { return context_->tile_stats.rows; }

size_t Pipeline::internal_memory_bytes() const { return detail::held_memory_bytes(*context_); }

}  // namespace tessera
