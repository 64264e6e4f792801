// The Pipeline class: configuration checks, and the draw entry point around the context.
#include "tessera/pipeline.h"

#include <algorithm>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>

#include "image/resolve.h"
#include "pipeline/draw_loop.h"
#include "pipeline/memory_plan.h"
#include "pipeline/pipeline_context.h"
#include "pipeline/submission.h"
#include "tessera/kernel/validate_draw.h"

namespace tessera {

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
    simd::Isa isa = std::min(config.max_isa, simd::best_cpu_isa());
    if (const char* requested_isa = std::getenv("TESSERA_ISA"); requested_isa && *requested_isa) {
        simd::Isa at_most;
        if (!simd::parse_isa(requested_isa, at_most))
            return {
                ErrorCode::invalid_argument,
                std::string("pipeline: TESSERA_ISA must be scalar, sse4, avx2 or avx512, got '") +
                    requested_isa + "'"};
        isa = std::min(isa, at_most);
    }
    try {
        auto context = std::make_unique<detail::PipelineContext>(config, isa);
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
        return Pipeline(std::move(context), isa);
    } catch (const std::exception& e) {
        return {ErrorCode::out_of_memory, std::string("pipeline: cannot start: ") + e.what()};
    }
}

Pipeline::Pipeline(std::unique_ptr<detail::PipelineContext> context, simd::Isa isa)
    : context_(std::move(context)), isa_(isa) {}
Pipeline::Pipeline(Pipeline&&) noexcept = default;
Pipeline& Pipeline::operator=(Pipeline&&) noexcept = default;
Pipeline::~Pipeline() = default;

int Pipeline::thread_count() const { return context_->config.threads; }
int Pipeline::tile_size() const { return context_->config.tile_size; }
int Pipeline::batch_triangles() const {
    context_->submission->wait();
    return context_->config.batch_triangles > 0 ? context_->config.batch_triangles
                                                : int(context_->last_batch_triangles);
}
const PipelineCounters& Pipeline::counters() const {
    context_->submission->wait();
    return context_->counters;
}
void Pipeline::reset_counters() {
    context_->submission->wait();
    context_->counters = {};
    for (TileStats& t : context_->tile_stats.tiles) t = {};
}

void Pipeline::set_tile_stats_enabled(bool enabled) {
    context_->submission->wait();
    detail::TileStatsState& t = context_->tile_stats;
    if (enabled == t.enabled) return;
    t = {};  // enabling starts from nothing; disabling releases the entries
    t.enabled = enabled;
}
bool Pipeline::tile_stats_enabled() const { return context_->tile_stats.enabled; }
std::span<const TileStats> Pipeline::tile_stats() const {
    context_->submission->wait();
    return context_->tile_stats.tiles;
}
int Pipeline::tile_columns() const {
    context_->submission->wait();
    return context_->tile_stats.columns;
}
int Pipeline::tile_rows() const {
    context_->submission->wait();
    return context_->tile_stats.rows;
}

size_t Pipeline::internal_memory_bytes() const {
    context_->submission->wait();
    return detail::held_memory_bytes(*context_);
}

namespace {

// The draw's arguments checked once, on the way in.
Result<detail::PendingDraw> checked_draw(const detail::ShaderKernels& kernels, const void* shader,
                                         const void* vertices, size_t vertex_count,
                                         size_t vertex_bytes, const Indices& indices,
                                         Instances instances, const DrawState& state,
                                         const Framebuffer& target) {
    int width = 0, height = 0;
    if (Status s = detail::validate_draw(vertex_count, indices, instances, state,
                                         kernels.color_outputs, target, width, height);
        !s.ok())
        return s;
    detail::PendingDraw draw{&kernels, shader, vertices, vertex_count, indices,
                             state,    target, width,    height,       vertex_bytes};
    draw.instances = instances;
    return draw;
}

// A draw kept to run later. Debug builds note what its vertices and indices hold now, for the
// check that they did not change before it runs (a draw run at once needs no such note).
detail::PendingDraw for_later(detail::PendingDraw draw) {
#ifndef NDEBUG
    draw.input_checksum = detail::input_checksum(draw);
#endif
    return draw;
}

}  // namespace

