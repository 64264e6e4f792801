// The parts of a fast draw that do not depend on the shader.
#include <unistd.h>

#include <algorithm>

#include "tessera/pipeline.h"

namespace tessera::detail {

size_t default_batch_triangles(int workers, size_t bytes_per_triangle) {
    long l2 = sysconf(_SC_LEVEL2_CACHE_SIZE);
    if (l2 <= 0) l2 = 1 << 20;
    const size_t per_worker = size_t(l2) / std::max<size_t>(bytes_per_triangle, 1);
    return std::clamp<size_t>(per_worker * size_t(workers), 256, 1 << 20);
}

void prepare_draw(PipelineContext& context, int width, int height, int varying_count,
                  size_t shading_stride) {
    TileGrid& grid = context.grid;
    if (grid.width != width || grid.height != height) {
        begin_batch(context);  // clears bins indexed by the old grid
        grid.resize(width, height);
        for (WorkerState& w : context.workers) w.bins.assign(size_t(grid.tile_count()), {});
    }
    for (WorkerState& w : context.workers) {
        w.shading_stride = shading_stride;
        w.cache_tags.assign(kVertexCacheSize, kNoVertex);
        w.cache_data.resize(size_t(kVertexCacheSize) * size_t(4 + varying_count));
    }
}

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
        c.fragments_shaded += w.fragments;
        c.fragments_discarded += w.discarded;
        stats.fragments_shaded += w.fragments;
        stats.fragments_discarded += w.discarded;
        w.cache_lookups = w.cache_hits = w.binned = w.bin_entries = 0;
        w.masks_tile = w.masks_block = w.masks_partial = w.fragments = w.discarded = 0;
        w.vertex_ms = w.binning_ms = 0;
    }
    c.vertex_ms += vertex_ms;
    c.binning_ms += binning_ms;
    c.raster_ms += raster_ms;
    c.fragment_ms += fragment_ms;
    c.tiles_active += context.grid.queue_size.load();
    ++c.batches;
}

}  // namespace tessera::detail
