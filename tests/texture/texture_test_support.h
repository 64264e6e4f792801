// Shared by the texture tests: a plain double-precision model of OpenGL's sampling rules, written
// independently of the library (integer % for the wraps, the four-product bilinear formula,
// std::log2/std::hypot for the level of detail), random textures, memory with guard pages so
// that a read outside a texture level faults instead of going unnoticed, and the lane tests'
// inputs and their comparison of every width with width 1.
#pragma once

#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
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

// The samplers at width 1, on plain floats.
inline vec4 sample1(const TextureView& t, const Sampler& s, float u, float v, vec2 dx = {0, 0},
                    vec2 dy = {0, 0}) {
    using F1 = simd::Float<1>;
    const Vec4<F1> r = sample(t, s, Vec2<F1>(u, v), Vec2<F1>(dx.x, dx.y), Vec2<F1>(dy.x, dy.y));
    return {r.x.v, r.y.v, r.z.v, r.w.v};
}

inline vec4 sample_lod1(const TextureView& t, const Sampler& s, float u, float v, float lod) {
    using F1 = simd::Float<1>;
    const Vec4<F1> r = sample_lod(t, s, Vec2<F1>(u, v), F1(lod));
    return {r.x.v, r.y.v, r.z.v, r.w.v};
}

inline vec4 fetch1(const TextureView& t, int level, int x, int y) {
    using I1 = simd::Int<1>;
    const Vec4<simd::Float<1>> r = fetch(t, level, I1(x), I1(y));
    return {r.x.v, r.y.v, r.z.v, r.w.v};
}

// Random sampler inputs for the lane tests: coordinates, derivatives, levels of detail and texel
// indices, with a hostile value now and then.
// Coordinates and derivatives that have broken samplers before: non-finite, huge, at the edges
// of the float-to-int conversion and of the 2^23 clamp, subnormal, signed zero, just below 1.
inline const std::vector<float> kSpecials = {std::numeric_limits<float>::quiet_NaN(),
                                             std::numeric_limits<float>::infinity(),
                                             -std::numeric_limits<float>::infinity(),
                                             1e30f,
                                             -1e30f,
                                             FLT_MAX,
                                             -FLT_MAX,
                                             8388607.5f,
                                             8388608.0f,
                                             -8388609.0f,
                                             16777216.0f,
                                             3e9f,
                                             -3e9f,
                                             1e-45f,
                                             -0.0f,
                                             0.0f,
                                             1.0f,
                                             -1.0f,
                                             0.99999994f,
                                             -1e-8f,
                                             0.5f,
                                             2.5e-8f,
                                             -2147483648.0f};

struct Inputs {
    float u, v, dxu, dxv, dyu, dyv, lod;
    int x, y, level;
};

inline std::vector<Inputs> random_inputs(std::mt19937& rng, int count, int width, int height) {
    std::uniform_real_distribution<float> coord(-4.0f, 4.0f), lambda(-3.0f, 15.0f),
        angle(0.0f, 6.2832f), unit(0.0f, 1.0f);
    std::uniform_int_distribution<int> special(0, int(kSpecials.size()) - 1), texel(-20, 9000),
        level(-2, 16);
    std::vector<Inputs> inputs;
    for (int i = 0; i < count; ++i) {
        Inputs in;
        in.u = coord(rng);
        in.v = coord(rng);
        // Each lane its own level of detail, so trilinear lanes read different levels.
        const float rho = std::exp2(lambda(rng)), a = angle(rng);
        in.dxu = rho * std::cos(a) / float(width);
        in.dxv = rho * std::sin(a) / float(height);
        in.dyu = -in.dxv * 0.7f;
        in.dyv = in.dxu * 0.7f;
        in.lod = lambda(rng);
        in.x = texel(rng);
        in.y = texel(rng);
        in.level = level(rng);
        // Now and then a hostile value in one of the float inputs.
        float* fields[] = {&in.u, &in.v, &in.dxu, &in.dxv, &in.dyu, &in.dyv, &in.lod};
        for (float* f : fields)
            if (unit(rng) < 0.04f) *f = kSpecials[size_t(special(rng))];
        inputs.push_back(in);
    }
    return inputs;
}

// Lane tests: a width-N register of Inputs, and every sampler at width N against width 1, bit for
// bit, lane by lane.
template <int N>
struct Lanes {
    simd::Float<N> u, v, dxu, dxv, dyu, dyv, lod;
    simd::Int<N> x, y;
};

template <int N>
Lanes<N> load_lanes(const Inputs* in) {
    float f[7][N];
    int32_t i[2][N];
    for (int l = 0; l < N; ++l) {
        f[0][l] = in[l].u;
        f[1][l] = in[l].v;
        f[2][l] = in[l].dxu;
        f[3][l] = in[l].dxv;
        f[4][l] = in[l].dyu;
        f[5][l] = in[l].dyv;
        f[6][l] = in[l].lod;
        i[0][l] = in[l].x;
        i[1][l] = in[l].y;
    }
    using F = simd::Float<N>;
    using I = simd::Int<N>;
    return {F::load(f[0]), F::load(f[1]), F::load(f[2]), F::load(f[3]), F::load(f[4]),
            F::load(f[5]), F::load(f[6]), I::load(i[0]), I::load(i[1])};
}

