// The batch loop of the fast pipeline (seed Figure 3.2): per batch, every worker shades and bins
// its slice, then the active tiles are rasterized and shaded, taken from the queue by an atomic
// counter. The shader's own code runs only inside its kernels.
#include "pipeline/draw_loop.h"

#include <algorithm>
#include <chrono>
#include <new>
#include <optional>
#include <string>

#include "bin/binner.h"
#include "pipeline/memory_plan.h"
#include "raster/rasterizer.h"
#include "tessera/kernel/validate_draw.h"

namespace tessera::detail {

namespace {

double elapsed_ms(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
        .count();
}

void clear_batch_counters(PipelineContext& context) {
    for (WorkerState& w : context.workers) {
        w.cache_lookups = w.cache_hits = w.binned = w.bin_entries = 0;
        w.masks_tile = w.masks_block = w.masks_partial = 0;
        w.shaded = {};
        w.vertex_ms = w.binning_ms = 0;
    }
}

// Adds a batch's per-worker counters to the pipeline's and the draw's.
void collect_batch_counters(PipelineContext& context, DrawStats& stats, double raster_ms,
                            double fragment_ms) {
    PipelineCounters& c = context.counters;
    double vertex_ms = 0, binning_ms = 0;
    for (WorkerState& w : context.workers) {
        // The slowest worker sets the pace of a phase.
        vertex_ms = std::max(vertex_ms, w.vertex_ms);
        binning_ms = std::max(binning_ms, w.binning_ms);
        c.vertex_cache_lookups += w.cache_lookups;
        c.vertex_cache_hits += w.cache_hits;
        c.triangles_binned += w.binned;
        c.bin_entries += w.bin_entries;
        c.masks_tile += w.masks_tile;
        c.masks_block += w.masks_block;
        c.masks_partial += w.masks_partial;
        c.fragments_shaded += w.shaded.fragments;
        c.fragments_discarded += w.shaded.discarded;
        c.shader_calls += w.shaded.calls;
        stats.fragments_shaded += w.shaded.fragments;
        stats.fragments_discarded += w.shaded.discarded;
    }
    c.simd_width = simd::isa_lanes(context.isa);
    clear_batch_counters(context);
    c.vertex_ms += vertex_ms;
    c.binning_ms += binning_ms;
    c.raster_ms += raster_ms;
    c.fragment_ms += fragment_ms;
    c.tiles_active += context.grid.queue_size.load();
    ++c.batches;
}

// After a batch stopped by an exception or the budget: clears its bins, queue, masks and
// counters so the pipeline is ready for the next draw; with `release`, frees the buffers too.
void abandon_batch(PipelineContext& context, bool release) {
    begin_batch(context);
    clear_batch_counters(context);
    if (release) release_draw_buffers(context);
}

}  // namespace

void vertex_and_bin(const ShaderKernels& kernels, const void* shader, const void* vertices,
                    const Indices& indices, size_t begin, size_t end, const DrawState& state,
                    const TargetShape& shape, WorkerState& worker, TileGrid& grid) {
    const auto start = std::chrono::steady_clock::now();
    VertexJob job{vertices,
                  &indices,
                  begin,
                  end,
                  state.cull,
                  shape,
                  worker.cache_tags.data(),
                  worker.cache_data.data(),
                  worker.cache_class.data(),
                  &worker.faces,
                  &worker.stats};
    kernels.shade_vertices(shader, job);
    worker.cache_lookups += job.cache_lookups;
    worker.cache_hits += job.cache_hits;
    const auto binning_start = std::chrono::steady_clock::now();
    worker.vertex_ms = std::chrono::duration<double, std::milli>(binning_start - start).count();

    const std::vector<RasterFace>& faces = worker.faces.raster;
    for (size_t i = 0; i < faces.size(); ++i) bin_face(faces[i], uint32_t(i), worker, grid);
    worker.binning_ms = elapsed_ms(binning_start);
}

ShaderKernels::TileKernel choose_tile_kernel(const ShaderKernels& kernels, const DrawState& state,
                                             const Framebuffer& target) {
    const bool has_depth = target.depth != nullptr;
    const bool color = target.color != nullptr && state.color_write;
    const bool depth_write = has_depth && state.depth_write;
    const DepthMode depth = !has_depth || (state.depth_func == DepthFunc::always && !depth_write)
                                ? DepthMode::none
                            : state.depth_func == DepthFunc::less ? DepthMode::less
                                                                  : DepthMode::any;
    return kernels.tile_kernel(depth, depth_write, color);
}

Result<DrawStats> run_draw(PipelineContext& context, const ShaderKernels& kernels,
                           const void* shader, const void* vertices, size_t vertex_count,
                           const Indices& indices, const DrawState& state,
                           const Framebuffer& target) {
    const int K = kernels.varying_count;
    int width = 0, height = 0;
    if (Status s = validate_draw(vertex_count, indices, target, width, height); !s.ok()) return s;
    DrawStats stats;
    stats.triangles_in = indices.size() / 3;
    ++context.counters.draws;
    if (indices.size() == 0) return stats;

    const size_t triangles = indices.size() / 3;
    const size_t stride = kernels.shading_stride;
    DrawMemoryPlan plan;
    if (Status s = choose_draw_plan(context, width, height, triangles, K, stride, plan); !s.ok())
        return s;
    const size_t budget = context.config.memory_budget_bytes;
    TileStats* tile_stats = nullptr;  // null unless enabled
    try {
        // What earlier draws left (grown bins and masks) counts too: under a budget that
        // cannot hold it and this draw's plan together, it is released first.
        if (budget != 0 && held_memory_bytes(context) + plan.total_bytes() > budget)
            release_draw_buffers(context);
        prepare_draw(context, width, height, K, stride, plan.reserved_triangles);
        if (context.tile_stats.enabled) tile_stats = prepare_tile_stats(context, target);
    } catch (const std::bad_alloc&) {
        abandon_batch(context, true);
        return Status(ErrorCode::out_of_memory, "draw: cannot allocate the pipeline's buffers (" +
                                                    std::to_string(plan.total_bytes()) +
                                                    " bytes); nothing was drawn");
    }
    const TargetShape shape{width, height, ClipSpace::for_target(width, height)};
    const int workers = context.pool.size();
    const size_t batch = plan.batch_triangles;
    context.last_batch_triangles = batch;
    for (WorkerState& w : context.workers) w.stats = {};
    const ShaderKernels::TileKernel shade_tile = choose_tile_kernel(kernels, state, target);
    const TileJob tile_job{context.worker_faces.data(), context.grid.tile_size, &target,
                           state.depth_func};

    // What the target holds when a batch cannot finish.
    auto drawn_so_far = [&](size_t first) {
        return first == 0 ? std::string("nothing was drawn")
                          : "the target holds the first " + std::to_string(first) +
                                " triangles' fragments";
    };
    // Under a budget, after the phases that grow buffers with the geometry.
    auto over_budget = [&](size_t first) -> std::optional<Status> {
        if (budget == 0) return std::nullopt;
        const size_t held = held_memory_bytes(context);
        if (held <= budget) return std::nullopt;
        abandon_batch(context, true);
        return Status(ErrorCode::out_of_memory,
                      "draw: the pipeline's buffers grew to " + std::to_string(held) +
                          " bytes with this geometry (bin entries and coverage masks), over the "
                          "memory budget of " +
                          std::to_string(budget) + " bytes; " + drawn_so_far(first));
    };

    size_t first = 0;
    try {
        for (; first < triangles; first += batch) {
            begin_batch(context);
            const size_t count = std::min(batch, triangles - first);
            context.pool.run([&](int w) {
                const size_t begin = first + count * size_t(w) / size_t(workers);
                const size_t end = first + count * size_t(w + 1) / size_t(workers);
                vertex_and_bin(kernels, shader, vertices, indices, begin, end, state, shape,
                               context.workers[size_t(w)], context.grid);
            });
            if (std::optional<Status> s = over_budget(first)) return *s;

            TileGrid& grid = context.grid;
            const uint32_t active = grid.queue_size.load();
            auto start = std::chrono::steady_clock::now();
            context.pool.run([&](int w) {
                WorkerState& worker = context.workers[size_t(w)];
                if (!tile_stats) {
                    for (uint32_t i; (i = grid.next_tile.fetch_add(1)) < active;)
                        rasterize_tile(grid.queue[i], context, worker);
                } else {
                    for (uint32_t i; (i = grid.next_tile.fetch_add(1)) < active;) {
                        const auto tile_start = std::chrono::steady_clock::now();
                        rasterize_tile(grid.queue[i], context, worker);
                        tile_stats[grid.queue[i]].raster_ms += elapsed_ms(tile_start);
                    }
                }
            });
            if (std::optional<Status> s = over_budget(first)) return *s;
            const double raster_ms = elapsed_ms(start);

            start = std::chrono::steady_clock::now();
            grid.next_tile.store(0);
            context.pool.run([&](int w) {
                ShadeCounters& counters = context.workers[size_t(w)].shaded;
                if (!tile_stats) {
                    for (uint32_t i; (i = grid.next_tile.fetch_add(1)) < active;)
                        shade_tile(shader, tile_job, grid.masks[grid.queue[i]], counters);
                    return;
                }
                // The same, timing and counting each tile (one branch per worker and batch).
                for (uint32_t i; (i = grid.next_tile.fetch_add(1)) < active;) {
                    const uint32_t tile = grid.queue[i];
                    const auto tile_start = std::chrono::steady_clock::now();
                    const uint64_t fragments = counters.fragments;
                    shade_tile(shader, tile_job, grid.masks[tile], counters);
                    tile_stats[tile].shade_ms += elapsed_ms(tile_start);
                    tile_stats[tile].fragments += counters.fragments - fragments;
                }
            });
            collect_batch_counters(context, stats, raster_ms, elapsed_ms(start));
        }
    } catch (const std::bad_alloc&) {
        // Every worker has left the phase (the pool waits for all before rethrowing).
        abandon_batch(context, true);
        return Status(ErrorCode::out_of_memory,
                      "draw: out of memory in the pipeline's buffers; " + drawn_so_far(first));
    } catch (...) {
        abandon_batch(context, false);  // the shader's own exception goes on to the caller
        throw;
    }
    // The workers' stats hold only the vertex stage's counts (fragments are already in stats).
    for (const WorkerState& w : context.workers) stats += w.stats;
    PipelineCounters& c = context.counters;
    c.triangles_in += stats.triangles_in;
    c.triangles_invalid += stats.triangles_invalid;
    c.triangles_clipped += stats.triangles_clipped;
    c.triangles_culled += stats.triangles_culled;
    return stats;
}

}  // namespace tessera::detail
