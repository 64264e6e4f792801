// Render targets: RGBA8 colour images, float colour images (R32F, RGBA16F, RGBA32F), a float32
// depth image and an 8-bit stencil image, any size from 1x1 to 8192x8192. Row 0 is the top row of
// the picture; pixels are stored row by row.
//
// Colour and depth images hold 1 or 4 samples a pixel (MSAA 4x, multisampled targets): sample s
// of every pixel lies in plane s, a whole image's worth of rows after plane s - 1, so row(y),
// at() and as_texture() read plane 0 and sample_row(s, y) any plane; pixels() and depths() span
// every plane. A draw to 4-sample targets tests coverage and depth at the four standard sample
// positions (Direct3D's and Vulkan's, in pixels from the top-left corner, y down)
//   (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)
// and shades once a pixel (DrawState, draw.h); resolve() averages the samples into a picture.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "tessera/color_format.h"
#include "tessera/large_page_allocator.h"
#include "tessera/math/vec.h"
#include "tessera/status.h"

namespace tessera {

inline constexpr int kMaxImageSize = 8192;

// A multisampled image's samples a pixel: 4, the only count besides 1.
inline constexpr int kMultisampleCount = 4;

// Sample s's position in a pixel, in 1/256 pixel from its top-left corner (kSamplePositions[s]
// / 256 are the positions above).
struct SamplePosition {
    int x, y;
};
inline constexpr SamplePosition kSamplePositions[kMultisampleCount] = {
    {96, 32}, {224, 96}, {32, 160}, {160, 224}};
// The farthest a sample lies from its pixel's centre (128, 128) along either axis.
inline constexpr int kMultisampleReach = 96;

struct Rgba8 {
    uint8_t r = 0, g = 0, b = 0, a = 0;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

// round(clamp(c, 0, 1) * 255) per channel, ties away from zero (76.5 -> 77); NaN reads as 0.
Rgba8 to_rgba8(const vec4& colour);
vec4 to_vec4(Rgba8 c);

struct TextureView;

// Checks 1 <= width, height <= kMaxImageSize; `what` names the image in the message.
Status check_image_size(int width, int height, const char* what);
// Checks that `samples` is 1 or kMultisampleCount.
Status check_sample_count(int samples, const char* what);

class ColorImage {
  public:
    ColorImage() = default;
    // Moving, assigning and destroying wait for any pipeline's submitted work first (see
    // Pipeline::submit): a target is never freed or emptied under a draw.
    ColorImage(const ColorImage&) = default;
    ColorImage(ColorImage&& other) noexcept;
    ColorImage& operator=(const ColorImage& other);
    ColorImage& operator=(ColorImage&& other) noexcept;
    ~ColorImage();
    // Every pixel {0, 0, 0, 0}. Errors: a size outside 1x1 .. kMaxImageSize squared or samples
    // other than 1 and 4 (invalid_argument), no memory (out_of_memory).
    static Result<ColorImage> create(int width, int height, int samples = 1);

    int width() const { return width_; }
    int height() const { return height_; }
    int samples() const { return samples_; }
    bool empty() const { return pixels_.empty(); }
    // Row y of sample plane s.
    Rgba8* sample_row(int s, int y) { return row(y) + size_t(s) * plane_size(); }
    const Rgba8* sample_row(int s, int y) const { return row(y) + size_t(s) * plane_size(); }

    Rgba8* row(int y) { return pixels_.data() + size_t(y) * size_t(width_); }
    const Rgba8* row(int y) const { return pixels_.data() + size_t(y) * size_t(width_); }
    Rgba8& at(int x, int y) { return row(y)[x]; }
    const Rgba8& at(int x, int y) const { return row(y)[x]; }
    std::span<Rgba8> pixels() { return pixels_; }
    std::span<const Rgba8> pixels() const { return pixels_; }

    void clear(Rgba8 colour);
    void clear(const vec4& colour) { clear(to_rgba8(colour)); }

    // A one-level texture reading this image's pixels (no copy); valid while the image lives
    // and is not resized.
    TextureView as_texture() const;

  private:
    friend class Texture;  // Texture::from_image(ColorImage&&) takes pixels_ over
    size_t plane_size() const { return size_t(width_) * size_t(height_); }

