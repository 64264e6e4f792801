// The fast pipeline: the seed paper's multithreaded, sort-middle, tile-based rasterizer.
//
//   draw -> batches of triangles (sized for the L2 cache)
//        -> front end, per chunk of a batch (taken by any worker from a shared counter):
//           vertex cache, shader, clip, setup, face buffer, binning (tiles trivially
//           rejected / accepted / partial) into the chunk's own bins
//        -> back end, per active tile of the batch (taken from the batch's tile queue) once
//           every chunk is binned: rasterization of the bins in chunk order (8x8 blocks, lanes,
//           coverage masks), then the fragment stage on the tile's masks (early depth test,
//           interpolation, the shader on full lanes, masked writes)
//
// Batches overlap: while batch k's tiles are shaded, a worker with nothing left of it runs the
// front end of batch k + 1, and a tile of batch k + 1 is shaded as soon as the same tile of
// batch k is done. Only the draw's end waits for every worker. (Under a memory budget each
// batch runs as the seed's three phases with a barrier between them; see draw.)
//
// It covers exactly the pixels the reference pipeline covers (the same clipping and
// fixed-point setup) and gives the same picture for every thread count, tile and batch size.
// The calling thread works as worker 0 during a draw, so `threads = 2` uses the caller plus
// one pool thread; after flush() the pipeline's submission thread does instead, and the
// caller goes on until finish().
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/isa_kernels.h"
#include "tessera/kernel/shader_kernels.h"
#include "tessera/pipeline_config.h"
#include "tessera/shader.h"
#include "tessera/status.h"

namespace tessera {

namespace detail {
struct PipelineContext;  // threads, tile grid, bins, face and mask buffers: src/pipeline
}

class Pipeline {
  public:
    // Errors: threads < 0 or > 256, tile size not a power of two in [8, 256], batch < 0 or
    // > 2^21, a memory budget too small for the smallest draw, a TESSERA_ISA environment
    // variable that is not scalar, sse4, avx2 or avx512 (invalid_argument), or no memory or
    // threads to start the pool (out_of_memory).
    static Result<Pipeline> create(const PipelineConfig& config = {});
    Pipeline(Pipeline&&) noexcept;
    Pipeline& operator=(Pipeline&&) noexcept;
    ~Pipeline();

    // Same contract as reference::draw (errors, dropped triangles, DrawStats), and:
    //
    // Memory budget (PipelineConfig::memory_budget_bytes, 0 = none). Before allocating anything
    // the draw computes the buffers it sizes up front (required_memory_bytes) and, if they
    // exceed the budget, returns out_of_memory naming both byte counts, drawing nothing. An
    // automatic batch size (batch_triangles = 0) shrinks instead, to use at most half of what
    // the budget leaves after the target's tile grid, the per-worker fixed buffers and one
    // coverage segment (96 KiB) per worker; only a draw whose grid alone does not fit, or an
    // explicit batch that does not, is refused. Bin entries and coverage masks grow with the
    // geometry (the tiles and blocks the triangles touch) and cannot be known in advance:
    // after each batch's binning and rasterization the held bytes are checked, and a draw
    // that went over stops with out_of_memory before shading that batch (so a single-batch
    // draw leaves the target untouched; a longer one keeps its earlier batches) and releases
    // the buffers.
    //
    // Out of memory (std::bad_alloc in any worker, a shader's included) stops the draw with
    // out_of_memory; the buffers are released. Any other exception thrown by the shader, in
    // whichever worker thread, stops the draw: every worker finishes its current task, and the
    // first exception is rethrown here, on the calling thread, as a loop over the triangles would
    // throw it. The target may be partly drawn. After either the pipeline is usable and destroys
    // cleanly.
    template <Shader S>
    Result<DrawStats> draw(const S& shader, std::span<const typename S::Vertex> vertices,
                           Indices indices, const DrawState& state, const Framebuffer& target) {
        return draw_with(kernels_for<S>(), &shader, vertices.data(), vertices.size(),
                         vertices.size_bytes(), indices, Instances{}, state, target);
    }
    // An instanced draw (Instances, draw.h): the instances run as consecutive draws of one
    // schedule, and the stats are their sum.
    template <Shader S>
    Result<DrawStats> draw(const S& shader, std::span<const typename S::Vertex> vertices,
                           Indices indices, Instances instances, const DrawState& state,
                           const Framebuffer& target) {
        return draw_with(kernels_for<S>(), &shader, vertices.data(), vertices.size(),
                         vertices.size_bytes(), indices, instances, state, target);
    }

