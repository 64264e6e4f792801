// The smallest and largest value an edge function takes over the pixel centres of a rectangle
// of pixels: an affine function is extreme at corners, chosen by the signs of its slopes.
#pragma once

#include "tessera/kernel/primitive_setup.h"

namespace tessera::detail {

inline int64_t centre(int pixel) { return int64_t(pixel) * kSubPixelScale + kPixelCentre; }

// Biased values: the pixel is covered by this edge when the value is >= 0.
inline int64_t edge_min(const EdgeFunction& e, int x0, int y0, int x1, int y1) {
    return e.at(centre(e.a >= 0 ? x0 : x1), centre(e.b >= 0 ? y0 : y1)) + e.bias;
}
inline int64_t edge_max(const EdgeFunction& e, int x0, int y0, int x1, int y1) {
    return e.at(centre(e.a >= 0 ? x1 : x0), centre(e.b >= 0 ? y1 : y0)) + e.bias;
}

// How far the edge's value at a sample can differ from its value at the pixel's centre, for
// samples within `sample_reach` of it along each axis (TargetShape::sample_reach): the bounds
// over a rectangle's samples are edge_min - this and edge_max + this.
inline int64_t sample_spread(const EdgeFunction& e, int sample_reach) {
    return int64_t(sample_reach) * ((e.a < 0 ? -e.a : e.a) + (e.b < 0 ? -e.b : e.b));
}

}  // namespace tessera::detail