    int width_ = 0, height_ = 0, samples_ = 1;
    std::vector<Rgba8, detail::LargePageAllocator<Rgba8>> pixels_;
};

// A float colour target (ColorFormat r32f, rgba16f or rgba32f): HDR colour, G-buffers, data a
// later draw samples (as_texture). Samples are planes as in ColorImage. Texels are stored as
// texel_bytes(format()) bytes, channels r, g, b, a at increasing addresses (R32F: r alone;
// RGBA16F: IEEE halves). Nothing is clamped: a draw stores its fragments' values, blended or
// not, as they are (rounded to a half for RGBA16F).
class FloatImage {
  public:
    FloatImage() = default;
    // Moving, assigning and destroying wait for any pipeline's submitted work first.
    FloatImage(const FloatImage&) = default;
    FloatImage(FloatImage&& other) noexcept;
    FloatImage& operator=(const FloatImage& other);
    FloatImage& operator=(FloatImage&& other) noexcept;
    ~FloatImage();
    // Every channel 0. Errors: a size outside 1x1 .. kMaxImageSize squared, samples other than 1
    // and 4, or format rgba8 (a ColorImage) or not a ColorFormat (invalid_argument), no memory
    // (out_of_memory).
    static Result<FloatImage> create(int width, int height, ColorFormat format, int samples = 1);

    int width() const { return width_; }
    int height() const { return height_; }
    int samples() const { return samples_; }
    ColorFormat format() const { return format_; }
    int channels() const { return format_ == ColorFormat::r32f ? 1 : 4; }
    bool empty() const { return words_.empty(); }

    // Texel (x, y) of sample plane s as a sampler reads it: R32F as (r, 0, 0, 1), halves widened.
    vec4 read(int x, int y, int sample = 0) const;
    // Stores `colour` as a draw does: R32F keeps r, RGBA16F rounds each channel to a half.
    void write(int x, int y, const vec4& colour, int sample = 0);

    // Row y of sample plane s: width() texels of texel_bytes(format()) bytes.
    std::byte* sample_row(int s, int y) { return data() + texel_offset(s, y); }
    const std::byte* sample_row(int s, int y) const { return data() + texel_offset(s, y); }
    std::byte* data() { return reinterpret_cast<std::byte*>(words_.data()); }
    const std::byte* data() const { return reinterpret_cast<const std::byte*>(words_.data()); }
    size_t size_bytes() const { return words_.size() * sizeof(uint32_t); }

    void clear(const vec4& colour);  // every texel of every sample, stored as write() stores

    // A one-level texture of plane 0 (TextureFormat r32f, rgba16f or rgba32f; no copy), valid
    // while the image lives and is not resized.
    TextureView as_texture() const;

  private:
    size_t texel_offset(int s, int y) const {
        return (size_t(s) * size_t(height_) + size_t(y)) * size_t(width_) * texel_bytes(format_);
    }

    int width_ = 0, height_ = 0, samples_ = 1;
    ColorFormat format_ = ColorFormat::r32f;
    std::vector<uint32_t, detail::LargePageAllocator<uint32_t>> words_;  // 1, 2 or 4 a texel
};

// One colour target of a Framebuffer: an RGBA8 ColorImage, a FloatImage, or none.
class ColorTarget {
  public:
    ColorTarget() = default;
    ColorTarget(std::nullptr_t) {}
    ColorTarget(ColorImage* image) : rgba8_(image) {}
    ColorTarget(FloatImage* image) : floats_(image) {}

    bool present() const { return rgba8_ != nullptr || floats_ != nullptr; }
    ColorImage* rgba8() const { return rgba8_; }
    FloatImage* floats() const { return floats_; }
    ColorFormat format() const { return floats_ ? floats_->format() : ColorFormat::rgba8; }
    // Of the image (0 and 1 sample when there is none).
    int width() const { return rgba8_ ? rgba8_->width() : floats_ ? floats_->width() : 0; }
    int height() const { return rgba8_ ? rgba8_->height() : floats_ ? floats_->height() : 0; }
    int samples() const { return rgba8_ ? rgba8_->samples() : floats_ ? floats_->samples() : 1; }
    bool empty() const { return rgba8_ ? rgba8_->empty() : !floats_ || floats_->empty(); }
    // The first texel of sample plane 0 (null without an image).
    std::byte* data() const {
        return rgba8_    ? reinterpret_cast<std::byte*>(rgba8_->pixels().data())
               : floats_ ? floats_->data()
                         : nullptr;
    }
    friend bool operator==(const ColorTarget&, const ColorTarget&) = default;

