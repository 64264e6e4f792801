// A writable window onto RGBA8 pixels with any row stride: a ColorImage, or the memory of a
// locked SDL streaming texture. The overlay, the font and the heat map draw through it.
#pragma once

#include <cstddef>

#include "tessera/image.h"

namespace tessera::view {

struct PixelView {
    Rgba8* pixels = nullptr;
    int width = 0, height = 0;
    ptrdiff_t stride = 0;  // pixels from one row to the next

    static PixelView of(ColorImage& image) {
        return {image.pixels().data(), image.width(), image.height(), image.width()};
    }
    Rgba8* row(int y) const { return pixels + ptrdiff_t(y) * stride; }
};

// Mixes `colour` over the pixels of the rectangle (clipped to the view) with opacity alpha in
// [0, 1]; the pixels' alpha stays.
void blend_rect(const PixelView& view, int x, int y, int width, int height, Rgba8 colour,
                float alpha);

}  // namespace tessera::view
