// The fast pipeline's state between and during draws: worker threads, the tile grid with its
// per-worker bins and active-tile queue, per-worker face buffers and coverage-mask buffers.
// Private to the library: the kernels compiled for a shader see only kernel/stage_io.h.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/kernel/stage_io.h"
#include "tessera/pipeline_config.h"
#include "tessera/simd/isa.h"
#include "threads/thread_pool.h"

namespace tessera::detail {

// Coverage masks in segments that are allocated as needed and kept for later batches: the
// rasterizer never needs to know in advance how many masks a triangle will emit.
class CoverageBuffer {
  public:
    static constexpr size_t kSegmentMasks = 4096;

    void clear() {
        segment_ = 0;
        used_ = 0;
    }
    // Appends to the current segment, starting a new one when it is full.
    CoverageMask& append() {
        if (segment_ == segments_.size() || used_ == kSegmentMasks) {
            if (segment_ < segments_.size() && used_ == kSegmentMasks) ++segment_, used_ = 0;
            if (segment_ == segments_.size())
                segments_.push_back(std::make_unique<CoverageMask[]>(kSegmentMasks));
        }
        return segments_[segment_][used_++];
    }
    // Where the next append() will write, to delimit one tile's masks.
    const CoverageMask* cursor() const {
        return segment_ < segments_.size() ? &segments_[segment_][used_] : nullptr;
    }
    size_t segment_count() const { return segments_.size(); }

  private:
    std::vector<std::unique_ptr<CoverageMask[]>> segments_;
    size_t segment_ = 0, used_ = 0;
};

inline constexpr size_t kCoverageSegmentBytes =
    CoverageBuffer::kSegmentMasks * sizeof(CoverageMask);

// Everything one worker owns: nothing here is written by another thread. Aligned so that two
// workers' counters never share a cache line.
struct alignas(128) WorkerState {
    DrawStats stats;  // of the current draw

    FaceBuffer faces;  // this batch's faces of the worker's slice

    // bins[tile]: this worker's faces touching the tile, in submission order; the top bit marks
    // a tile the face covers entirely.
    std::vector<std::vector<uint32_t>> bins;
    std::vector<uint32_t> binned_tiles;  // tiles with a non-empty bin, to clear them cheaply

    CoverageBuffer coverage;

    // Direct-mapped post-transform vertex cache: tag = vertex index, data laid out by the shader.
    std::vector<uint32_t> cache_tags;
    std::vector<float> cache_data;
    std::vector<VertexClass> cache_class;

    // Counters of the current batch.
    uint64_t cache_lookups = 0, cache_hits = 0;
    uint64_t binned = 0, bin_entries = 0;
    uint64_t masks_tile = 0, masks_block = 0, masks_partial = 0;
    ShadeCounters shaded;
    double vertex_ms = 0, binning_ms = 0;
};

inline constexpr uint32_t kBinAccepted = 1u << 31;

struct TileGrid {
    int tile_size = 64, tile_shift = 6;
    int width = 0, height = 0;  // target size in pixels
    int columns = 0, rows = 0;

    // Per tile: whether it is already on the queue this batch, and the masks the rasterizer
    // left for the fragment stage (in rasterization order, possibly over several segments).
    std::unique_ptr<std::atomic<uint8_t>[]> queued;
    std::vector<std::vector<CoverageSpan>> masks;

    std::vector<uint32_t> queue;  // active tiles, in the order they were first binned
    std::atomic<uint32_t> queue_size{0};
    std::atomic<uint32_t> next_tile{0};  // the work queue's head

    void resize(int target_width, int target_height);
    int tile_count() const { return columns * rows; }
    int columns_for(int target_width) const { return (target_width + tile_size - 1) >> tile_shift; }
    int rows_for(int target_height) const { return (target_height + tile_size - 1) >> tile_shift; }
};

// Opt-in per-tile statistics (Pipeline::set_tile_stats_enabled): one entry per tile of the grid
// of the target the latest draw drew to. A tile is rasterized and shaded by one worker per
// batch, so the entries need no synchronisation.
struct TileStatsState {
    bool enabled = false;
    std::vector<TileStats> tiles;
    // The target the entries belong to: a draw to another one starts them over.
    const void* color = nullptr;
    const void* depth = nullptr;
    int width = 0, height = 0;
    int columns = 0, rows = 0;  // the grid of `tiles`
};

struct PipelineContext {
    PipelineConfig config;
    simd::Isa isa;  // of the library's rasterizer and the registered shaders' kernels
    // rasterize_tile compiled for `isa` (raster/rasterizer.h).
    void (*rasterizer)(uint32_t tile, PipelineContext& context, WorkerState& out);
    ThreadPool pool;
    std::vector<WorkerState> workers;
    TileGrid grid;
    PipelineCounters counters;
    TileStatsState tile_stats;
    size_t last_batch_triangles = 0;              // the batch size the last draw used
    std::vector<const FaceBuffer*> worker_faces;  // &workers[w].faces, for the fragment stage

    PipelineContext(const PipelineConfig& c, simd::Isa kernel_isa);
};

// Bytes the internal buffers hold now (capacities), what Pipeline::internal_memory_bytes()
// reports and what the budget limits.
size_t held_memory_bytes(const PipelineContext& context);

// Frees every draw buffer (bins, faces, masks, caches, the tile grid): after an allocation
// failure or a budget overrun, so that the pipeline holds nothing it may not, and the next draw
// starts as on a new pipeline.
void release_draw_buffers(PipelineContext& context);

// Resets bins, queue and coverage for the next batch.
void begin_batch(PipelineContext& context);

// With tile statistics enabled, after prepare_draw: the per-tile entries for the draw's target
// (zeroed when the target differs from the previous draw's). Throws std::bad_alloc.
TileStats* prepare_tile_stats(PipelineContext& context, const Framebuffer& target);

}  // namespace tessera::detail
