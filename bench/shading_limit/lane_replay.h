// The shading-limit benchmark's loop: a draw's visible pixels (CapturedFrame), prepared in
// advance as full registers of FragmentInput, and the draw's own fragment shader run on each in
// a bare loop: no rasterization, depth test or interpolation. Compiled once per ISA, like a
// shader's kernels (isa_kernels.h), so the loop runs at the lane width the pipeline uses.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "captured_frame.h"
#include "tessera/kernel/fragment_stage.h"
#include "tessera/simd/lanes.h"

namespace tessera::bench {

class PreparedDraw {
  public:
    virtual ~PreparedDraw() = default;
    // The timed loop: the shader once per register, its colour packed and stored.
    virtual void run() = 0;
    // The colours of the last run() at their pixels of `image` (width * height RGBA8 words).
    virtual void write_colours(uint32_t* image) const = 0;
    virtual uint64_t pixel_count() const = 0;
    virtual uint64_t call_count() const = 0;
};

struct ReplayKernels {
    // Prepares `draw`'s visible pixels of `frame`, for `shader` (an S). Pixels are taken in the
    // order the fragment stage meets a fully covered tile's (tile, 8x8 block, pixel group) and
    // packed N to a call; a call holds one facing, as in the pipeline.
    std::unique_ptr<PreparedDraw> (*prepare)(const void* shader, const CapturedFrame& frame,
                                             int draw, int tile_size);
};

template <class S>
struct IsaReplayKernels {
    static constexpr bool declared = false;
};

// Compiled once per lane width (lanes.h): each width's code is distinct.
inline namespace TESSERA_KERNEL_NAMESPACE {

// The visible pixels of `draw` in fragment-stage order, for pixel groups of gw x gh.
inline std::vector<uint32_t> visible_pixels(const CapturedFrame& frame, int draw, int tile_size,
                                            int gw, int gh) {
    std::vector<uint32_t> pixels;
    constexpr int kBlock = 8;
    for (int ty = 0; ty < frame.height; ty += tile_size)
        for (int tx = 0; tx < frame.width; tx += tile_size)
            for (int by = ty; by < ty + tile_size; by += kBlock)
                for (int bx = tx; bx < tx + tile_size; bx += kBlock)
                    for (int gy = by; gy < by + kBlock; gy += gh)
                        for (int gx = bx; gx < bx + kBlock; gx += gw)
                            for (int y = gy; y < gy + gh; ++y)
                                for (int x = gx; x < gx + gw; ++x) {
                                    if (x >= frame.width || y >= frame.height) continue;
                                    const size_t p = size_t(y) * size_t(frame.width) + size_t(x);
                                    if (frame.draw[p] == draw) pixels.push_back(uint32_t(p));
                                }
    return pixels;
}

template <class S>
class LaneReplay final : public PreparedDraw {
    static constexpr int N = simd::kWidth;
    static constexpr int K = S::varying_count;
    using F = Float<N>;
    using I = Int<N>;
    using G = simd::PixelGroup<N>;
    static constexpr size_t kGradientFloats = 2 * K + 2;
    static constexpr size_t kPrefetchCalls = 4;

  public:
    LaneReplay(const S& shader, const CapturedFrame& frame, int draw, int tile_size)
        : shader_(shader) {
        const std::vector<uint32_t> order =
            visible_pixels(frame, draw, tile_size, G::width, G::height);
        std::vector<size_t> first_gradient;
        for (size_t i = 0; i < order.size();) {
            const float facing = frame.input(order[i])[2];
            size_t end = i;
            while (end < order.size() && end - i < size_t(N) &&
                   frame.input(order[end])[2] == facing)
                ++end;
            first_gradient.push_back(gradients_.size());
            add_call(frame, &order[i], int(end - i));
            i = end;
        }
        // The table has stopped growing: the calls can point into it.
        for (size_t c = 0; c < calls_.size(); ++c)
            calls_[c].gradients = gradients_.data() + first_gradient[c];
        colours_.resize(calls_.size(), I(0));
    }

    void run() override {
        for (size_t c = 0; c < calls_.size(); ++c) {
            // The inputs stream from memory (a kilobyte a call at 16 lanes), where the fragment
            // stage makes them in registers: fetched ahead, so the loop waits on the shader only.
            if (c + kPrefetchCalls < calls_.size()) {
                const char* next = reinterpret_cast<const char*>(&calls_[c + kPrefetchCalls]);
                for (size_t b = 0; b < sizeof(FragmentInput<N, K>); b += 64)
                    __builtin_prefetch(next + b);
            }
            FragmentOutput<N> out;
            shader_.template fragment<N>(calls_[c], out);
            colours_[c] = detail::pack_rgba8(out.color);
        }
    }

    void write_colours(uint32_t* image) const override {
        for (size_t c = 0; c < calls_.size(); ++c) {
            alignas(64) int32_t lanes[N];
            colours_[c].store(lanes);
            for (int l = 0; l < counts_[c]; ++l)
                image[pixels_[c * N + size_t(l)]] = uint32_t(lanes[l]);
        }
    }

    uint64_t pixel_count() const override {
        uint64_t n = 0;
        for (int count : counts_) n += uint64_t(count);
        return n;
    }
    uint64_t call_count() const override { return calls_.size(); }

  private:
    // One call of `count` pixels; its lanes past `count` repeat the last pixel, inactive.
    void add_call(const CapturedFrame& frame, const uint32_t* pixels, int count) {
        alignas(64) float x[N], y[N], depth[N], w[N], varyings[K > 0 ? K : 1][N];
        alignas(64) int32_t gradient_index[N];
        int faces = 0;
        const size_t first = gradients_.size();
        for (int l = 0; l < N; ++l) {
            const uint32_t p = pixels[std::min(l, count - 1)];
            pixels_.push_back(p);
            const float* in = frame.input(p);
            x[l] = float(p % uint32_t(frame.width)) + 0.5f;
            y[l] = float(p / uint32_t(frame.width)) + 0.5f;
            depth[l] = in[0];
            w[l] = in[1];
            for (int i = 0; i < K; ++i) varyings[i][l] = in[CapturedFrame::kHeaderFloats + i];
            // Lanes of one face share one table entry, as the pipeline's do.
            const float* g = in + CapturedFrame::kHeaderFloats + K;
            int index = 0;
            while (index < faces &&
                   std::memcmp(&face_gradients_[(first + size_t(index)) * kGradientFloats], g,
                               sizeof(float) * kGradientFloats) != 0)
                ++index;
            if (index == faces) {
                face_gradients_.insert(face_gradients_.end(), g, g + kGradientFloats);
                gradients_.push_back(load_gradients<K>(g));
                ++faces;
            }
            gradient_index[l] = index;
        }
        FragmentInput<N, K> in;
        in.position = {F::load(x), F::load(y)};
        in.depth = F::load(depth);
        in.w = F::load(w);
        for (int i = 0; i < K; ++i) in.varyings[size_t(i)] = F::load(varyings[i]);
        in.gradient_index = I::load(gradient_index);
        in.one_face = faces == 1;
        in.front_facing = frame.input(pixels[0])[2] != 0.0f;
        in.active = Mask<N>::from_bits(count >= 32 ? ~0u : (1u << count) - 1u);
        calls_.push_back(in);
        counts_.push_back(count);
    }

    S shader_;
    std::vector<FragmentInput<N, K>> calls_;
    std::vector<VaryingGradients<K>> gradients_;
    std::vector<float> face_gradients_;  // gradients_ as floats, to compare them bit for bit
    std::vector<uint32_t> pixels_;       // N per call
    std::vector<int> counts_;
    std::vector<I> colours_;
};

template <class S>
std::unique_ptr<PreparedDraw> prepare_lanes(const void* shader, const CapturedFrame& frame,
                                            int draw, int tile_size) {
    return std::make_unique<LaneReplay<S>>(*static_cast<const S*>(shader), frame, draw, tile_size);
}

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::bench

#define TESSERA_DECLARE_REPLAY_KERNELS(...)                                  \
    template <>                                                              \
    struct tessera::bench::IsaReplayKernels<__VA_ARGS__> {                   \
        static constexpr bool declared = true;                               \
        static const ::tessera::bench::ReplayKernels& lanes1();              \
        static const ::tessera::bench::ReplayKernels& lanes4();              \
        static const ::tessera::bench::ReplayKernels& lanes8();              \
        static const ::tessera::bench::ReplayKernels& lanes16();             \
        static const ::tessera::bench::ReplayKernels& for_lanes(int lanes) { \
            return lanes >= 16  ? lanes16()                                  \
                   : lanes >= 8 ? lanes8()                                   \
                   : lanes >= 4 ? lanes4()                                   \
                                : lanes1();                                  \
        }                                                                    \
    };

#define TESSERA_DEFINE_REPLAY_KERNELS(...)                                  \
    const ::tessera::bench::ReplayKernels&                                  \
    tessera::bench::IsaReplayKernels<__VA_ARGS__>::TESSERA_KERNEL_ENTRY() { \
        static const ::tessera::bench::ReplayKernels kernels{               \
            &::tessera::bench::prepare_lanes<__VA_ARGS__>};                 \
        return kernels;                                                     \
    }
