// Shared by the texture tests: a plain double-precision model of OpenGL's sampling rules, written
// independently of the library (integer % for the wraps, the four-product bilinear formula,
// std::log2/std::hypot for the level of detail), random textures, and memory with guard pages
// so that a read outside a texture level faults instead of going unnoticed.
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "tessera/texture.h"

namespace tessera::test {

using Colour = std::array<double, 4>;

inline Colour operator+(const Colour& a, const Colour& b) {
    return {a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]};
}
inline Colour operator*(double s, const Colour& a) {
    return {s * a[0], s * a[1], s * a[2], s * a[3]};
}

struct RefLevel {
    int width = 0, height = 0;
    std::vector<Colour> texels;
    const Colour& at(long long x, long long y) const { return texels[size_t(y * width + x)]; }
};

struct RefTexture {
    std::vector<RefLevel> levels;
};

inline RefTexture reference_of(const TextureView& view) {
    RefTexture ref;
    for (int l = 0; l < view.level_count; ++l) {
        const TextureLevel& level = view.levels[l];
        RefLevel r{level.width, level.height, {}};
        const auto* bytes = static_cast<const unsigned char*>(level.texels);
        for (int i = 0; i < level.width * level.height; ++i) {
            if (view.format == TextureFormat::rgba8) {
                r.texels.push_back({bytes[4 * i] / 255.0, bytes[4 * i + 1] / 255.0,
                                    bytes[4 * i + 2] / 255.0, bytes[4 * i + 3] / 255.0});
            } else {
                float f;
                std::memcpy(&f, bytes + 4 * i, 4);
                r.texels.push_back({double(f), 0.0, 0.0, 1.0});
            }
        }
        ref.levels.push_back(std::move(r));
    }
    return ref;
}

// OpenGL 4.6, table 8.20.
inline long long ref_wrap(long long i, int size, Wrap mode) {
    switch (mode) {
        case Wrap::repeat:
            return ((i % size) + size) % size;
        case Wrap::clamp_to_edge:
            return std::clamp<long long>(i, 0, size - 1);
        case Wrap::mirrored_repeat: {
            const long long period = 2LL * size;
            const long long a = ((i % period) + period) % period - size;
            const long long mirrored = a >= 0 ? a : -(1 + a);
            return size - 1 - mirrored;
        }
    }
    return 0;
}

inline Colour ref_nearest(const RefLevel& l, const Sampler& s, double u, double v) {
    const long long i = ref_wrap((long long)std::floor(u * l.width), l.width, s.wrap_u);
    const long long j = ref_wrap((long long)std::floor(v * l.height), l.height, s.wrap_v);
    return l.at(i, j);
}

inline Colour ref_bilinear(const RefLevel& l, const Sampler& s, double u, double v) {
    const double x = u * l.width - 0.5, y = v * l.height - 0.5;
    const long long i0 = (long long)std::floor(x), j0 = (long long)std::floor(y);
    const double a = x - double(i0), b = y - double(j0);
    const long long xi0 = ref_wrap(i0, l.width, s.wrap_u),
                    xi1 = ref_wrap(i0 + 1, l.width, s.wrap_u);
    const long long yj0 = ref_wrap(j0, l.height, s.wrap_v),
                    yj1 = ref_wrap(j0 + 1, l.height, s.wrap_v);
    return (1 - a) * (1 - b) * l.at(xi0, yj0) + a * (1 - b) * l.at(xi1, yj0) +
           (1 - a) * b * l.at(xi0, yj1) + a * b * l.at(xi1, yj1);
}

inline double ref_lod(int width, int height, double dxu, double dxv, double dyu, double dyv) {
    const double rho =
        std::max(std::hypot(dxu * width, dxv * height), std::hypot(dyu * width, dyv * height));
    return std::log2(rho);
}

