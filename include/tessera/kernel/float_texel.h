// One texel of a float colour target (FloatImage, ColorFormat r32f, rgba16f, rgba32f) as every
// writer stores it and every reader reads it: the reference pipeline, clears, FloatImage's own
// read and write, and the fast pipeline's lanes (color_targets.h), which must agree bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "tessera/color_format.h"
#include "tessera/math/half.h"
#include "tessera/math/vec.h"

namespace tessera::detail {

// Channel values are stored as they are (rounded to a half for RGBA16F); R32F keeps red alone.
inline void store_float_texel(ColorFormat format, std::byte* texel, const vec4& colour) {
    switch (format) {
        case ColorFormat::r32f:
            std::memcpy(texel, &colour.x, sizeof(float));
            return;
        case ColorFormat::rgba16f: {
            const uint16_t halves[4] = {half_from_float(colour.x), half_from_float(colour.y),
                                        half_from_float(colour.z), half_from_float(colour.w)};
            std::memcpy(texel, halves, sizeof(halves));
            return;
        }
        case ColorFormat::rgba32f:
        case ColorFormat::rgba8:  // (never a float texel)
            std::memcpy(texel, &colour, 4 * sizeof(float));
            return;
    }
}

// R32F reads as (r, 0, 0, 1): OpenGL's missing green and blue are 0, missing alpha 1.
inline vec4 load_float_texel(ColorFormat format, const std::byte* texel) {
    vec4 c(0.0f, 0.0f, 0.0f, 1.0f);
    switch (format) {
        case ColorFormat::r32f:
            std::memcpy(&c.x, texel, sizeof(float));
            break;
        case ColorFormat::rgba16f: {
            uint16_t halves[4];
            std::memcpy(halves, texel, sizeof(halves));
            c = vec4(float_from_half(halves[0]), float_from_half(halves[1]),
                     float_from_half(halves[2]), float_from_half(halves[3]));
            break;
        }
        case ColorFormat::rgba32f:
        case ColorFormat::rgba8:
            std::memcpy(&c, texel, 4 * sizeof(float));
            break;
    }
    return c;
}

}  // namespace tessera::detail
