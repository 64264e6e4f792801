// The argument checks every pipeline makes before it draws anything.
#pragma once

#include <cstddef>

#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/kernel/stage_io.h"
#include "tessera/status.h"

namespace tessera::detail {

// Any of colour targets, a depth and a stencil image, none empty, all of one size and one sample
// count (no stencil image with multisampled ones), colour target 0 not given twice, no image twice;
// `what` starts the message. On success `width` and `height` are the target's size.
Status validate_target(const Framebuffer& target, const char* what, int& width, int& height);

bool has_color_target(const Framebuffer& target);

// The framebuffer's colour targets are those the shader writes (Framebuffer, image.h): all of
// them, each of its declared format, or none.
Status validate_color_outputs(const ColorOutputs& outputs, const Framebuffer& target);

// The target's samples a pixel (1 or kMultisampleCount), once validate_target accepted it.
inline int target_samples(const Framebuffer& target) {
    for (int t = 0; t < kMaxColorTargets; ++t)
        if (target.color_target(t).present()) return target.color_target(t).samples();
    return target.depth ? target.depth->samples() : 1;
}

// Every field of the state one the pipelines support.
Status validate_state(const DrawState& state);

// The target as validate_target, the state as validate_state, instances whose indices fit
// in 32 bits, a whole number of triangles, every
// index in range.
Status validate_draw(size_t vertex_count, const Indices& indices, const Instances& instances,
                     const DrawState& state, const ColorOutputs& outputs, const Framebuffer& target,
                     int& width, int& height);

}  // namespace tessera::detail
