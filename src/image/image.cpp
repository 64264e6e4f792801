#include "tessera/image.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>
#include <string>
#include <utility>

#include "image/pixel_fill.h"
#include "image/resolve.h"
#include "pipeline/work_in_flight.h"
#include "tessera/kernel/float_texel.h"
#include "tessera/texture.h"

namespace tessera {

namespace {

uint8_t to_unorm8(float c) {
    if (!(c > 0.0f)) return 0;  // also NaN
    if (c >= 1.0f) return 255;
    return uint8_t(std::lround(c * 255.0f));  // ties away from zero, as the lanes' stores
}

template <class Storage>
Status allocate(Storage& storage, int width, int height, int samples, const char* what,
                typename Storage::value_type initial = {}, size_t per_pixel = 1) {
    if (Status s = check_image_size(width, height, what); !s.ok()) return s;
    if (Status s = check_sample_count(samples, what); !s.ok()) return s;
    const size_t count = size_t(width) * size_t(height) * size_t(samples) * per_pixel;
    try {
        storage.assign(count, initial);
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory,
                std::string("cannot allocate ") + what + " of " + std::to_string(width) + "x" +
                    std::to_string(height) +
                    (samples > 1 ? " x " + std::to_string(samples) + " samples" : "") + " (" +
                    std::to_string(count * sizeof(typename Storage::value_type)) + " bytes)"};
    }
    return Status::success();
}

}  // namespace

Rgba8 to_rgba8(const vec4& c) {
    return {to_unorm8(c.x), to_unorm8(c.y), to_unorm8(c.z), to_unorm8(c.w)};
}

vec4 to_vec4(Rgba8 c) { return vec4(c.r, c.g, c.b, c.a) / 255.0f; }

Status check_image_size(int width, int height, const char* what) {
    if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize) {
        return {ErrorCode::invalid_argument,
                std::string(what) + " size " + std::to_string(width) + "x" +
                    std::to_string(height) + " is outside 1x1 .. " + std::to_string(kMaxImageSize) +
                    "x" + std::to_string(kMaxImageSize)};
    }
    return Status::success();
}

Status check_sample_count(int samples, const char* what) {
    if (samples == 1 || samples == kMultisampleCount) return Status::success();
    return {ErrorCode::invalid_argument, std::string(what) + " of " + std::to_string(samples) +
                                             " samples a pixel: only 1 and " +
                                             std::to_string(kMultisampleCount) + " are supported"};
}

Result<ColorImage> ColorImage::create(int width, int height, int samples) {
    ColorImage image;
    if (Status s = allocate(image.pixels_, width, height, samples, "colour image"); !s.ok())
        return s;
    image.width_ = width;
    image.height_ = height;
    image.samples_ = samples;
    return image;
}

Status detail::prepare_resolve(const ColorImage& image, ColorImage& out) {
    if (image.empty()) return {ErrorCode::invalid_argument, "resolve: the image is empty"};
    if (&image == &out)
        return {ErrorCode::invalid_argument, "resolve: the output is the image itself"};
    if (out.empty() || out.samples() != 1 || out.width() != image.width() ||
        out.height() != image.height()) {
        Result<ColorImage> made = ColorImage::create(image.width(), image.height());
        if (!made.ok()) return made.status();
        out = std::move(made).value();
    }
    return Status::success();
}

void detail::resolve_rows(const ColorImage& image, ColorImage& out, int first, int last) {
    const size_t bytes = size_t(image.width()) * sizeof(Rgba8);
    for (int y = first; y < last; ++y) {
        auto* const to = reinterpret_cast<uint8_t*>(out.row(y));
        if (image.samples() == 1) {
            std::memcpy(to, image.row(y), bytes);
            continue;
        }
        static_assert(kMultisampleCount == 4);
        const auto* const s0 = reinterpret_cast<const uint8_t*>(image.sample_row(0, y));
        const auto* const s1 = reinterpret_cast<const uint8_t*>(image.sample_row(1, y));
        const auto* const s2 = reinterpret_cast<const uint8_t*>(image.sample_row(2, y));
        const auto* const s3 = reinterpret_cast<const uint8_t*>(image.sample_row(3, y));
        for (size_t i = 0; i < bytes; ++i)  // + 2: rounded half up
            to[i] = uint8_t((unsigned(s0[i]) + s1[i] + s2[i] + s3[i] + 2) >> 2);
    }
}

