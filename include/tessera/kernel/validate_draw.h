// The argument checks every pipeline makes before it draws anything.
#pragma once

#include <cstddef>

#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/status.h"

namespace tessera::detail {

// A colour or a depth image or both, none empty, both of one size; `what` starts the message.
// On success `width` and `height` are the target's size.
Status validate_target(const Framebuffer& target, const char* what, int& width, int& height);

// Every field of the state one the pipelines support.
Status validate_state(const DrawState& state);

// The target as validate_target, the state as validate_state, instances whose indices fit
// in 32 bits, a whole number of triangles, every
// index in range.
Status validate_draw(size_t vertex_count, const Indices& indices, const Instances& instances,
                     const DrawState& state, const Framebuffer& target, int& width, int& height);

}  // namespace tessera::detail
