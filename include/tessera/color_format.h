// The formats a colour target can have (ColorImage: RGBA8; FloatImage: the float ones), which a
// fragment shader declares for each of its outputs (shader.h).
#pragma once

#include <cstddef>

namespace tessera {

// A draw writes up to this many colour targets at once from one fragment shader (MRT).
inline constexpr int kMaxColorTargets = 4;

enum class ColorFormat {
    rgba8,    // 8-bit normalized channels: stored as round(clamp(c, 0, 1) * 255)
    r32f,     // one float, the red channel; read back as (r, 0, 0, 1)
    rgba16f,  // four IEEE halves, rounded to nearest even (math/half.h)
    rgba32f,  // four floats
};

constexpr bool is_float_format(ColorFormat f) { return f != ColorFormat::rgba8; }

constexpr size_t texel_bytes(ColorFormat f) {
    switch (f) {
        case ColorFormat::rgba8:
        case ColorFormat::r32f:
            return 4;
        case ColorFormat::rgba16f:
            return 8;
        case ColorFormat::rgba32f:
            return 16;
    }
    return 4;
}

constexpr const char* format_name(ColorFormat f) {
    switch (f) {
        case ColorFormat::rgba8:
            return "RGBA8";
        case ColorFormat::r32f:
            return "R32F";
        case ColorFormat::rgba16f:
            return "RGBA16F";
        case ColorFormat::rgba32f:
            return "RGBA32F";
    }
    return "an unknown format";
}

}  // namespace tessera