template <int N>
void expect_lane_equal(const Vec4<simd::Float<N>>& wide, int lane,
                       const Vec4<simd::Float<1>>& narrow, const std::string& what) {
    for (int c = 0; c < 4; ++c) {
        ASSERT_EQ(std::bit_cast<uint32_t>(wide[c].lane(lane)), std::bit_cast<uint32_t>(narrow[c].v))
            << what << " lane " << lane << " channel " << c << ": " << wide[c].lane(lane) << " vs "
            << narrow[c].v;
    }
}

template <int N>
void compare_with_width1(const TextureView& view, const std::vector<Inputs>& inputs,
                         const std::string& name) {
    using F1 = simd::Float<1>;
    using I1 = simd::Int<1>;
    for (Filter f : test::kFilters) {
        for (Wrap wu : test::kWraps) {
            for (Wrap wv : test::kWraps) {
                Sampler s;
                s.filter = f;
                s.wrap_u = wu;
                s.wrap_v = wv;
                const std::string what = name + " " + test::filter_name(f) + " " +
                                         test::wrap_name(wu) + "/" + test::wrap_name(wv);
                for (size_t base = 0; base + N <= inputs.size(); base += N) {
                    const Lanes<N> in = load_lanes<N>(&inputs[base]);
                    const Vec2<simd::Float<N>> uv(in.u, in.v), dx(in.dxu, in.dxv),
                        dy(in.dyu, in.dyv);
                    const Vec4<simd::Float<N>> a = sample(view, s, uv, dx, dy);
                    const Vec4<simd::Float<N>> b = sample_lod(view, s, uv, in.lod);
                    const simd::Float<N> lambda = level_of_detail(view, dx, dy);
                    for (int l = 0; l < N; ++l) {
                        const Inputs& one = inputs[base + size_t(l)];
                        const Vec2<F1> uv1(one.u, one.v), dx1(one.dxu, one.dxv),
                            dy1(one.dyu, one.dyv);
                        expect_lane_equal<N>(a, l, sample(view, s, uv1, dx1, dy1),
                                             what + " sample");
                        expect_lane_equal<N>(b, l, sample_lod(view, s, uv1, F1(one.lod)),
                                             what + " sample_lod");
                        ASSERT_EQ(std::bit_cast<uint32_t>(lambda.lane(l)),
                                  std::bit_cast<uint32_t>(level_of_detail(view, dx1, dy1).v))
                            << what << " level_of_detail lane " << l;
                    }
                }
            }
        }
    }
    for (size_t base = 0; base + N <= inputs.size(); base += N) {
        const Lanes<N> in = load_lanes<N>(&inputs[base]);
        const int level = inputs[base].level;
        const Vec4<simd::Float<N>> t = fetch(view, level, in.x, in.y);
        for (int l = 0; l < N; ++l) {
            const Inputs& one = inputs[base + size_t(l)];
            expect_lane_equal<N>(t, l, fetch(view, level, I1(one.x), I1(one.y)), name + " fetch");
        }
    }
}

// Hostile coordinates, derivatives and levels of detail (kSpecials) through every sampler, and
// fetches at hostile levels and texel indices, on `view`: every channel c of every result finite
// and within [lo[c], hi[c]]. The callers give levels that end or start at an inaccessible page,
// so that a read outside a level faults.
template <int N>
void expect_hostile_inputs_bounded(const TextureView& view, const vec4& lo, const vec4& hi,
                                   const std::string& name) {
    using F = simd::Float<N>;
    std::vector<Inputs> inputs;
    for (float u : kSpecials) {
        for (float v : kSpecials) {
            Inputs in{};
            in.u = u;
            in.v = v;
            inputs.push_back(in);
        }
    }
    const auto check = [&](const Vec4<F>& r, const std::string& what) {
        for (int c = 0; c < 4; ++c) {
            for (int l = 0; l < N; ++l) {
                const float x = r[c].lane(l);
                ASSERT_TRUE(std::isfinite(x)) << what << " channel " << c;
                ASSERT_GE(x, lo[c]) << what << " channel " << c;
                ASSERT_LE(x, hi[c]) << what << " channel " << c;
            }
        }
    };
    for (Filter f : kFilters) {
        for (Wrap wu : kWraps) {
            for (Wrap wv : kWraps) {
                Sampler s;
                s.filter = f;
                s.wrap_u = wu;
                s.wrap_v = wv;
                const std::string what =
                    name + " " + filter_name(f) + " " + wrap_name(wu) + "/" + wrap_name(wv);
                const size_t derivatives = f == Filter::trilinear ? kSpecials.size() : 1;
                for (size_t d = 0; d < derivatives; ++d) {
                    const float g = kSpecials[d];
                    for (size_t base = 0; base + N <= inputs.size(); base += N) {
                        Lanes<N> in = load_lanes<N>(&inputs[base]);
                        const Vec2<F> uv(in.u, in.v);
                        check(sample(view, s, uv, Vec2<F>(F(g), F(0.0f)), Vec2<F>(F(0.0f), F(g))),
                              what + " sample");
                        check(sample_lod(view, s, uv, F(g)), what + " sample_lod");
                        if (::testing::Test::HasFatalFailure()) return;
                    }
                }
            }
        }
    }
    const int32_t ints[] = {INT32_MIN, -1, 0, 1, 8191, 8192, INT32_MAX};
    for (int level : {-1000, -1, 0, 1, 13, 14, 1000})
        for (int32_t x : ints)
            for (int32_t y : ints)
                check(fetch(view, level, simd::Int<N>(x), simd::Int<N>(y)), name + " fetch");
}

}  // namespace tessera::test
