// Pipeline::clear: a target's colour and depth images filled in strips of rows that the workers
// take from a shared counter (a 1080p frame's two images are 16 MB of stores, a tenth of the
// demo's frame at 2 threads when one thread writes them).
#include <algorithm>
#include <atomic>

#include "pipeline/draw_loop.h"
#include "pipeline/pipeline_context.h"
#include "tessera/pipeline.h"

namespace tessera {

Status Pipeline::clear(const Framebuffer& target, const vec4& colour, float depth) {
    if (!target.color && !target.depth)
        return {ErrorCode::invalid_argument,
                "clear: the framebuffer has neither a colour nor a depth target"};
    if ((target.color && target.color->empty()) || (target.depth && target.depth->empty()))
        return {ErrorCode::invalid_argument, "clear: a target is an empty image"};
    if (target.color && target.depth &&
        (target.color->width() != target.depth->width() ||
         target.color->height() != target.depth->height()))
        return {ErrorCode::invalid_argument, "clear: the colour and depth targets differ in size"};
    if (!context_->pending.empty()) {  // recorded before the clear: they come first
        Result<std::vector<DrawStats>> r = detail::run_pending(*context_);
        if (!r.ok()) return r.status();
        context_->done.insert(context_->done.end(), r->begin(), r->end());
    }
    const Rgba8 value = to_rgba8(colour);
    const int width = target.color ? target.color->width() : target.depth->width();
    const int height = target.color ? target.color->height() : target.depth->height();
    constexpr int kStripRows = 16;  // 120 KiB of a 1080p colour row strip: a worker's L2 share
    const int strips = (height + kStripRows - 1) / kStripRows;
    std::atomic<int> next{0};
    context_->pool.run_shared([&](int) {
        for (int s; (s = next.fetch_add(1, std::memory_order_relaxed)) < strips;) {
            const size_t first = size_t(s) * kStripRows * size_t(width);
            const size_t count =
                size_t(std::min(kStripRows, height - s * kStripRows)) * size_t(width);
            if (target.color) std::fill_n(target.color->pixels().begin() + first, count, value);
            if (target.depth) std::fill_n(target.depth->depths().begin() + first, count, depth);
        }
    });
    return Status::success();
}

}  // namespace tessera