    // Records the draw and returns at once; it runs at flush() or finish() (or a draw() or
    // clear(), which run what is recorded first). Draws recorded one after another to the same
    // target run as one schedule, the next one's batches starting while the last tiles of the
    // one before are shaded, so no worker waits at the end of each. A draw to another target
    // waits for every command recorded before it (it may sample their target: render to
    // texture, shadow maps). Errors the draw would report for its arguments (validate_draw's)
    // are returned here, and nothing is recorded.
    //
    // Lifetimes, until finish() returns: the shader, the vertices and the indices' memory must
    // stay alive and unchanged (debug builds check that they did not change: finish() reports
    // invalid_argument and does not draw), and the target must not be read or written.
    // Destroying, moving or assigning to a ColorImage, DepthImage or Texture while any
    // pipeline has work waits for that work first (recorded commands are started), so a
    // target or texture is never freed under a draw.
    template <Shader S>
    Status submit(const S& shader, std::span<const typename S::Vertex> vertices, Indices indices,
                  const DrawState& state, const Framebuffer& target) {
        return submit_with(kernels_for<S>(), &shader, vertices.data(), vertices.size(),
                           vertices.size_bytes(), indices, Instances{}, state, target);
    }
    template <Shader S>
    Status submit(const S& shader, std::span<const typename S::Vertex> vertices, Indices indices,
                  Instances instances, const DrawState& state, const Framebuffer& target) {
        return submit_with(kernels_for<S>(), &shader, vertices.data(), vertices.size(),
                           vertices.size_bytes(), indices, instances, state, target);
    }
    // Starts the recorded commands in the background and returns at once: the pipeline's own
    // submission thread takes the caller's place as worker 0, so `threads` workers render while
    // the caller prepares the next frame. Flushed commands run in order, after those flushed
    // before. Errors and exceptions wait for finish().
    void flush();
    // Waits for every command (running here, as worker 0, those only recorded when nothing is
    // in flight) and returns the stats of the draws since the last finish(), in order (with
    // those of draws that a draw() or clear() ran early, see below), or the first error
    // (out_of_memory, a budget's refusal, or the debug check above: the commands after it are
    // not done). A shader's exception is rethrown here. draw() with commands recorded or in
    // flight runs after them and returns its own stats; theirs wait for finish().
    // counters(), tile_stats() and the other accessors below first wait for flushed work.
    Result<std::vector<DrawStats>> finish();
    size_t pending_draws() const;  // recorded or running, not yet returned by finish()
    // When the latest commands that finish() ran or waited for were done (for a synchronous
    // draw or clear, when it was): a frame flushed at t took completed_at() - t, whenever the
    // caller came to finish it.
    std::chrono::steady_clock::time_point completed_at() const;

    // Fills the target's colour image with `colour` (converted as the fragment stage's writes
    // are), its depth image with `depth` and its stencil image with `stencil`, whichever it
    // has, split over the workers, after any recorded or flushed commands (done first; their
    // stats wait for finish()). Errors (nothing written): no image or an empty one
    // (invalid_argument), two of different sizes (mismatch), or an earlier command's.
    Status clear(const Framebuffer& target, const vec4& colour, float depth = 1.0f,
                 uint8_t stencil = 0);
    // resolve() (image.h) split over the workers, after any recorded or flushed commands (done
    // first, as for clear): a multisampled frame's picture. Errors: resolve()'s, or an earlier
    // command's.
    Status resolve(const ColorImage& image, ColorImage& out);
    // The same clear recorded as a command, in order with the draws (see submit).
    Status submit_clear(const Framebuffer& target, const vec4& colour, float depth = 1.0f,
                        uint8_t stencil = 0);

