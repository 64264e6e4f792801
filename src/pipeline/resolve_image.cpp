// Resolving a multisampled colour image on the pipeline's workers: strips of rows taken from a
// shared counter, as clear_target does (a 1080p 4-sample image is 33 MB read).
#include <algorithm>
#include <atomic>

#include "image/resolve.h"
#include "pipeline/submission.h"

namespace tessera::detail {

void resolve_image(PipelineContext& context, const ColorImage& image, ColorImage& out) {
    constexpr int kStripRows = 8;
    const int height = image.height(), strips = (height + kStripRows - 1) / kStripRows;
    std::atomic<int> next{0};
    context.pool.run_shared([&](int) {
        for (int s; (s = next.fetch_add(1, std::memory_order_relaxed)) < strips;)
            resolve_rows(image, out, s * kStripRows, std::min(height, (s + 1) * kStripRows));
    });
}

}  // namespace tessera::detail
