// The batch loop of the fast pipeline (seed Figure 3.2) under a memory budget, and what both batch
// loops share: a chunk's front end, a tile's back end, the counters. The shader's own code runs
// only inside its kernels.
#include "pipeline/draw_loop.h"

#include <algorithm>
#include <chrono>
#include <new>
#include <optional>
#include <string>

#include "bin/binner.h"
#include "pipeline/memory_plan.h"
#include "raster/rasterizer.h"
#include "tessera/kernel/blend.h"
#include "tessera/kernel/validate_draw.h"

namespace tessera::detail {

namespace {

double elapsed_ms(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
        .count();
}

void clear_worker_counters(PipelineContext& context) {
    for (WorkerState& w : context.workers) {
        w.cache_lookups = w.cache_hits = w.binned = w.bin_entries = 0;
        w.masks_tile = w.masks_block = w.masks_partial = 0;
        w.shaded = {};
        w.vertex_ms = w.binning_ms = w.raster_ms = w.fragment_ms = 0;
    }
}

// After a draw stopped by an exception or the budget: clears its bins, queues, masks and
// counters so the pipeline is ready for the next draw; with `release`, frees the buffers too.
void abandon_draw(PipelineContext& context, bool release) {
    reset_batches(context);
    clear_worker_counters(context);
    if (release) release_draw_buffers(context);
}

}  // namespace

void collect_counters(PipelineContext& context, size_t batches, uint64_t tiles_active,
                      const double* raster_ms, const double* fragment_ms) {
    PipelineCounters& c = context.counters;
    double vertex = 0, binning = 0, raster = 0, fragment = 0;
    for (WorkerState& w : context.workers) {
        // The busiest worker sets the pace of a stage.
        vertex = std::max(vertex, w.vertex_ms);
        binning = std::max(binning, w.binning_ms);
        raster = std::max(raster, w.raster_ms);
        fragment = std::max(fragment, w.fragment_ms);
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
        c.shader_lanes += w.shaded.lanes;
    }
    c.simd_width = simd::isa_lanes(context.isa);
    clear_worker_counters(context);
    c.vertex_ms += vertex;
    c.binning_ms += binning;
    c.raster_ms += raster_ms ? *raster_ms : raster;
    c.fragment_ms += fragment_ms ? *fragment_ms : fragment;
    c.tiles_active += tiles_active;
    c.batches += batches;
}

void vertex_and_bin(const ShaderKernels& kernels, const void* shader, const void* vertices,
                    const Indices& indices, size_t begin, size_t end, uint32_t instance,
                    const DrawState& state, const TargetShape& shape, const TileGrid& grid,
                    BinnedChunk& chunk, TileQueue& queue, WorkerState& worker, DrawStats& stats) {
    const auto start = std::chrono::steady_clock::now();
    VertexJob job{vertices,
                  &indices,
                  begin,
                  end,
                  instance,
                  state.cull,
                  shape,
                  worker.cache_tags.data(),
                  worker.cache_data.data(),
                  worker.cache_class.data(),
                  &chunk.faces,
                  &stats};
    job.primitive = state.primitive;
    job.point_size = state.point_size;
    (state.primitive == Primitive::triangles ? kernels.shade_vertices
                                             : kernels.shade_line_vertices)(shader, job);
    worker.cache_lookups += job.cache_lookups;
    worker.cache_hits += job.cache_hits;
    const auto binning_start = std::chrono::steady_clock::now();
    worker.vertex_ms += std::chrono::duration<double, std::milli>(binning_start - start).count();

    const std::vector<RasterFace>& faces = chunk.faces.raster;
    for (size_t i = 0; i < faces.size(); ++i)
        bin_face(faces[i], uint32_t(i), grid, chunk, queue, worker);
    worker.binning_ms += elapsed_ms(binning_start);
}

void DrawWork::front_end(size_t k, int c, const TileGrid& grid, BatchSlot& slot,
                         WorkerState& worker) const {
    size_t begin = 0, end = 0;
    chunk_range(k, c, int(slot.chunks.size()), begin, end);
    BinnedChunk& chunk = slot.chunks[size_t(c)];
    chunk.faces.stride = kernels.shading_stride;  // the chunk is empty: its slot was reset
    if (worker.cache_draw != cache_key) {         // the cache holds another draw's vertices
        std::fill(worker.cache_tags.begin(), worker.cache_tags.end(), kNoVertex);
        worker.cache_draw = cache_key;
    }
    vertex_and_bin(kernels, shader, vertices, indices, begin, end, instance, state, shape, grid,
                   chunk, slot.queue, worker, worker.run_stats[index]);
}

TileJob DrawWork::tile_job(const BatchSlot& slot, int tile_size) const {
    return TileJob{slot.chunk_faces.data(),
                   tile_size,
                   target,
                   state.depth_func,
                   {&state.blend_of(0), &state.blend_of(1), &state.blend_of(2), &state.blend_of(3)},
                   shape.fragment_depth,
                   &state.stencil,
                   target->depth && state.depth_write,
                   shape.sample_mask,
                   state.primitive == Primitive::triangles};
}

void DrawWork::back_end(const PipelineContext& context, uint32_t tile, BatchSlot& slot,
                        WorkerState& worker) const {
    const auto start = std::chrono::steady_clock::now();
    worker.coverage.clear();
    rasterize_tile(context, tile, shape, state.primitive != Primitive::triangles, slot, worker);
    const auto shade_start = std::chrono::steady_clock::now();
    const double raster_ms = std::chrono::duration<double, std::milli>(shade_start - start).count();
    const uint64_t fragments = worker.shaded.fragments, discarded = worker.shaded.discarded;
    shade_tile(shader, tile_job(slot, context.grid.tile_size), slot.queue.masks[tile],
               worker.shaded);
    slot.queue.masks[tile].clear();
    const double fragment_ms = elapsed_ms(shade_start);
    worker.raster_ms += raster_ms;
    worker.fragment_ms += fragment_ms;
    DrawStats& stats = worker.run_stats[index];
    stats.fragments_shaded += worker.shaded.fragments - fragments;
    stats.fragments_discarded += worker.shaded.discarded - discarded;
    if (tile_stats) {
        tile_stats[tile].raster_ms += raster_ms;
        tile_stats[tile].shade_ms += fragment_ms;
        tile_stats[tile].fragments += worker.shaded.fragments - fragments;
    }
}

ShaderKernels::TileKernel choose_tile_kernel(const ShaderKernels& kernels, const DrawState& state,
                                             const Framebuffer& target) {
    const bool has_depth = target.depth != nullptr;
    const ColorMode color = !has_color_target(target) || !state.color_write
                                ? ColorMode::none
                                : blend_color_mode(kernels.color_outputs, state);
    const bool depth_write = has_depth && state.depth_write;
    const bool stencil = state.stencil.enabled && target.stencil != nullptr;
    const DepthMode depth = stencil ? DepthMode::stencil
                            : !has_depth || (state.depth_func == DepthFunc::always && !depth_write)
                                ? DepthMode::none
                            : state.depth_func == DepthFunc::less ? DepthMode::less
                                                                  : DepthMode::any;
    if (target_samples(target) > 1)
        return kernels.multisample_tile_kernel(depth, depth_write, color);
    return kernels.tile_kernel(depth, depth_write, color);
}

namespace {

// Under a memory budget: each batch in the seed's three phases, the buffers' growth checked
// after the front end and after rasterization, before anything of the batch is shaded. Returns
// the status of a batch that cannot finish.
std::optional<Status> run_batches_in_phases(PipelineContext& context, const DrawWork& work,
                                            DrawStats& stats) {
    const size_t budget = context.config.memory_budget_bytes;
    BatchSlot& slot = *context.slots[0];
    TileQueue& queue = slot.queue;
    const int chunks = int(slot.chunks.size());
    // What the target holds when a batch cannot finish.
    auto drawn_so_far = [&](size_t first) {
        return first == 0 ? std::string("nothing was drawn")
                          : "the target holds the first " + std::to_string(first) +
                                " triangles' fragments";
    };
    auto over_budget = [&](size_t first) -> std::optional<Status> {
        if (budget == 0) return std::nullopt;
        const size_t held = held_memory_bytes(context);
        if (held <= budget) return std::nullopt;
        abandon_draw(context, true);
        return Status(ErrorCode::out_of_memory,
                      "draw: the pipeline's buffers grew to " + std::to_string(held) +
                          " bytes with this geometry (bin entries and coverage masks), over the "
                          "memory budget of " +
                          std::to_string(budget) + " bytes; " + drawn_so_far(first));
    };
    TileStats* const tile_stats = work.tile_stats;
    for (size_t k = 0; k < work.batches; ++k) {
        const size_t first = k * work.batch_triangles;
        reset_slot(slot, k);
        for (WorkerState& w : context.workers) w.coverage.clear();
        std::atomic<int> next_chunk{0};
        context.pool.run_shared([&](int w) {
            WorkerState& worker = context.workers[size_t(w)];
            for (int c; (c = next_chunk.fetch_add(1)) < chunks;)
                work.front_end(k, c, context.grid, slot, worker);
        });
        if (std::optional<Status> s = over_budget(first)) return s;

        const uint32_t active = queue.size.load();
        auto start = std::chrono::steady_clock::now();
        context.pool.run_shared([&](int w) {
            WorkerState& worker = context.workers[size_t(w)];
            for (uint32_t i; (i = queue.next.fetch_add(1)) < active;) {
                const auto tile_start = std::chrono::steady_clock::now();
                rasterize_tile(context, queue.tiles[i], work.shape,
                               work.state.primitive != Primitive::triangles, slot, worker);
                if (tile_stats) tile_stats[queue.tiles[i]].raster_ms += elapsed_ms(tile_start);
            }
        });
        if (std::optional<Status> s = over_budget(first)) return s;
        const double raster_ms = elapsed_ms(start);

        start = std::chrono::steady_clock::now();
        queue.next.store(0);
        const TileJob job = work.tile_job(slot, context.grid.tile_size);
        context.pool.run_shared([&](int w) {
            ShadeCounters& counters = context.workers[size_t(w)].shaded;
            for (uint32_t i; (i = queue.next.fetch_add(1)) < active;) {
                const uint32_t tile = queue.tiles[i];
                const auto tile_start = std::chrono::steady_clock::now();
                const uint64_t fragments = counters.fragments;
                work.shade_tile(work.shader, job, queue.masks[tile], counters);
                if (tile_stats) {
                    tile_stats[tile].shade_ms += elapsed_ms(tile_start);
                    tile_stats[tile].fragments += counters.fragments - fragments;
                }
            }
        });
        const double fragment_ms = elapsed_ms(start);
        for (const WorkerState& w : context.workers) {
            stats.fragments_shaded += w.shaded.fragments;
            stats.fragments_discarded += w.shaded.discarded;
        }
        collect_counters(context, 1, active, &raster_ms, &fragment_ms);
    }
    return std::nullopt;
}

}  // namespace

namespace {

void count_draw(PipelineContext& context, const DrawStats& stats) {
    PipelineCounters& c = context.counters;
    c.triangles_in += stats.triangles_in;
    c.triangles_invalid += stats.triangles_invalid;
    c.triangles_clipped += stats.triangles_clipped;
    c.triangles_culled += stats.triangles_culled;
}

// Sizes the buffers for `plan` (and the tile statistics for the target); out_of_memory, with
// the buffers released, when that fails.
std::optional<Status> prepare_run(PipelineContext& context, int width, int height,
                                  const DrawMemoryPlan& plan, const Framebuffer& target,
                                  TileStats*& tile_stats) {
    try {
        prepare_draw(context, width, height, plan);
        // A run's draws share a target, and so its samples.
        context.grid.sample_reach = target_samples(target) > 1 ? kMultisampleReach : 0;
        if (context.tile_stats.enabled) tile_stats = prepare_tile_stats(context, target);
        return std::nullopt;
    } catch (const std::bad_alloc&) {
        abandon_draw(context, true);
        return Status(ErrorCode::out_of_memory, "draw: cannot allocate the pipeline's buffers (" +
                                                    std::to_string(plan.total_bytes()) +
                                                    " bytes); nothing was drawn");
    }
}

// Runs the batches: std::bad_alloc in any worker becomes out_of_memory (the buffers released);
// any other exception is the shader's and goes on to the caller, the pipeline ready again.
template <class RunFn>
std::optional<Status> run_guarded(PipelineContext& context, RunFn&& run) {
    try {
        return run();
    } catch (const std::bad_alloc&) {
        // Every worker has left the draw (the pool waits for all before rethrowing).
        abandon_draw(context, true);
        return Status(ErrorCode::out_of_memory,
                      "draw: out of memory in the pipeline's buffers; the target holds some of "
                      "the draw's fragments");
    } catch (...) {
        abandon_draw(context, false);
        throw;
    }
}

// Draws to one target with no memory budget, validated, none empty: one overlapped schedule.
Result<std::vector<DrawStats>> run_overlapped(PipelineContext& context,
                                              std::span<const PendingDraw> draws, int width,
                                              int height) {
    // The buffers are sized for the largest draw's plan; each draw keeps its own batch size.
    std::vector<DrawMemoryPlan> plans(draws.size());
    size_t batches = 0, largest = 0;
    for (size_t d = 0; d < draws.size(); ++d) {
        const ShaderKernels& k = *draws[d].kernels;
        if (Status s = choose_draw_plan(context, width, height, draws[d].triangles(),
                                        k.varying_count, k.shading_stride, plans[d]);
            !s.ok())
            return s;
        const size_t triangles = draws[d].triangles();
        batches += (triangles + plans[d].batch_triangles - 1) / plans[d].batch_triangles *
                   draws[d].instances.count;
        if (plans[d].total_bytes() > plans[largest].total_bytes()) largest = d;
    }
    DrawMemoryPlan plan = plans[largest];
    plan.slots = batch_slots(context, batches, plan.reserved_triangles, plan.batch_triangles);
    TileStats* tile_stats = nullptr;
    if (std::optional<Status> s =
            prepare_run(context, width, height, plan, draws[0].target, tile_stats))
        return *s;
    // One DrawWork per instance of each draw, in order.
    std::vector<DrawWork> work;
    for (size_t d = 0; d < draws.size(); ++d) {
        const PendingDraw& p = draws[d];
        const size_t triangles = p.triangles(), batch = plans[d].batch_triangles;
        for (uint32_t n = 0; n < p.instances.count; ++n) {
            work.push_back(
                DrawWork{*p.kernels, p.shader, p.vertices, p.indices, p.state,
                         TargetShape::for_draw(width, height, p.state, target_samples(p.target)),
                         &p.target, choose_tile_kernel(*p.kernels, p.state, p.target), tile_stats,
                         triangles, batch, (triangles + batch - 1) / batch, d});
            work.back().instance = p.instances.first + n;
            work.back().cache_key = work.size() - 1;
        }
    }
    context.last_batch_triangles = plans.back().batch_triangles;
    for (WorkerState& w : context.workers) {
        w.run_stats.assign(draws.size(), DrawStats{});
        w.cache_draw = 0;  // prepare_draw emptied the caches
    }
    uint64_t tiles_active = 0;
    if (std::optional<Status> s = run_guarded(context, [&]() -> std::optional<Status> {
            tiles_active = run_batches_overlapped(context, work);
            return std::nullopt;
        }))
        return *s;
    collect_counters(context, batches, tiles_active);
    std::vector<DrawStats> stats(draws.size());
    for (size_t d = 0; d < draws.size(); ++d) {
        stats[d].triangles_in = draws[d].triangles() * draws[d].instances.count;
        for (const WorkerState& w : context.workers) stats[d] += w.run_stats[d];
        count_draw(context, stats[d]);
    }
    return stats;
}

// One draw under a memory budget: the seed's phases.
Result<DrawStats> run_in_phases(PipelineContext& context, const PendingDraw& draw, int width,
                                int height) {
    const ShaderKernels& kernels = *draw.kernels;
    const size_t triangles = draw.triangles();
    DrawMemoryPlan plan;
    if (Status s = choose_draw_plan(context, width, height, triangles, kernels.varying_count,
                                    kernels.shading_stride, plan);
        !s.ok())
        return s;
    const size_t budget = context.config.memory_budget_bytes;
    TileStats* tile_stats = nullptr;  // null unless enabled
    // What earlier draws left (grown bins and masks) counts too: under a budget that cannot
    // hold it and this draw's plan together, it is released first.
    if (held_memory_bytes(context) + plan.total_bytes() > budget) release_draw_buffers(context);
    if (std::optional<Status> s =
            prepare_run(context, width, height, plan, draw.target, tile_stats))
        return *s;
    const size_t batch = plan.batch_triangles;
    context.last_batch_triangles = batch;
    for (WorkerState& w : context.workers) {
        w.run_stats.assign(1, DrawStats{});
        w.cache_draw = 0;
    }
    DrawWork work{kernels,
                  draw.shader,
                  draw.vertices,
                  draw.indices,
                  draw.state,
                  TargetShape::for_draw(width, height, draw.state, target_samples(draw.target)),
                  &draw.target,
                  choose_tile_kernel(kernels, draw.state, draw.target),
                  tile_stats,
                  triangles,
                  batch,
                  (triangles + batch - 1) / batch,
                  0};
    DrawStats stats;
    stats.triangles_in = triangles * draw.instances.count;
    for (uint32_t n = 0; n < draw.instances.count; ++n) {
        work.instance = draw.instances.first + n;
        work.cache_key = n;
        if (std::optional<Status> s =
                run_guarded(context, [&] { return run_batches_in_phases(context, work, stats); }))
            return *s;
    }
    // The workers' stats hold only the vertex stage's counts (fragments are already in stats).
    for (const WorkerState& w : context.workers) stats += w.run_stats[0];
    count_draw(context, stats);
    return stats;
}

bool same_target(const Framebuffer& a, const Framebuffer& b) {
    return a.color == b.color && a.depth == b.depth && a.stencil == b.stencil &&
           a.colors == b.colors;
}

}  // namespace

Result<std::vector<DrawStats>> run_draws(PipelineContext& context,
                                         std::span<const PendingDraw> draws) {
    std::vector<DrawStats> all;
    all.reserve(draws.size());
    size_t i = 0;
    while (i < draws.size()) {
        const PendingDraw& first = draws[i];
        ++context.counters.draws;
        if (first.empty()) {
            all.push_back(DrawStats{});
            ++i;
            continue;
        }
        if (context.config.memory_budget_bytes != 0) {
            Result<DrawStats> r = run_in_phases(context, first, first.width, first.height);
            if (!r.ok()) return r.status();
            all.push_back(*r);
            ++i;
            continue;
        }
        // The run: the following non-empty draws to the same target.
        size_t end = i + 1;
        while (end < draws.size() && same_target(draws[end].target, first.target) &&
               !draws[end].empty())
            ++end;
        context.counters.draws += end - i - 1;
        Result<std::vector<DrawStats>> r =
            run_overlapped(context, draws.subspan(i, end - i), first.width, first.height);
        if (!r.ok()) return r.status();
        all.insert(all.end(), r->begin(), r->end());
        i = end;
    }
    return all;
}

Result<DrawStats> run_draw(PipelineContext& context, const PendingDraw& draw) {
    Result<std::vector<DrawStats>> r = run_draws(context, std::span<const PendingDraw>(&draw, 1));
    if (!r.ok()) return r.status();
    return r->front();
}

}  // namespace tessera::detail
