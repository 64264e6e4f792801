#include "tessera/texture.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <new>
#include <string>
#include <utility>

#include "pipeline/work_in_flight.h"
#include "tessera/math/half.h"

namespace tessera {

namespace {

// Box filter taps along one axis. Halving an even size averages pairs. An odd size 2k+1 -> k
// uses the exact area weights (k - i, k, i + 1) / (2k + 1) over source texels 2i .. 2i+2: each
// destination texel covers (2k+1)/k source texels, so every source texel contributes the same
// total weight and the mean of the level is preserved.
struct AxisFilter {
    struct Taps {
        int count;
        std::array<int, 3> index;
        std::array<uint32_t, 3> weight;
    };
    std::vector<Taps> taps;  // one per destination texel
    uint32_t denominator;
};

AxisFilter make_axis_filter(int src, int dst) {
    AxisFilter f;
    f.taps.resize(size_t(dst));
    if (src == 1) {
        f.denominator = 1;
        f.taps[0] = {1, {0, 0, 0}, {1, 0, 0}};
    } else if (src % 2 == 0) {
        f.denominator = 2;
        for (int i = 0; i < dst; ++i) f.taps[i] = {2, {2 * i, 2 * i + 1, 0}, {1, 1, 0}};
    } else {
        const int k = src / 2;
        f.denominator = uint32_t(src);
        for (int i = 0; i < dst; ++i) {
            f.taps[i] = {
                3, {2 * i, 2 * i + 1, 2 * i + 2}, {uint32_t(k - i), uint32_t(k), uint32_t(i + 1)}};
        }
    }
    return f;
}

uint32_t pack_rgba8(const std::array<uint64_t, 4>& channels) {
    uint32_t texel = 0;
    for (int c = 0; c < 4; ++c) texel |= uint32_t(channels[c]) << (8 * c);
    return texel;
}

// The common case, both sizes even and RGBA8: each channel is (a + b + c + d + 2) / 4, the same
// as the general path gives, computed two channels at a time in 16-bit halves of a word.
void halve_rgba8(int src_w, const uint32_t* src, int dst_w, int dst_h, uint32_t* dst) {
    constexpr uint32_t kLow = 0x00ff00ffu, kRound = 0x00020002u;
    for (int y = 0; y < dst_h; ++y) {
        const uint32_t* row0 = src + size_t(2 * y) * size_t(src_w);
        const uint32_t* row1 = row0 + src_w;
        uint32_t* out = dst + size_t(y) * size_t(dst_w);
        for (int x = 0; x < dst_w; ++x) {
            const uint32_t a = row0[2 * x], b = row0[2 * x + 1], c = row1[2 * x],
                           d = row1[2 * x + 1];
            const uint32_t even = (a & kLow) + (b & kLow) + (c & kLow) + (d & kLow) + kRound;
            const uint32_t odd = ((a >> 8) & kLow) + ((b >> 8) & kLow) + ((c >> 8) & kLow) +
                                 ((d >> 8) & kLow) + kRound;
            out[x] = ((even >> 2) & kLow) | (((odd >> 2) & kLow) << 8);
        }
    }
}

// The general RGBA8 path: integer sums, then round half up: the exact box average, correctly
// rounded.
void downsample_rgba8(const AxisFilter& fx, const AxisFilter& fy, int src_w, const uint32_t* src,
                      int dst_w, int dst_h, uint32_t* dst) {
    const uint64_t denominator = uint64_t(fx.denominator) * fy.denominator;
    for (int y = 0; y < dst_h; ++y) {
        const AxisFilter::Taps& ty = fy.taps[y];
        for (int x = 0; x < dst_w; ++x) {
            const AxisFilter::Taps& tx = fx.taps[x];
            std::array<uint64_t, 4> sum{};
            for (int j = 0; j < ty.count; ++j) {
                const uint32_t* row = src + size_t(ty.index[j]) * size_t(src_w);
                for (int i = 0; i < tx.count; ++i) {
                    const uint64_t w = uint64_t(ty.weight[j]) * tx.weight[i];
                    const uint32_t t = row[tx.index[i]];
                    for (int c = 0; c < 4; ++c) sum[c] += w * ((t >> (8 * c)) & 0xffu);
                }
            }
            for (uint64_t& s : sum) s = (2 * s + denominator) / (2 * denominator);
            dst[size_t(y) * size_t(dst_w) + size_t(x)] = pack_rgba8(sum);
        }
    }
}

// The float formats' channels: how many a texel has, read as floats and written back.
template <TextureFormat kFormat>
constexpr int kFloatChannels = kFormat == TextureFormat::r32f ? 1 : 4;

template <TextureFormat kFormat>
void read_float_texel(const uint32_t* texel, float* channels) {
    if constexpr (kFormat == TextureFormat::rgba16f) {
        uint16_t halves[4];
        std::memcpy(halves, texel, sizeof(halves));
        for (int c = 0; c < 4; ++c) channels[c] = float_from_half(halves[c]);
    } else {
        std::memcpy(channels, texel, sizeof(float) * kFloatChannels<kFormat>);
    }
}

template <TextureFormat kFormat>
void write_float_texel(const float* channels, uint32_t* texel) {
    if constexpr (kFormat == TextureFormat::rgba16f) {
        uint16_t halves[4];
        for (int c = 0; c < 4; ++c) halves[c] = half_from_float(channels[c]);
        std::memcpy(texel, halves, sizeof(halves));
    } else {
        std::memcpy(texel, channels, sizeof(float) * kFloatChannels<kFormat>);
    }
}

// R32F, RGBA16F, RGBA32F: each channel's weighted sum in double (every product of a 24-bit value
// and weights below 2^26 is exact, and the sum keeps far more bits than a float), then the
// average rounded once to float, and for RGBA16F once more, to the half the format stores.
template <TextureFormat kFormat>
void downsample_float(const AxisFilter& fx, const AxisFilter& fy, int src_w, const uint32_t* src,
                      int dst_w, int dst_h, uint32_t* dst) {
    constexpr int kChannels = kFloatChannels<kFormat>;
    constexpr size_t kWords = texel_bytes(kFormat) / 4;
    const double denominator = double(uint64_t(fx.denominator) * fy.denominator);
    for (int y = 0; y < dst_h; ++y) {
        const AxisFilter::Taps& ty = fy.taps[y];
        for (int x = 0; x < dst_w; ++x) {
            const AxisFilter::Taps& tx = fx.taps[x];
            std::array<double, kChannels> sum{};
            for (int j = 0; j < ty.count; ++j) {
                const uint32_t* row = src + size_t(ty.index[j]) * size_t(src_w) * kWords;
                for (int i = 0; i < tx.count; ++i) {
                    float v[kChannels];
                    read_float_texel<kFormat>(row + size_t(tx.index[i]) * kWords, v);
                    for (int c = 0; c < kChannels; ++c)
                        sum[c] += double(ty.weight[j]) * double(tx.weight[i]) * double(v[c]);
                }
            }
            float avg[kChannels];
            for (int c = 0; c < kChannels; ++c) avg[c] = float(sum[c] / denominator);
            write_float_texel<kFormat>(avg, dst + (size_t(y) * size_t(dst_w) + size_t(x)) * kWords);
        }
    }
}

void downsample(TextureFormat format, int src_w, int src_h, const uint32_t* src, int dst_w,
                int dst_h, uint32_t* dst) {
    if (format == TextureFormat::rgba8 && src_w % 2 == 0 && src_h % 2 == 0) {
        halve_rgba8(src_w, src, dst_w, dst_h, dst);
        return;
    }
    const AxisFilter fx = make_axis_filter(src_w, dst_w);
    const AxisFilter fy = make_axis_filter(src_h, dst_h);
    switch (format) {
        case TextureFormat::rgba8:
            return downsample_rgba8(fx, fy, src_w, src, dst_w, dst_h, dst);
        case TextureFormat::r32f:
            return downsample_float<TextureFormat::r32f>(fx, fy, src_w, src, dst_w, dst_h, dst);
        case TextureFormat::rgba16f:
            return downsample_float<TextureFormat::rgba16f>(fx, fy, src_w, src, dst_w, dst_h, dst);
        case TextureFormat::rgba32f:
            return downsample_float<TextureFormat::rgba32f>(fx, fy, src_w, src, dst_w, dst_h, dst);
    }
}

// 32-bit words of storage for `width * height` texels of `format`.
size_t level_words(TextureFormat format, int width, int height) {
    return size_t(width) * size_t(height) * (texel_bytes(format) / 4);
}

bool format_known(TextureFormat format) {
    return format == TextureFormat::rgba8 || format == TextureFormat::r32f ||
           format == TextureFormat::rgba16f || format == TextureFormat::rgba32f;
}

int mip_count(int width, int height) {
    int count = 1;
    while (width > 1 || height > 1) {
        width = std::max(1, width / 2);
        height = std::max(1, height / 2);
        ++count;
    }
    return count;
}

std::string size_text(int width, int height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

// The texture with its mip chain when asked for: out_of_memory when the chain could not be had
// whole.
Result<Texture> with_mips(Texture texture, bool build_mips) {
    if (!build_mips) return texture;
    const int width = texture.width(), height = texture.height();
    texture.build_mips();
    if (texture.level_count() != mip_count(width, height)) {
        return {ErrorCode::out_of_memory,
                "cannot allocate the mip chain of a " + size_text(width, height) + " texture"};
    }
    return texture;
}

}  // namespace

Texture::Texture(Texture&& other) noexcept {
    detail::wait_for_work_in_flight();
    format_ = other.format_;
    levels_ = std::move(other.levels_);
    other.levels_.clear();
}
Texture& Texture::operator=(const Texture& other) {
    detail::wait_for_work_in_flight();
    format_ = other.format_;
    levels_ = other.levels_;
    return *this;
}
Texture& Texture::operator=(Texture&& other) noexcept {
    detail::wait_for_work_in_flight();
    format_ = other.format_;
    levels_ = std::move(other.levels_);
    other.levels_.clear();
    return *this;
}
Texture::~Texture() { detail::wait_for_work_in_flight(); }

Result<Texture> Texture::create(TextureFormat format, int width, int height, const void* texels,
                                bool build_mips) {
    if (!format_known(format)) {
        return {ErrorCode::invalid_argument, "texture format " + std::to_string(int(format)) +
                                                 " is none of rgba8, r32f, rgba16f, rgba32f"};
    }
    if (Status s = check_image_size(width, height, "texture"); !s.ok()) return s;
    if (texels == nullptr) {
        return {ErrorCode::invalid_argument,
                "texels of the " + size_text(width, height) + " texture are a null pointer"};
    }
    Texture texture;
    texture.format_ = format;
    try {
        Level level{width, height, {}, {}};
        level.texels.resize(level_words(format, width, height));
        std::memcpy(level.texels.data(), texels, level.texels.size() * sizeof(uint32_t));
        texture.levels_.push_back(std::move(level));
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory,
                "cannot allocate a " + size_text(width, height) + " texture (" +
                    std::to_string(level_words(format, width, height) * 4) + " bytes)"};
    }
    return with_mips(std::move(texture), build_mips);
}

Result<Texture> Texture::from_image(const ColorImage& image, bool build_mips) {
    if (image.empty()) {
        return {ErrorCode::invalid_argument, "cannot make a texture from an empty colour image"};
    }
    return create(TextureFormat::rgba8, image.width(), image.height(), image.pixels().data(),
                  build_mips);
}

Result<Texture> Texture::from_image(const FloatImage& image, bool build_mips) {
    if (image.empty()) {
        return {ErrorCode::invalid_argument, "cannot make a texture from an empty float image"};
    }
    return create(image.as_texture().format, image.width(), image.height(), image.data(),
                  build_mips);
}

Result<Texture> Texture::from_image(ColorImage&& image, bool build_mips) {
    if (image.empty() || image.samples() != 1) return from_image(std::as_const(image), build_mips);
    detail::wait_for_work_in_flight();  // no draw is writing the image as a target any more
    Texture texture;
    texture.format_ = TextureFormat::rgba8;
    try {
        texture.levels_.push_back(Level{image.width(), image.height(), {}, {}});
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory, "cannot make a texture from a colour image"};
    }
    texture.levels_[0].pixels = std::move(image.pixels_);
    image.pixels_.clear();
    image.width_ = image.height_ = 0;
    return with_mips(std::move(texture), build_mips);
}

