// A 5x7 bitmap font for printable ASCII, built in, drawn into pixels in software.
#pragma once

#include <cstdint>
#include <string_view>

#include "pixel_view.h"

namespace tessera::view {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = 6;  // pixels from one character to the next, at scale 1
inline constexpr int kLineHeight = 9;    // pixels from one line to the next, at scale 1

// The glyph of c as kGlyphWidth columns, bit r of a column set where row r (0 = top) is ink.
// Characters outside ' '..'~' get a hollow box.
const uint8_t* glyph(char c);

// Width and height in pixels of `text` on one line at `scale` (each font pixel scale x scale).
int text_width(std::string_view text, int scale);
inline int text_height(int scale) { return kGlyphHeight * scale; }

// Draws `text` with its top-left corner at (x, y), clipped to the view.
void draw_text(const PixelView& view, int x, int y, std::string_view text, Rgba8 colour, int scale);

}  // namespace tessera::view
