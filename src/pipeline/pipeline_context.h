// The fast pipeline's state between and during draws: worker threads with their vertex caches
// and coverage-mask buffers, the tile grid, and the batches in flight with their chunks' faces
// and bins and their active-tile queues.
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
    // `count` masks (at most kSegmentMasks) one after another in one segment.
    CoverageMask* append_contiguous(size_t count) {
        if (segment_ < segments_.size() && used_ + count > kSegmentMasks) ++segment_, used_ = 0;
        if (segment_ == segments_.size())
            segments_.push_back(std::make_unique<CoverageMask[]>(kSegmentMasks));
        CoverageMask* first = &segments_[segment_][used_];
        used_ += count;
        return first;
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
    std::vector<DrawStats> run_stats;  // per draw of the current run

    // The masks of the tile being rasterized (all of a batch's tiles this worker rasterizes when
    // the rasterization and fragment phases are apart).
    CoverageBuffer coverage;

    // Direct-mapped post-transform vertex cache: tag = vertex index, data laid out by the shader,
    // for the vertices of draw `cache_draw` of the current run.
    size_t cache_draw = 0;  // DrawWork::cache_key
    std::vector<uint32_t> cache_tags;
    std::vector<float> cache_data;
    std::vector<VertexClass> cache_class;

    // Counters, and the time spent in each stage, since they were last collected.
    uint64_t cache_lookups = 0, cache_hits = 0;
    uint64_t binned = 0, bin_entries = 0;
    uint64_t masks_tile = 0, masks_block = 0, masks_partial = 0;
    ShadeCounters shaded;
    double vertex_ms = 0, binning_ms = 0, raster_ms = 0, fragment_ms = 0;
};

inline constexpr uint32_t kBinAccepted = 1u << 31;

// The faces of one chunk of a batch (a contiguous range of its triangles, shaded by whichever
// worker took it) and their bins. A batch's chunks are rasterized in chunk order, which is
// submission order. Aligned so that two chunks never share a cache line (or the pair of lines
// the processor fetches together): each face appended writes the vectors' ends, and with the
// next chunk's vectors on the same line, written by another worker at the same time, every
// face waited for the line to come back from that worker's core.
struct alignas(128) BinnedChunk {
    FaceBuffer faces;
    // bins[tile]: the chunk's faces touching the tile, in submission order; the top bit marks a
    // tile the face covers entirely.
    std::vector<std::vector<uint32_t>> bins;
    std::vector<uint32_t> binned_tiles;  // tiles with a non-empty bin, to clear them cheaply
};

// The size of the target in tiles.
struct TileGrid {
    int tile_size = 64, tile_shift = 6;
    int width = 0, height = 0;  // target size in pixels
    int columns = 0, rows = 0;
    // The target's TargetShape::sample_reach (0 with one sample), which bin_face bounds over.
    int sample_reach = 0;
    int tile_count() const { return columns * rows; }
    int columns_for(int target_width) const { return (target_width + tile_size - 1) >> tile_shift; }
    int rows_for(int target_height) const { return (target_height + tile_size - 1) >> tile_shift; }
};

// A batch's active tiles (seed section 3.2): each tile once, in the order it was first binned,
// with the masks the rasterizer left for the fragment stage.
struct TileQueue {
    // Per tile: whether it is already on the queue, and its masks (in rasterization order,
    // possibly over several segments).
    std::unique_ptr<std::atomic<uint8_t>[]> queued;
    std::vector<std::vector<CoverageSpan>> masks;

    std::vector<uint32_t> tiles;
    std::atomic<uint32_t> size{0};
    std::atomic<uint32_t> next{0};  // the phases' work queue head
};

// One batch in flight: its chunks' faces and bins, its tile queue, and what the overlapped
// schedule (pipeline/overlapped_batches.cpp) keeps of it. Batch k uses slot k % slot count.
struct BatchSlot {
    std::vector<BinnedChunk> chunks;
    std::vector<const FaceBuffer*> chunk_faces;  // &chunks[c].faces, for the fragment stage
    TileQueue queue;