Result<Texture> Texture::from_depth(const DepthImage& image, bool build_mips) {
    if (image.empty()) {
        return {ErrorCode::invalid_argument, "cannot make a texture from an empty depth image"};
    }
    return create(TextureFormat::r32f, image.width(), image.height(), image.depths().data(),
                  build_mips);
}

TextureView Texture::view() const {
    TextureView view;
    view.format = format_;
    view.level_count = std::min(int(levels_.size()), kMaxMipLevels);
    for (int i = 0; i < view.level_count; ++i) {
        view.levels[i] = {levels_[i].width, levels_[i].height, levels_[i].data()};
    }
    return view;
}

// The API never throws: when memory runs out the texture is left as it was (create() notices
// the missing levels and reports out_of_memory).
void Texture::build_mips() {
    detail::wait_for_work_in_flight();
    if (levels_.empty()) return;
    try {
        const int count = mip_count(levels_[0].width, levels_[0].height);
        levels_.reserve(size_t(count));  // so that appending below cannot fail
        std::vector<Level> mips;
        mips.reserve(size_t(count - 1));
        int w = levels_[0].width, h = levels_[0].height;
        // Level 0's words: an adopted image's Rgba8 pixels are read as the words they are in
        // memory, as the samplers read every RGBA8 level.
        const uint32_t* src = static_cast<const uint32_t*>(levels_[0].data());
        while (w > 1 || h > 1) {
            const int dw = std::max(1, w / 2), dh = std::max(1, h / 2);
            Level level{dw, dh, decltype(Level::texels)(level_words(format_, dw, dh)), {}};
            downsample(format_, w, h, src, dw, dh, level.texels.data());
            mips.push_back(std::move(level));
            src = mips.back().texels.data();
            w = dw;
            h = dh;
        }
        levels_.resize(1);
        for (Level& level : mips) levels_.push_back(std::move(level));
    } catch (const std::bad_alloc&) {
    }
}

}  // namespace tessera
