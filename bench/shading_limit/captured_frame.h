// The inputs of the fragment shader at every visible pixel of a frame, captured by drawing the
// frame once with CaptureShader: what the shading-limit benchmark replays.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "tessera/shader.h"

namespace tessera::bench {

// Per pixel: the draw that wrote it last (-1: none) and that fragment's shader input, as
// [depth, w, front_facing, varyings[K], VaryingGradients<K>] in floats.
struct CapturedFrame {
    int width = 0, height = 0;
    int varying_count = 0;
    std::vector<int32_t> draw;
    std::vector<float> inputs;

    static constexpr int kHeaderFloats = 3;
    static int stride(int k) { return kHeaderFloats + k + 2 * k + 2; }

    CapturedFrame(int w, int h, int k)
        : width(w),
          height(h),
          varying_count(k),
          draw(size_t(w) * size_t(h), -1),
          inputs(size_t(w) * size_t(h) * size_t(stride(k))) {}

    const float* input(size_t pixel) const {
        return inputs.data() + pixel * size_t(stride(varying_count));
    }
};

// A face's gradients as 2K + 2 floats: dx, dy, dq_dx, dq_dy.
template <int K>
void store_gradients(const VaryingGradients<K>& g, float* p) {
    for (int i = 0; i < K; ++i) p[i] = g.dx[size_t(i)];
    for (int i = 0; i < K; ++i) p[K + i] = g.dy[size_t(i)];
    p[2 * K] = g.dq_dx;
    p[2 * K + 1] = g.dq_dy;
}

template <int K>
VaryingGradients<K> load_gradients(const float* p) {
    VaryingGradients<K> g;
    for (int i = 0; i < K; ++i) g.dx[size_t(i)] = p[i];
    for (int i = 0; i < K; ++i) g.dy[size_t(i)] = p[K + i];
    g.dq_dx = p[2 * K];
    g.dq_dy = p[2 * K + 1];
    return g;
}

// Draws as S draws and records each fragment that is written. Drawn one lane at a time (the
// fast pipeline with the kernels of a unit built for baseline x86-64, or the reference), in
// submission order per pixel, the last record of a pixel is its visible fragment. Every draw of
// the frame must have the frame's varying count.
template <class S>
struct CaptureShader {
    using Vertex = typename S::Vertex;
    static constexpr int varying_count = S::varying_count;
    static constexpr int K = varying_count;

    const S* shader;
    CapturedFrame* frame;
    int draw;

    VertexOutput<K> vertex(const Vertex& v, uint32_t instance) const {
        return detail::shade_vertex(*shader, v, instance);
    }

    template <int N>
    void fragment(const FragmentInput<N, K>& in, FragmentOutput<N>& out) const {
        static_assert(N == 1, "capture one lane at a time");
        shader->template fragment<1>(in, out);
        if (out.discarded.v) return;
        const size_t pixel =
            size_t(in.position.y.v) * size_t(frame->width) + size_t(in.position.x.v);
        frame->draw[pixel] = draw;
        float* p = frame->inputs.data() + pixel * size_t(CapturedFrame::stride(K));
        p[0] = in.depth.v;
        p[1] = in.w.v;
        p[2] = in.front_facing ? 1.0f : 0.0f;
        for (int i = 0; i < K; ++i) p[CapturedFrame::kHeaderFloats + i] = in.varyings[i].v;
        store_gradients(*in.gradients, p + CapturedFrame::kHeaderFloats + K);
    }
};

}  // namespace tessera::bench