Status resolve(const ColorImage& image, ColorImage& out) {
    if (Status s = detail::prepare_resolve(image, out); !s.ok()) return s;
    detail::resolve_rows(image, out, 0, image.height());
    return Status::success();
}

ColorImage::ColorImage(ColorImage&& other) noexcept {
    detail::wait_for_work_in_flight();
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    samples_ = std::exchange(other.samples_, 1);
    pixels_ = std::move(other.pixels_);
    other.pixels_.clear();
}
ColorImage& ColorImage::operator=(const ColorImage& other) {
    detail::wait_for_work_in_flight();
    width_ = other.width_;
    height_ = other.height_;
    samples_ = other.samples_;
    pixels_ = other.pixels_;
    return *this;
}
ColorImage& ColorImage::operator=(ColorImage&& other) noexcept {
    detail::wait_for_work_in_flight();
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    samples_ = std::exchange(other.samples_, 1);
    pixels_ = std::move(other.pixels_);
    other.pixels_.clear();
    return *this;
}
ColorImage::~ColorImage() { detail::wait_for_work_in_flight(); }

void ColorImage::clear(Rgba8 colour) {
    detail::fill_pixels(pixels_.data(), pixels_.size(), colour);
}

TextureView ColorImage::as_texture() const {
    TextureView view;
    view.format = TextureFormat::rgba8;
    if (empty()) return view;
    view.level_count = 1;
    view.levels[0] = {width_, height_, pixels_.data()};
    return view;
}

Result<FloatImage> FloatImage::create(int width, int height, ColorFormat format, int samples) {
    if (!is_float_format(format) || int(format) > int(ColorFormat::rgba32f))
        return {ErrorCode::invalid_argument,
                "float image format " + std::to_string(int(format)) +
                    " is not R32F, RGBA16F or RGBA32F (RGBA8 images are ColorImages)"};
    FloatImage image;
    if (Status s = allocate(image.words_, width, height, samples, "float image", uint32_t(0),
                            texel_bytes(format) / sizeof(uint32_t));
        !s.ok())
        return s;
    image.width_ = width;
    image.height_ = height;
    image.samples_ = samples;
    image.format_ = format;
    return image;
}

FloatImage::FloatImage(FloatImage&& other) noexcept {
    detail::wait_for_work_in_flight();
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    samples_ = std::exchange(other.samples_, 1);
    format_ = other.format_;
    words_ = std::move(other.words_);
    other.words_.clear();
}
FloatImage& FloatImage::operator=(const FloatImage& other) {
    detail::wait_for_work_in_flight();
    width_ = other.width_;
    height_ = other.height_;
    samples_ = other.samples_;
    format_ = other.format_;
    words_ = other.words_;
    return *this;
}
FloatImage& FloatImage::operator=(FloatImage&& other) noexcept {
    detail::wait_for_work_in_flight();
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    samples_ = std::exchange(other.samples_, 1);
    format_ = other.format_;
    words_ = std::move(other.words_);
    other.words_.clear();
    return *this;
}
FloatImage::~FloatImage() { detail::wait_for_work_in_flight(); }

vec4 FloatImage::read(int x, int y, int sample) const {
    return detail::load_float_texel(format_,
                                    sample_row(sample, y) + size_t(x) * texel_bytes(format_));
}

void FloatImage::write(int x, int y, const vec4& colour, int sample) {
    detail::store_float_texel(format_, sample_row(sample, y) + size_t(x) * texel_bytes(format_),
                              colour);
}

void FloatImage::clear(const vec4& colour) {
    if (empty()) return;
    const size_t bytes = texel_bytes(format_);
    std::byte texel[16];
    detail::store_float_texel(format_, texel, colour);
    detail::fill_texels(data(), size_bytes() / bytes, texel, bytes);
}

