// The argument checks every pipeline makes before it draws anything.
#pragma once

#include <cstddef>

#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/status.h"

namespace tessera::detail {

// Any of a colour, a depth and a stencil image, none empty, all of one size and one sample count
// (no stencil image with multisampled ones); `what` starts the message. On success `width` and
// `height` are the target's size.
Status validate_target(const Framebuffer& target, const char* what, int& width, int& height);

// The target's samples a pixel (1 or kMultisampleCount), once validate_target accepted it.
inline int target_samples(const Framebuffer& target) {
    return target.color ? target.color->samples() : target.depth ? target.depth->samples() : 1;
}

// Every field of the state one the pipelines support.
Status validate_state(const DrawState& state);

// The target as validate_target, the state as validate_state, instances whose indices fit
// in 32 bits, a whole number of triangles, every
// index in range.
Status validate_draw(size_t vertex_count, const Indices& indices, const Instances& instances,
                     const DrawState& state, const Framebuffer& target, int& width, int& height);

}  // namespace tessera::detail
