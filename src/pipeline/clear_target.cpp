// Clearing a target: its colour, depth and stencil images filled in strips of rows that the workers
// take from a shared counter (a 1080p frame's two images are 16 MB of stores, a tenth of the demo's
// frame at 2 threads when one thread writes them).
#include <algorithm>
#include <atomic>

#include "image/pixel_fill.h"
#include "pipeline/submission.h"
#include "tessera/kernel/float_texel.h"
#include "tessera/kernel/validate_draw.h"

namespace tessera::detail {

Status check_clear_target(const Framebuffer& target, int& width, int& height) {
    return validate_target(target, "clear", width, height);
}

void clear_target(PipelineContext& context, const RecordedClear& clear) {
    const Framebuffer& target = clear.target;
    // A multisampled image's planes follow each other: as many rows again a sample.
    const int width = clear.width, height = clear.height * target_samples(target);
    constexpr int kStripRows = 16;  // 120 KiB of a 1080p colour row strip: a worker's L2 share
    const int strips = (height + kStripRows - 1) / kStripRows;
    // Each float target's texel, made once.
    std::array<std::array<std::byte, 16>, kMaxColorTargets> texels{};
    for (int t = 0; t < kMaxColorTargets; ++t)
        if (FloatImage* image = target.color_target(t).floats())
            store_float_texel(image->format(), texels[size_t(t)].data(), clear.float_colour);
    std::atomic<int> next{0};
    context.pool.run_shared([&](int) {
        for (int s; (s = next.fetch_add(1, std::memory_order_relaxed)) < strips;) {
            const size_t first = size_t(s) * kStripRows * size_t(width);
            const size_t count =
                size_t(std::min(kStripRows, height - s * kStripRows)) * size_t(width);
            for (int t = 0; t < kMaxColorTargets; ++t) {
                const ColorTarget c = target.color_target(t);
                if (ColorImage* image = c.rgba8())
                    fill_pixels(image->pixels().data() + first, count, clear.colour);
                if (c.floats())
                    fill_texels(c.data() + first * texel_bytes(c.format()), count,
                                texels[size_t(t)].data(), texel_bytes(c.format()));
            }
            if (target.depth)
                std::fill_n(target.depth->depths().begin() + first, count, clear.depth);
            if (target.stencil)
                std::fill_n(target.stencil->values().begin() + first, count, clear.stencil);
        }
    });
}

}  // namespace tessera::detail