TextureView FloatImage::as_texture() const {
    TextureView view;
    view.format = format_ == ColorFormat::rgba16f   ? TextureFormat::rgba16f
                  : format_ == ColorFormat::rgba32f ? TextureFormat::rgba32f
                                                    : TextureFormat::r32f;
    if (empty()) return view;
    view.level_count = 1;
    view.levels[0] = {width_, height_, words_.data()};
    return view;
}

Status resolve(const FloatImage& image, FloatImage& out) {
    if (image.empty()) return {ErrorCode::invalid_argument, "resolve: the image is empty"};
    if (&image == &out)
        return {ErrorCode::invalid_argument, "resolve: the output is the image itself"};
    if (out.empty() || out.samples() != 1 || out.width() != image.width() ||
        out.height() != image.height() || out.format() != image.format()) {
        Result<FloatImage> made = FloatImage::create(image.width(), image.height(), image.format());
        if (!made.ok()) return made.status();
        out = std::move(made).value();
    }
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            if (image.samples() == 1) {
                out.write(x, y, image.read(x, y));
                continue;
            }
            static_assert(kMultisampleCount == 4);
            vec4 mean;
            for (int c = 0; c < 4; ++c)
                mean[c] = ((image.read(x, y, 0)[c] + image.read(x, y, 1)[c]) +
                           (image.read(x, y, 2)[c] + image.read(x, y, 3)[c])) *
                          0.25f;
            out.write(x, y, mean);
        }
    }
    return Status::success();
}

Result<DepthImage> DepthImage::create(int width, int height, int samples) {
    DepthImage image;
    // 1.0, the far plane, as a cleared depth buffer: a new target draws with the default test.
    if (Status s = allocate(image.depths_, width, height, samples, "depth image", 1.0f); !s.ok())
        return s;
    image.width_ = width;
    image.height_ = height;
    image.samples_ = samples;
    return image;
}

DepthImage::DepthImage(DepthImage&& other) noexcept {
    detail::wait_for_work_in_flight();
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    samples_ = std::exchange(other.samples_, 1);
    depths_ = std::move(other.depths_);
    other.depths_.clear();
}
DepthImage& DepthImage::operator=(const DepthImage& other) {
    detail::wait_for_work_in_flight();
    width_ = other.width_;
    height_ = other.height_;
    samples_ = other.samples_;
    depths_ = other.depths_;
    return *this;
}
DepthImage& DepthImage::operator=(DepthImage&& other) noexcept {
    detail::wait_for_work_in_flight();
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    samples_ = std::exchange(other.samples_, 1);
    depths_ = std::move(other.depths_);
    other.depths_.clear();
    return *this;
}
DepthImage::~DepthImage() { detail::wait_for_work_in_flight(); }

void DepthImage::clear(float depth) { std::fill(depths_.begin(), depths_.end(), depth); }

TextureView DepthImage::as_texture() const {
    TextureView view;
    view.format = TextureFormat::r32f;
    if (empty()) return view;
    view.level_count = 1;
    view.levels[0] = {width_, height_, depths_.data()};
    return view;
}

Result<StencilImage> StencilImage::create(int width, int height) {
    StencilImage image;
    if (Status s = allocate(image.values_, width, height, 1, "stencil image", uint8_t(0)); !s.ok())
        return s;
    image.width_ = width;
    image.height_ = height;
    return image;
}

StencilImage::StencilImage(StencilImage&& other) noexcept {
    detail::wait_for_work_in_flight();
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    values_ = std::move(other.values_);
    other.values_.clear();
}
StencilImage& StencilImage::operator=(const StencilImage& other) {
    detail::wait_for_work_in_flight();
    width_ = other.width_;
    height_ = other.height_;
    values_ = other.values_;
    return *this;
}
StencilImage& StencilImage::operator=(StencilImage&& other) noexcept {
    detail::wait_for_work_in_flight();
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    values_ = std::move(other.values_);
    other.values_.clear();
    return *this;
}
StencilImage::~StencilImage() { detail::wait_for_work_in_flight(); }

void StencilImage::clear(uint8_t value) { std::fill(values_.begin(), values_.end(), value); }

}  // namespace tessera