    // The instruction set of the library's kernels and of every shader declared with
    // TESSERA_DECLARE_SHADER_KERNELS (isa_kernels.h): the best the CPU has, at most
    // PipelineConfig::max_isa and TESSERA_ISA. Other shaders run on the kernels of the unit
    // that draws them.
    simd::Isa isa() const { return isa_; }

    int thread_count() const;
    int tile_size() const;
    int batch_triangles() const;  // the configured size, or the last draw's automatic one
    const PipelineCounters& counters() const;
    void reset_counters();
    // Per-tile statistics, off by default. When enabled, every draw also records, per tile of
    // its target, the fragments shaded there and the time rasterizing and shading it (timing
    // adds two clock reads per tile and stage). The entries accumulate since reset_counters()
    // over draws to one target; a draw to another target (other images or another size)
    // starts them over, so they always describe the latest draw's target. Disabled, a draw
    // does no per-tile work for them, and tile_stats() is empty.
    void set_tile_stats_enabled(bool enabled);
    bool tile_stats_enabled() const;
    // Row-major, tile_columns() x tile_rows() entries of tile_size() pixels (tiles at the right
    // and bottom edges are cut by the target); empty while disabled or before the first draw
    // after enabling.
    std::span<const TileStats> tile_stats() const;
    int tile_columns() const;  // 0 while tile_stats() is empty
    int tile_rows() const;
    // Bytes held by the pipeline's internal buffers (faces, bins, coverage masks, caches, tile
    // grid). They grow with the batch size, not with the draw: a draw of any length fits in the
    // same bytes. Buffers are kept between draws; memory_budget_bytes bounds them.
    size_t internal_memory_bytes() const;
    // Bytes a draw of `triangles` triangles with a shader of type S to a width x height target
    // sizes before its first batch, with this pipeline's configuration: what the memory budget
    // is checked against before allocating. A draw with no face clipped into several and no bin
    // entry or mask holds exactly this much afterwards; others hold more (see draw).
    // Errors: invalid_argument for a size outside 1x1 .. kMaxImageSize squared.
    template <Shader S>
    Result<size_t> required_memory_bytes(int width, int height, size_t triangles) const {
        return required_memory_bytes_for(width, height, triangles, S::varying_count,
                                         detail::shading_stride<S::varying_count>());
    }

  private:
    template <Shader S>
    const detail::ShaderKernels& kernels_for() const {
        if constexpr (detail::IsaKernels<S>::declared)
            return detail::IsaKernels<S>::for_lanes(simd::isa_lanes(isa_));
        else
            return detail::kShaderKernels<S>;
    }
    // The draw, whatever the shader: `kernels` are the shader's vertex and fragment stages.
    Result<DrawStats> draw_with(const detail::ShaderKernels& kernels, const void* shader,
                                const void* vertices, size_t vertex_count, size_t vertex_bytes,
                                const Indices& indices, Instances instances, const DrawState& state,
                                const Framebuffer& target);
    Status submit_with(const detail::ShaderKernels& kernels, const void* shader,
                       const void* vertices, size_t vertex_count, size_t vertex_bytes,
                       const Indices& indices, Instances instances, const DrawState& state,
                       const Framebuffer& target);
    Result<size_t> required_memory_bytes_for(int width, int height, size_t triangles,
                                             int varying_count, size_t shading_stride) const;

    Pipeline(std::unique_ptr<detail::PipelineContext> context, simd::Isa isa);
    std::unique_ptr<detail::PipelineContext> context_;
    simd::Isa isa_;
};

}  // namespace tessera
