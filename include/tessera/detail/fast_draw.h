// One draw through the fast pipeline: batches, and per batch the three phases with a barrier
// between them (vertex stage + binning, rasterization, fragment stage).
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <new>
#include <optional>
#include <span>
#include <string>

#include "tessera/detail/face_shading.h"
#include "tessera/detail/fast_context.h"
#include "tessera/detail/fast_fragment.h"
#include "tessera/detail/primitive_setup.h"
#include "tessera/detail/validate_draw.h"
#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/shader.h"
#include "tessera/status.h"

namespace tessera::detail {

inline constexpr uint32_t kVertexCacheSize = 256;  // entries, a power of two
inline constexpr uint32_t kNoVertex = ~0u;

// Triangles per batch when the configuration leaves it open: enough that each worker's share
// of faces, bins and vertex cache fills about its L2 cache (seed Figure 4.1).
size_t default_batch_triangles(int workers, size_t bytes_per_triangle);

// Bytes of one face's shading data: FaceShading<K> rounded up to 16 bytes.
template <int K>
constexpr size_t shading_stride() {
    return (sizeof(FaceShading<K>) + 15) / 16 * 16;
}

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

// Adds a batch's per-worker counters to the pipeline's and the draw's.
void collect_batch_counters(PipelineContext& context, DrawStats& stats, double raster_ms,
                            double fragment_ms);
void clear_batch_counters(PipelineContext& context);

// After a batch stopped by an exception or the budget: clears its bins, queue, masks and
// counters so the pipeline is ready for the next draw; with `release`, frees the buffers too.
void abandon_batch(PipelineContext& context, bool release);

inline double elapsed_ms(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
        .count();
}

// The vertex stage and binning of one worker's slice [begin, end) of the batch's triangles.
template <Shader S>
void vertex_and_bin(const S& shader, std::span<const typename S::Vertex> vertices,
                    const Indices& indices, size_t begin, size_t end, const DrawState& state,
                    const TargetShape& shape, WorkerState& worker, TileGrid& grid,
                    DrawStats& stats) {
    constexpr int K = S::varying_count;
    constexpr size_t kEntry = 4 + K;  // floats per cached vertex
    const auto start = std::chrono::steady_clock::now();
    std::array<ClipVertex, kMaxClippedVertices> polygon;

    for (size_t t = begin; t < end; ++t) {
        ClipVertex corner[3];
        for (int i = 0; i < 3; ++i) {
            const uint32_t index = indices[3 * t + size_t(i)];
            const uint32_t slot = index & (kVertexCacheSize - 1);
            float* entry = worker.cache_data.data() + slot * kEntry;
            ++worker.cache_lookups;
            if (worker.cache_tags[slot] == index) {
                ++worker.cache_hits;
            } else {
                const VertexOutput<K> out = shader.vertex(vertices[index]);
                for (int c = 0; c < 4; ++c) entry[c] = out.position[c];
                for (int j = 0; j < K; ++j) entry[4 + j] = out.varyings[j];
                worker.cache_tags[slot] = index;
            }
            corner[i].position = {entry[0], entry[1], entry[2], entry[3]};
            for (int j = 0; j < K; ++j) corner[i].varyings[j] = entry[4 + j];
        }
        setup_primitive(corner, K, state.cull, shape, polygon, stats,
                        [&](const TriangleSetup& setup, const ClipVertex* const v[3]) {
                            RasterFace face;
                            for (int e = 0; e < 3; ++e) face.edge[e] = setup.edge[e];
                            face.min_x = setup.min_x, face.min_y = setup.min_y;
                            face.max_x = setup.max_x, face.max_y = setup.max_y;
                            worker.faces.push_back(face);
                            const size_t offset = worker.shading.size();
                            worker.shading.resize(offset + worker.shading_stride);
                            new (worker.shading.data() + offset) FaceShading<K>(
                                make_face_shading<K>(setup, v, setup.min_x, setup.min_y));
                        });
    }
    const auto binning_start = std::chrono::steady_clock::now();
    worker.vertex_ms = std::chrono::duration<double, std::milli>(binning_start - start).count();

    for (size_t i = 0; i < worker.faces.size(); ++i)
        bin_face(worker.faces[i], uint32_t(i), worker, grid);
    worker.binning_ms = elapsed_ms(binning_start);
}

// Calls f.template operator()<Depth, DepthWrite, ColorWrite>() with the draw's state as template
// arguments, so that the fragment loop is compiled once per state: ten loops a shader, the
// default depth function (less) with its own compare and the seven others sharing DepthTest's.
template <class F>
void dispatch_fragment_state(const DrawState& state, const Framebuffer& target, F&& f) {
    const bool has_depth = target.depth != nullptr;
    const bool color = target.color != nullptr && state.color_write;
    const bool depth_write = has_depth && state.depth_write;
    const DepthMode depth = !has_depth || (state.depth_func == DepthFunc::always && !depth_write)
                                ? DepthMode::none
                            : state.depth_func == DepthFunc::less ? DepthMode::less
                                                                  : DepthMode::any;
    auto with_writes = [&]<DepthMode M>() {
        if constexpr (M == DepthMode::none) {
            return color ? f.template operator()<M, false, true>()
                         : f.template operator()<M, false, false>();
        } else {
            if (depth_write)
                return color ? f.template operator()<M, true, true>()
                             : f.template operator()<M, true, false>();
            return color ? f.template operator()<M, false, true>()
                         : f.template operator()<M, false, false>();
        }
    };
    switch (depth) {
        case DepthMode::none:
            return with_writes.template operator()<DepthMode::none>();
        case DepthMode::less:
            return with_writes.template operator()<DepthMode::less>();
        case DepthMode::any:
            return with_writes.template operator()<DepthMode::any>();
    }
}

template <Shader S>
Result<DrawStats> fast_draw(PipelineContext& context, const S& shader,
                            std::span<const typename S::Vertex> vertices, const Indices& indices,
                            const DrawState& state, const Framebuffer& target) {
    constexpr int K = S::varying_count;
    int width = 0, height = 0;
    if (Status s = validate_draw(vertices.size(), indices, target, width, height); !s.ok())
        return s;
    DrawStats stats;
    stats.triangles_in = indices.size() / 3;
    ++context.counters.draws;
    if (indices.size() == 0) return stats;

    const size_t triangles = indices.size() / 3;
    constexpr size_t stride = shading_stride<K>();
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
                vertex_and_bin(shader, vertices, indices, begin, end, state, shape,
                               context.workers[size_t(w)], context.grid,
                               context.workers[size_t(w)].stats);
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
            dispatch_fragment_state(state, target, [&]<DepthMode M, bool DW, bool CW>() {
                context.pool.run([&](int w) {
                    TileShader<S, M, DW, CW> tile_shader(shader, context, target, state.depth_func);
                    WorkerState& worker = context.workers[size_t(w)];
                    if (!tile_stats) {
                        for (uint32_t i; (i = grid.next_tile.fetch_add(1)) < active;)
                            tile_shader.shade(grid.queue[i], worker);
                        return;
                    }
                    // The same, timing and counting each tile (one branch per worker and batch).
                    for (uint32_t i; (i = grid.next_tile.fetch_add(1)) < active;) {
                        const uint32_t tile = grid.queue[i];
                        const auto tile_start = std::chrono::steady_clock::now();
                        const uint64_t fragments = worker.fragments;
                        tile_shader.shade(tile, worker);
                        tile_stats[tile].shade_ms += elapsed_ms(tile_start);
                        tile_stats[tile].fragments += worker.fragments - fragments;
                    }
                });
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
    c.triangles_culled += stats.triangles_culled;
    c.triangles_clipped += stats.triangles_clipped;
    return stats;
}

}  // namespace tessera::detail
