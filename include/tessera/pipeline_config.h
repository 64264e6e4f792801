// How a Pipeline is set up, and what it counts.
#pragma once

#include <cstddef>
#include <cstdint>

#include "tessera/simd/isa.h"

namespace tessera {

struct PipelineConfig {
    int threads = 0;          // worker threads including the caller; 0 = hardware threads
    int tile_size = 64;       // pixels, a power of two from 8 to 256
    int batch_triangles = 0;  // triangles per batch, at most 2^21; 0 = sized for the L2 cache
    // Most bytes the pipeline's internal buffers may hold (Pipeline::internal_memory_bytes());
    // 0 = no limit. See Pipeline::draw for how a draw keeps to it.
    size_t memory_budget_bytes = 0;
    // The widest instruction set the pipeline may use: Pipeline::isa() is the best of the CPU's
    // at or below it, and below the TESSERA_ISA environment variable (scalar, sse4, avx2 or
    // avx512) when that is set, for testing. Pictures are the same whichever is used.
    simd::Isa max_isa = simd::Isa::avx512;
};

// Counters accumulated over the draws since the last reset_counters().
struct PipelineCounters {
    // Wall-clock time of each stage, milliseconds.
    double vertex_ms = 0, binning_ms = 0, raster_ms = 0, fragment_ms = 0;
    uint64_t draws = 0, batches = 0;
    uint64_t triangles_in = 0, triangles_invalid = 0, triangles_culled = 0, triangles_clipped = 0;
    uint64_t triangles_binned = 0;  // post-clip triangles that reached at least one tile
    uint64_t bin_entries = 0;       // (triangle, tile) pairs
    uint64_t tiles_active = 0;      // summed over batches
    uint64_t masks_tile = 0, masks_block = 0, masks_partial = 0;  // coverage masks by kind
    uint64_t fragments_shaded = 0, fragments_discarded = 0;
    // Calls of the fragment shader (the fast pipeline), and the lanes they offered: each call's
    // register is as wide as the shader's kernels, which is simd_width (the library's lanes, of
    // Pipeline::isa()) unless they were compiled narrower (a shader declared without that ISA's
    // kernels, or one drawn with the kernels of a unit built for fewer lanes).
    uint64_t shader_calls = 0, shader_lanes = 0;
    int simd_width = 1;
    uint64_t vertex_cache_lookups = 0, vertex_cache_hits = 0;

    // Share of the shader's lanes that held a fragment to shade.
    double lane_utilisation() const {
        return shader_lanes ? double(fragments_shaded) / double(shader_lanes) : 0.0;
    }
    double vertex_cache_hit_rate() const {
        return vertex_cache_lookups ? double(vertex_cache_hits) / double(vertex_cache_lookups)
                                    : 0.0;
    }
};

// Per-tile cost of the draws since the last reset_counters(), gathered only when
// Pipeline::set_tile_stats_enabled(true) (see Pipeline::tile_stats()).
struct TileStats {
    uint64_t fragments = 0;  // fragments shaded in the tile, counted as fragments_shaded
    double raster_ms = 0;    // wall-clock time rasterizing the tile, summed over batches
    double shade_ms = 0;     // wall-clock time in the tile's fragment stage, summed over batches
};

}  // namespace tessera
