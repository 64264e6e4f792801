// Textures: RGBA8 or R32F texels with an optional mip chain, and the samplers that read them.
//
// Texture coordinates: u runs along a row, v down the rows; (0,0) is the top-left corner of
// texel (0,0), which is row 0 (the top row of an image), and (1,1) the bottom-right corner of
// the last texel. Texel centres sit at (i + 0.5) / size.
#pragma once

#include <cstdint>
#include <vector>

#include "tessera/image.h"
#include "tessera/math/vec.h"
#include "tessera/status.h"

namespace tessera {

enum class TextureFormat { rgba8, r32f };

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

// One mip level: width * height texels, row by row, 4 bytes each (Rgba8 or float).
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
    // Copies `width * height` texels (Rgba8 for rgba8, float for r32f) from `texels`.
    static Result<Texture> create(TextureFormat format, int width, int height, const void* texels,
                                  bool build_mips);
    static Result<Texture> from_image(const ColorImage& image, bool build_mips);
    static Result<Texture> from_depth(const DepthImage& image, bool build_mips);

    TextureView view() const;
    TextureFormat format() const { return format_; }
    int level_count() const { return int(levels_.size()); }
    // 0 for a level the texture does not have.
    int width(int level = 0) const { return has_level(level) ? levels_[level].width : 0; }
    int height(int level = 0) const { return has_level(level) ? levels_[level].height : 0; }
    bool empty() const { return levels_.empty(); }

    // Rebuilds levels 1.. from level 0 by box filtering (each level halves, rounding down,
    // to 1x1); odd sizes weight every source texel so none is skipped.
    void build_mips();

  private:
    bool has_level(int level) const { return level >= 0 && level < int(levels_.size()); }
    struct Level {
        int width, height;
        std::vector<uint32_t> texels;  // Rgba8 or float bits
    };
    TextureFormat format_ = TextureFormat::rgba8;
    std::vector<Level> levels_;
};

}  // namespace tessera

#include "tessera/texture_sampling.h"
