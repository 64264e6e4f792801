// The fast pipeline's state between and during draws: worker threads, the tile grid with its
// per-worker bins and active-tile queue, per-worker face buffers and coverage-mask buffers.
// The stage code that does not depend on the shader (binning, rasterization) works on these
// types only and lives in src/bin and src/raster.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "tessera/detail/thread_pool.h"
#include "tessera/detail/triangle_setup.h"
#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/pipeline_config.h"

namespace tessera::detail {

inline constexpr int kBlockSize = 8;  // rasterizer blocks are 8x8 pixels: one 64-bit mask

// What the binner and rasterizer need of a post-clip triangle.
struct RasterFace {
    EdgeFunction edge[3];
    int min_x, min_y, max_x, max_y;  // pixel bounding box, clamped to the target
};

enum class MaskKind : uint8_t {
    tile,     // the whole tile is covered
    block,    // one whole 8x8 block is covered
    partial,  // some pixels of one block: `bits`, bit y * 8 + x
};

// One coverage mask; faces are named by worker and index in that worker's face buffer.
struct CoverageMask {
    uint64_t bits;
    uint32_t face;              // worker << 24 | index
    uint16_t block_x, block_y;  // block origin in pixels (tile origin for MaskKind::tile)
    MaskKind kind;
};

inline constexpr uint32_t kFaceIndexBits = 24;
inline constexpr uint32_t kMaxFacesPerWorker = 1u << kFaceIndexBits;

// Coverage masks in segments that are allocated as needed and kept for later batches: the
// rasterizer never needs to know in advance how many masks a triangle will emit.
class CoverageBuffer {
  public:
    static constexpr size_t kSegmentMasks = 4096;

    struct Span {
        const CoverageMask* masks;
        uint32_t count;
    };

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

    std::vector<RasterFace> faces;
    std::vector<std::byte> shading;  // per-face shading data, laid out by the shader's varyings
    size_t shading_stride = 0;

    // bins[tile]: this worker's faces touching the tile, in submission order; the top bit marks
    // a tile the face covers entirely.
    std::vector<std::vector<uint32_t>> bins;
    std::vector<uint32_t> binned_tiles;  // tiles with a non-empty bin, to clear them cheaply

    CoverageBuffer coverage;

    // Direct-mapped post-transform vertex cache: tag = vertex index, data laid out by the shader.
    std::vector<uint32_t> cache_tags;
    std::vector<float> cache_data;

    // Counters of the current batch.
    uint64_t cache_lookups = 0, cache_hits = 0;
    uint64_t binned = 0, bin_entries = 0;
    uint64_t masks_tile = 0, masks_block = 0, masks_partial = 0;
    uint64_t fragments = 0, discarded = 0;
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
    std::vector<std::vector<CoverageBuffer::Span>> masks;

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
    ThreadPool pool;
    std::vector<WorkerState> workers;
    TileGrid grid;
    PipelineCounters counters;
    TileStatsState tile_stats;
    size_t last_batch_triangles = 0;  // the batch size the last draw used

    explicit PipelineContext(const PipelineConfig& c);
};

// The buffers a draw sizes before its first batch, from the target size, the batch and the
// shader's varyings: the one description that both prepare_draw allocates from and the memory
// budget is checked against. Per worker: bins (one vector per tile), the list of binned tiles,
// the vertex cache, and face and shading buffers for one face per triangle of its slice of the
// batch; shared: the tile grid (queue flags, mask spans, queue) and tile statistics. What grows
// past this during a batch depends on the geometry: triangles clipped into several faces, bin
// entries (faces x tiles touched), coverage masks and their spans.
struct DrawMemoryPlan {
    int workers = 0, tiles = 0;
    size_t batch_triangles = 0;     // the batch size of the draw
    size_t reserved_triangles = 0;  // faces reserved per batch: min(batch, the draw's triangles)
    int varying_count = 0;
    size_t shading_stride = 0;
    bool tile_stats = false;

    // Triangles of worker w's slice of a full batch (the draw's split of a batch).
    size_t slice(int w) const {
        const size_t n = reserved_triangles, k = size_t(workers);
        return n * size_t(w + 1) / k - n * size_t(w) / k;
    }
    size_t cache_floats() const;
    size_t grid_bytes() const;          // shared by the workers
    size_t worker_fixed_bytes() const;  // per worker, whatever the batch
    size_t bytes_per_triangle() const;  // faces and shading of one reserved triangle
    size_t fixed_bytes() const;         // all but the faces: grid_bytes + workers x fixed
    size_t total_bytes() const { return fixed_bytes() + reserved_triangles * bytes_per_triangle(); }
};

// The plan of a draw of `triangles` triangles in batches of `batch` to a width x height target.
DrawMemoryPlan plan_draw_memory(const PipelineContext& context, int width, int height, size_t batch,
                                size_t triangles, int varying_count, size_t shading_stride);

// Bytes the internal buffers hold now (capacities), what Pipeline::internal_memory_bytes()
// reports and what the budget limits.
size_t held_memory_bytes(const PipelineContext& context);

// Frees every draw buffer (bins, faces, masks, caches, the tile grid): after an allocation
// failure or a budget overrun, so that the pipeline holds nothing it may not, and the next draw
// starts as on a new pipeline.
void release_draw_buffers(PipelineContext& context);

// Binning: puts the face (already in worker `w`'s face buffer at `index`) into the bins of
// every tile its bounding box touches that the three edges do not reject, marking tiles it
// covers entirely. The first face binned to a tile in a batch puts the tile on the queue.
void bin_face(const RasterFace& face, uint32_t index, WorkerState& worker, TileGrid& grid);

// Rasterization of one tile: every worker's bin in worker order (submission order), emitting
// coverage masks into `out` and recording their spans for the tile.
void rasterize_tile(uint32_t tile, PipelineContext& context, WorkerState& out);

// Resets bins, queue and coverage for the next batch.
void begin_batch(PipelineContext& context);

// With tile statistics enabled, after prepare_draw: the per-tile entries for the draw's target
// (zeroed when the target differs from the previous draw's). Throws std::bad_alloc.
TileStats* prepare_tile_stats(PipelineContext& context, const Framebuffer& target);

}  // namespace tessera::detail