inline Colour ref_trilinear(const RefTexture& t, const Sampler& s, double u, double v,
                            double lambda) {
    if (lambda <= 0) return ref_bilinear(t.levels[0], s, u, v);
    const int last = int(t.levels.size()) - 1;
    lambda = std::min(lambda, double(last));
    const int l0 = int(std::floor(lambda));
    const int l1 = std::min(l0 + 1, last);
    const double f = lambda - l0;
    return (1 - f) * ref_bilinear(t.levels[l0], s, u, v) + f * ref_bilinear(t.levels[l1], s, u, v);
}

inline Colour ref_sample(const RefTexture& t, const Sampler& s, double u, double v, double lambda) {
    switch (s.filter) {
        case Filter::nearest:
            return ref_nearest(t.levels[0], s, u, v);
        case Filter::bilinear:
            return ref_bilinear(t.levels[0], s, u, v);
        case Filter::trilinear:
            return ref_trilinear(t, s, u, v, lambda);
    }
    return {};
}

inline std::vector<Rgba8> random_rgba8(std::mt19937& rng, int count) {
    std::uniform_int_distribution<int> byte(0, 255);
    std::vector<Rgba8> texels(static_cast<size_t>(count));
    for (Rgba8& t : texels) {
        t = {uint8_t(byte(rng)), uint8_t(byte(rng)), uint8_t(byte(rng)), uint8_t(byte(rng))};
    }
    return texels;
}

inline std::vector<float> random_r32f(std::mt19937& rng, int count, float lo, float hi) {
    std::uniform_real_distribution<float> value(lo, hi);
    std::vector<float> texels(static_cast<size_t>(count));
    for (float& t : texels) t = value(rng);
    return texels;
}

inline constexpr Wrap kWraps[] = {Wrap::repeat, Wrap::clamp_to_edge, Wrap::mirrored_repeat};
inline constexpr Filter kFilters[] = {Filter::nearest, Filter::bilinear, Filter::trilinear};

inline const char* wrap_name(Wrap w) {
    switch (w) {
        case Wrap::repeat:
            return "repeat";
        case Wrap::clamp_to_edge:
            return "clamp_to_edge";
        case Wrap::mirrored_repeat:
            return "mirrored_repeat";
    }
    return "?";
}
inline const char* filter_name(Filter f) {
    switch (f) {
        case Filter::nearest:
            return "nearest";
        case Filter::bilinear:
            return "bilinear";
        case Filter::trilinear:
            return "trilinear";
    }
    return "?";
}

// `bytes` of memory with an inaccessible page right after them (at_end) or right before them,
// so that reading one byte past either end of a texture level faults.
class GuardedBuffer {
  public:
    GuardedBuffer(size_t bytes, bool at_end) {
        page_ = size_t(sysconf(_SC_PAGESIZE));
        const size_t body = (bytes + page_ - 1) / page_ * page_;
        size_ = body + 2 * page_;
        void* p = mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) throw std::runtime_error("mmap failed");
        base_ = static_cast<unsigned char*>(p);
        mprotect(base_, page_, PROT_NONE);
        mprotect(base_ + page_ + body, page_, PROT_NONE);
        data_ = at_end ? base_ + page_ + body - bytes : base_ + page_;
    }
    ~GuardedBuffer() { munmap(base_, size_); }
    GuardedBuffer(const GuardedBuffer&) = delete;
    GuardedBuffer& operator=(const GuardedBuffer&) = delete;
    void* data() { return data_; }

  private:
    size_t page_, size_;
    unsigned char* base_;
    unsigned char* data_;
};

// A copy of a texture's levels, each in guarded memory.
class GuardedTexture {
  public:
    GuardedTexture(const TextureView& source, bool at_end) : view_(source) {
        for (int l = 0; l < source.level_count; ++l) {
            const TextureLevel& level = source.levels[l];
            const size_t bytes = size_t(level.width) * size_t(level.height) * 4;
            buffers_.push_back(std::make_unique<GuardedBuffer>(bytes, at_end));
            std::memcpy(buffers_.back()->data(), level.texels, bytes);
            view_.levels[l].texels = buffers_.back()->data();
        }
    }
    const TextureView& view() const { return view_; }

  private:
    TextureView view_;
    std::vector<std::unique_ptr<GuardedBuffer>> buffers_;
};

}  // namespace tessera::test