Result<DrawStats> Pipeline::draw_with(const detail::ShaderKernels& kernels, const void* shader,
                                      const void* vertices, size_t vertex_count,
                                      size_t vertex_bytes, const Indices& indices,
                                      Instances instances, const DrawState& state,
                                      const Framebuffer& target) {
    Result<detail::PendingDraw> draw = checked_draw(
        kernels, shader, vertices, vertex_count, vertex_bytes, indices, instances, state, target);
    if (!draw.ok()) return draw.status();
    detail::PipelineContext& c = *context_;
    detail::Submission& submission = *c.submission;
    std::optional<Result<DrawStats>> now;
    if (submission.run_if_idle([&] { now = detail::run_draw(c, *draw); })) return *now;
    // Commands recorded or in flight come first, in order; their stats wait for finish().
    submission.record(for_later(*draw));
    Result<std::vector<DrawStats>> r = submission.finish();
    if (!r.ok()) return r.status();
    submission.keep(std::span<const DrawStats>(*r).first(r->size() - 1));
    return r->back();
}

Status Pipeline::submit_with(const detail::ShaderKernels& kernels, const void* shader,
                             const void* vertices, size_t vertex_count, size_t vertex_bytes,
                             const Indices& indices, Instances instances, const DrawState& state,
                             const Framebuffer& target) {
    Result<detail::PendingDraw> draw = checked_draw(
        kernels, shader, vertices, vertex_count, vertex_bytes, indices, instances, state, target);
    if (!draw.ok()) return draw.status();
    context_->submission->record(for_later(*draw));
    return Status::success();
}

namespace {

Result<detail::RecordedClear> checked_clear(const Framebuffer& target, const vec4& colour,
                                            float depth, uint8_t stencil) {
    int width = 0, height = 0;
    if (Status s = detail::check_clear_target(target, width, height); !s.ok()) return s;
    return detail::RecordedClear{target, to_rgba8(colour), colour, depth, stencil, width, height};
}

}  // namespace

Status Pipeline::clear(const Framebuffer& target, const vec4& colour, float depth,
                       uint8_t stencil) {
    Result<detail::RecordedClear> clear = checked_clear(target, colour, depth, stencil);
    if (!clear.ok()) return clear.status();
    detail::PipelineContext& c = *context_;
    detail::Submission& submission = *c.submission;
    if (submission.run_if_idle([&] { detail::clear_target(c, *clear); })) return Status::success();
    submission.record(*clear);
    Result<std::vector<DrawStats>> r = submission.finish();
    if (!r.ok()) return r.status();
    submission.keep(*r);
    return Status::success();
}

Status Pipeline::resolve(const ColorImage& image, ColorImage& out) {
    if (Status s = detail::prepare_resolve(image, out); !s.ok()) return s;
    detail::PipelineContext& c = *context_;
    detail::Submission& submission = *c.submission;
    if (submission.run_if_idle([&] { detail::resolve_image(c, image, out); }))
        return Status::success();
    Result<std::vector<DrawStats>> r = submission.finish();
    if (!r.ok()) return r.status();
    submission.keep(*r);
    detail::resolve_image(c, image, out);
    return Status::success();
}

Status Pipeline::submit_clear(const Framebuffer& target, const vec4& colour, float depth,
                              uint8_t stencil) {
    Result<detail::RecordedClear> clear = checked_clear(target, colour, depth, stencil);
    if (!clear.ok()) return clear.status();
    context_->submission->record(*clear);
    return Status::success();
}

void Pipeline::flush() { context_->submission->flush(); }

Result<std::vector<DrawStats>> Pipeline::finish() { return context_->submission->finish(); }

size_t Pipeline::pending_draws() const { return context_->submission->outstanding_draws(); }

std::chrono::steady_clock::time_point Pipeline::completed_at() const {
    return context_->submission->completed_at();
}

Result<size_t> Pipeline::required_memory_bytes_for(int width, int height, size_t triangles,
                                                   int varying_count, size_t shading_stride) const {
    return detail::required_memory_bytes(*context_, width, height, triangles, varying_count,
                                         shading_stride);
}

}  // namespace tessera
