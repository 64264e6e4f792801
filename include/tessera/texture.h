// Textures: RGBA8, R32F, RGBA16F or RGBA32F texels with an optional mip chain, and the samplers
// that read them.
//
// Texture coordinates: u runs along a row, v down the rows; (0,0) is the top-left corner of
// texel (0,0), which is row 0 (the top row of an image), and (1,1) the bottom-right corner of
// the last texel. Texel centres sit at (i + 0.5) / size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tessera/image.h"
#include "tessera/large_page_allocator.h"
#include "tessera/math/vec.h"
#include "tessera/status.h"

namespace tessera {

// RGBA8: 4 bytes r, g, b, a. R32F: one float. RGBA16F: 4 IEEE binary16 halves (math/half.h) r,
// g, b, a at increasing addresses, so r is the low half of the first 32-bit word. RGBA32F: 4
// floats r, g, b, a.
enum class TextureFormat { rgba8, r32f, rgba16f, rgba32f };

// Bytes a texel of `format` takes; 4 for a value that is no format, as texel_bytes(ColorFormat).
constexpr size_t texel_bytes(TextureFormat format) {
    switch (format) {
        case TextureFormat::rgba8:
        case TextureFormat::r32f:
            return 4;
        case TextureFormat::rgba16f:
            return 8;
        case TextureFormat::rgba32f:
            return 16;
    }
    return 4;
}

enum class Filter {
    nearest,    // level 0, nearest texel
    bilinear,   // level 0, 2x2 texels weighted
    trilinear,  // bilinear in the two mip levels around the level of detail, blended
};

enum class Wrap { repeat, clamp_to_edge, mirrored_repeat };

struct Sampler {
    Filter filter = Filter::bilinear;
    Wrap wrap_u = Wrap::repeat;
    Wrap wrap_v = Wrap::repeat;
};

inline constexpr int kMaxMipLevels = 14;  // 8192 -> 1

// One mip level: width * height texels, row by row, each texel_bytes(format) bytes in the
// view's format (a multiple of 4, so levels are arrays of 32-bit words).
struct TextureLevel {
    int width = 0, height = 0;
    const void* texels = nullptr;
};

// A non-owning description of a texture that samplers read: cheap to copy into uniforms.
struct TextureView {
    TextureFormat format = TextureFormat::rgba8;
    int level_count = 0;
    TextureLevel levels[kMaxMipLevels];

    int width() const { return levels[0].width; }
    int height() const { return levels[0].height; }
    bool empty() const { return level_count == 0; }
};

// A texture that owns its texels and mip chain.
class Texture {
  public:
    Texture() = default;
    // Moving, assigning, build_mips and destroying wait for any pipeline's submitted work
    // first (see Pipeline::submit): texels are never freed under a draw that samples them.
    Texture(const Texture&) = default;
    Texture(Texture&& other) noexcept;
    Texture& operator=(const Texture& other);
    Texture& operator=(Texture&& other) noexcept;
    ~Texture();
    // Copies `width * height` texels, `width * height * texel_bytes(format)` bytes, from
    // `texels`: Rgba8 for rgba8, a float for r32f, 4 uint16_t half bits for rgba16f, 4 floats
    // for rgba32f.
    static Result<Texture> create(TextureFormat format, int width, int height, const void* texels,
                                  bool build_mips);
    static Result<Texture> from_image(const ColorImage& image, bool build_mips);
    // The same texture, with the image's pixels taken over as level 0 instead of copied (a
    // 4096x4096 image: 64 MB neither copied nor touched again); `image` is left empty. A
    // multisampled image is copied (its sample plane 0), as by the overload above.
    static Result<Texture> from_image(ColorImage&& image, bool build_mips);
    static Result<Texture> from_depth(const DepthImage& image, bool build_mips);
    // A float colour target's sample plane 0, in its format (R32F, RGBA16F or RGBA32F).
    static Result<Texture> from_image(const FloatImage& image, bool build_mips);

    TextureView view() const;
    TextureFormat format() const { return format_; }
    int level_count() const { return int(levels_.size()); }
    // 0 for a level the texture does not have.
    int width(int level = 0) const { return has_level(level) ? levels_[level].width : 0; }
    int height(int level = 0) const { return has_level(level) ? levels_[level].height : 0; }
    bool empty() const { return levels_.empty(); }

    // Rebuilds levels 1.. from level 0 by box filtering (each level halves, rounding down,
    // to 1x1); odd sizes weight every source texel so none is skipped. RGBA8 rounds the exact
    // average of each channel; the float formats average each channel in double and round it
    // to float (RGBA16F: halves widened to float first, the float average rounded to a half).
    void build_mips();

  private:
    bool has_level(int level) const { return level >= 0 && level < int(levels_.size()); }
    struct Level {
        int width, height;
        // texel_bytes(format) / 4 words a texel
        std::vector<uint32_t, detail::LargePageAllocator<uint32_t>> texels;
        // Or, for an RGBA8 level 0 taken over from a ColorImage, its pixels.
        std::vector<Rgba8, detail::LargePageAllocator<Rgba8>> pixels;
        const void* data() const {
            return pixels.empty() ? static_cast<const void*>(texels.data()) : pixels.data();
        }
    };
    TextureFormat format_ = TextureFormat::rgba8;
    std::vector<Level> levels_;
};

}  // namespace tessera

#include "tessera/texture_sampling.h"
