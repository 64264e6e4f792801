// Resolving a multisampled colour image (image.h's resolve): the checks and the output image,
// then rows of the mean, in pieces that Pipeline::resolve splits over its workers.
#pragma once

#include "tessera/image.h"

namespace tessera::detail {

// resolve()'s errors; on success `out` is a 1-sample image of the image's size.
Status prepare_resolve(const ColorImage& image, ColorImage& out);

// Rows [first, last) of the mean, each byte (s0 + s1 + s2 + s3 + 2) / 4 (a copy of a 1-sample
// image). Written over bytes, not pixels, so that the compiler's vectors take 16 or more at once.
void resolve_rows(const ColorImage& image, ColorImage& out, int first, int last);

}  // namespace tessera::detail
