// Render targets: an RGBA8 colour image, a float32 depth image and an 8-bit stencil image, any
// size from 1x1 to 8192x8192. Row 0 is the top row of the picture; pixels are stored row by row.
//
// Colour and depth images hold 1 or 4 samples a pixel (MSAA 4x, multisampled targets): sample s
// of every pixel lies in plane s, a whole image's worth of rows after plane s - 1, so row(y),
// at() and as_texture() read plane 0 and sample_row(s, y) any plane; pixels() and depths() span
// every plane. A draw to 4-sample targets tests coverage and depth at the four standard sample
// positions (Direct3D's and Vulkan's, in pixels from the top-left corner, y down)
//   (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)
// and shades once a pixel (DrawState, draw.h); resolve() averages the samples into a picture.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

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
    size_t plane_size() const { return size_t(width_) * size_t(height_); }

    int width_ = 0, height_ = 0, samples_ = 1;
    std::vector<Rgba8> pixels_;
};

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
    std::vector<float> depths_;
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
    std::vector<uint8_t> values_;
};

// What a draw writes to: any of a colour, a depth and a stencil image (none is an error), all
// of one size and one sample count (a stencil image has one sample: it cannot be used with
// multisampled colour or depth images).
struct Framebuffer {
    ColorImage* color = nullptr;
    DepthImage* depth = nullptr;
    StencilImage* stencil = nullptr;
};

}  // namespace tessera