    // The overlapped schedule's: the batch the slot holds (it is free for that batch's front
    // end once the batch before it in the slot is done), its chunks done, its tile count and
    // each tile's place in that tile's sequence of batches (set when the front end is done),
    // tiles claimed (batch << 32 | next index) and tiles done.
    std::atomic<size_t> holds{0};
    std::atomic<int> chunks_done{0};
    std::atomic<uint32_t> active{0};
    std::vector<uint32_t> ticket;
    std::atomic<uint64_t> claim{0};
    std::atomic<uint32_t> tiles_done{0};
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

struct ShaderKernels;
class Submission;

// A draw whatever the shader, its arguments checked (validate_draw): it is run through
// `kernels`; `vertices` is the draw's array of its Vertex type; width x height is the target's
// size. Pipeline::submit keeps these until Pipeline::finish.
struct PendingDraw {
    const ShaderKernels* kernels;
    const void* shader;
    const void* vertices;
    size_t vertex_count;
    Indices indices;
    DrawState state;
    Framebuffer target;
    int width, height;
    size_t vertex_bytes = 0;      // of the vertex array
    uint64_t input_checksum = 0;  // debug builds: input_checksum (submission.h) at submit
    Instances instances = {};     // drawn one after another, as consecutive draws

    size_t triangles() const { return primitive_count(state.primitive, indices.size()); }
    bool empty() const { return triangles() == 0 || instances.count == 0; }
};

struct PipelineContext {
    PipelineConfig config;
    simd::Isa isa;  // of the library's rasterizer and the registered shaders' kernels
    // rasterize_tile compiled for `isa` (raster/rasterizer.h).
    void (*rasterizer)(uint32_t tile, const TileGrid& grid, const TargetShape& shape,
                       bool exact_boxes, BatchSlot& batch, WorkerState& out);
    ThreadPool pool;
    std::vector<WorkerState> workers;
    TileGrid grid;
    std::vector<std::unique_ptr<BatchSlot>> slots;  // sized by prepare_draw
    // Per tile, for the overlapped schedule: how many batches have had the tile active (so far
    // published) and how many of those are done, counted over the draws to this grid.
    std::vector<uint32_t> tile_activations;
    std::unique_ptr<std::atomic<uint32_t>[]> tile_completed;
    PipelineCounters counters;
    TileStatsState tile_stats;
    size_t last_batch_triangles = 0;  // the batch size the last draw used
    // The recorded commands and the thread that runs flushed ones (pipeline/submission.h);
    // destroyed first, so that its work ends before the rest of the context goes.
    std::unique_ptr<Submission> submission;

    PipelineContext(const PipelineConfig& c, simd::Isa kernel_isa);
    ~PipelineContext();
};

// Bytes the internal buffers hold now (capacities), what Pipeline::internal_memory_bytes()
// reports and what the budget limits.
size_t held_memory_bytes(const PipelineContext& context);

// Frees every draw buffer (bins, faces, masks, caches, the tile grid): after an allocation
// failure or a budget overrun, so that the pipeline holds nothing it may not, and the next draw
// starts as on a new pipeline.
void release_draw_buffers(PipelineContext& context);

// Empties a slot's bins, faces and queue for the batch `batch`.
void reset_slot(BatchSlot& slot, size_t batch);

// Resets every slot (for batches 0, 1, ...), the workers' coverage and the tiles' sequences.
void reset_batches(PipelineContext& context);

// With tile statistics enabled, after prepare_draw: the per-tile entries for the draw's target
// (zeroed when the target differs from the previous draw's). Throws std::bad_alloc.
TileStats* prepare_tile_stats(PipelineContext& context, const Framebuffer& target);

}  // namespace tessera::detail
