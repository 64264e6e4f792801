// The argument checks every pipeline makes before it draws anything.
#pragma once

#include <cstddef>

#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/status.h"

namespace tessera::detail {

// On success `width` and `height` are the target's size.
Status validate_draw(size_t vertex_count, const Indices& indices, const Framebuffer& target,
                     int& width, int& height);

}  // namespace tessera::detail