  private:
    ColorImage* rgba8_ = nullptr;
    FloatImage* floats_ = nullptr;
};

// The picture of a multisampled float image: each channel of each pixel
// ((s0 + s1) + (s2 + s3)) * 0.25 in float (halves widened first, the mean rounded to a half).
// The rest as resolve(ColorImage) below.
Status resolve(const FloatImage& image, FloatImage& out);

// The picture of a multisampled colour image (glBlitFramebuffer's resolve): each channel of
// each pixel the mean of its samples, rounded half up ((s0 + s1 + s2 + s3 + 2) / 4 in bytes).
// A 1-sample image is copied. `out` becomes a 1-sample image of the same size (reusing its
// memory when it already is one). Errors: an empty image (invalid_argument), `out` the same
// image (invalid_argument), no memory (out_of_memory).
Status resolve(const ColorImage& image, ColorImage& out);

class DepthImage {
  public:
    DepthImage() = default;
    // Moving, assigning and destroying wait for any pipeline's submitted work first (see
    // Pipeline::submit): a target is never freed or emptied under a draw.
    DepthImage(const DepthImage&) = default;
    DepthImage(DepthImage&& other) noexcept;
    DepthImage& operator=(const DepthImage& other);
    DepthImage& operator=(DepthImage&& other) noexcept;
    ~DepthImage();
    // Every depth 1.0 (the far plane, what a cleared depth buffer holds), so that a new target
    // draws with the default test (less) without a clear first.
    static Result<DepthImage> create(int width, int height, int samples = 1);

    int width() const { return width_; }
    int height() const { return height_; }
    int samples() const { return samples_; }
    bool empty() const { return depths_.empty(); }
    float* sample_row(int s, int y) { return row(y) + size_t(s) * plane_size(); }
    const float* sample_row(int s, int y) const { return row(y) + size_t(s) * plane_size(); }

    float* row(int y) { return depths_.data() + size_t(y) * size_t(width_); }
    const float* row(int y) const { return depths_.data() + size_t(y) * size_t(width_); }
    float& at(int x, int y) { return row(y)[x]; }
    float at(int x, int y) const { return row(y)[x]; }
    std::span<float> depths() { return depths_; }
    std::span<const float> depths() const { return depths_; }

    void clear(float depth);  // every sample

    // A one-level R32F texture reading this image's depths (no copy): how shadow maps are
    // sampled by a later draw.
    TextureView as_texture() const;

  private:
    size_t plane_size() const { return size_t(width_) * size_t(height_); }

    int width_ = 0, height_ = 0, samples_ = 1;
    std::vector<float, detail::LargePageAllocator<float>> depths_;
};

// An 8-bit stencil image (StencilState, draw.h).
class StencilImage {
  public:
    StencilImage() = default;
    // Moving, assigning and destroying wait for any pipeline's submitted work first.
    StencilImage(const StencilImage&) = default;
    StencilImage(StencilImage&& other) noexcept;
    StencilImage& operator=(const StencilImage& other);
    StencilImage& operator=(StencilImage&& other) noexcept;
    ~StencilImage();
    static Result<StencilImage> create(int width, int height);  // every value 0

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return values_.empty(); }

    uint8_t* row(int y) { return values_.data() + size_t(y) * size_t(width_); }
    const uint8_t* row(int y) const { return values_.data() + size_t(y) * size_t(width_); }
    uint8_t& at(int x, int y) { return row(y)[x]; }
    uint8_t at(int x, int y) const { return row(y)[x]; }
    std::span<uint8_t> values() { return values_; }
    std::span<const uint8_t> values() const { return values_; }

    void clear(uint8_t value);

  private:
    int width_ = 0, height_ = 0;
    std::vector<uint8_t, detail::LargePageAllocator<uint8_t>> values_;
};

// What a draw writes to: colour targets, a depth and a stencil image, any of them (none is an
// error), all of one size and one sample count (a stencil image has one sample: it cannot be
// used with multisampled colour or depth images).
//
// Colour target i receives the fragment shader's output i (its color_formats, shader.h):
// `color` is target 0 when it is set (the usual single RGBA8 target), colors[i] otherwise.
// A draw either writes every target its shader declares, each of the declared format, or has no
// colour target at all (a depth or stencil pass); targets past the shader's outputs, or
// the same image twice, are errors. Clears (Pipeline::clear) fill every colour target.
struct Framebuffer {
    ColorImage* color = nullptr;
    DepthImage* depth = nullptr;
    StencilImage* stencil = nullptr;
    std::array<ColorTarget, kMaxColorTargets> colors{};

    ColorTarget color_target(int i) const {
        return i == 0 && color ? ColorTarget(color) : colors[size_t(i)];
    }
};

}  // namespace tessera
