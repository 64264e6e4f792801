// The shader interface: vertex and fragment shaders are plain C++ types supplied by the user.
//
// A shader is a struct (its data members are the uniforms) with
//
//   using Vertex = ...;                              // element type of the vertex buffer
//   static constexpr int varying_count = K;          // floats passed vertex -> fragment, <= 32
//   VertexOutput<K> vertex(const Vertex& v) const;   // clip-space position + varyings
//     or, for instanced draws (Instances), with the instance's index:
//   VertexOutput<K> vertex(const Vertex& v, uint32_t instance) const;
//   template <int N>
//   void fragment(const FragmentInput<N, K>& in, FragmentOutput<N>& out) const;
//
// A fragment shader writes one RGBA8 colour target unless it declares its outputs (multiple
// render targets, float targets):
//
//   static constexpr std::array<ColorFormat, T> color_formats = {ColorFormat::rgba8, ...};
//   template <int N>
//   void fragment(const FragmentInput<N, K>& in, FragmentOutput<N, T>& out) const;
//
// with 1 <= T <= kMaxColorTargets; output i (out.color for 0, out.more_colors[i - 1] after it)
// goes to the framebuffer's colour target i, which must have format color_formats[i]. The fast
// pipeline's kernels are compiled for exactly that declaration.
//
// The pipelines call these directly (templates, no virtual call or function pointer per vertex
// or fragment). `fragment` runs on N fragments at once, N being 1 in the reference pipeline and
// the build's SIMD width in the fast one; written over Float<N> and Vec*<Float<N>> it reads
// like scalar code.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>

#include "tessera/color_format.h"
#include "tessera/math/vec.h"

namespace tessera {

inline constexpr int kMaxVaryings = 32;

template <int K>
struct VertexOutput {
    vec4 position;  // clip space: visible where -w <= x, y, z <= w
    std::array<float, K> varyings{};
};

// Screen-space gradients of a triangle's perspective-divided varyings (v / w) and of 1 / w, per
// pixel step in x and y: enough to give the exact derivative of any varying at any pixel.
template <int K>
struct VaryingGradients {
    std::array<float, K> dx{}, dy{};
    float dq_dx = 0.0f, dq_dy = 0.0f;  // q = 1 / w
};

template <int N, int K>
struct FragmentInput {
    using F = Float<N>;

    Vec2<F> position;  // pixel centres in window coordinates: (x + 0.5, y + 0.5), row 0 on top
    F depth;           // window depth in [0, 1]
    F w;               // clip-space w, interpolated perspective-correctly
    std::array<F, K> varyings;
    // The gradients of each lane's face: lane l's are at gradients + gradient_index[l]. The
    // pixels of several small faces may share one call (their lanes then index different
    // faces); all lanes use gradients[0] when one_face is set.
    const VaryingGradients<K>* gradients = nullptr;
    Int<N> gradient_index{0};
    bool one_face = true;
    bool front_facing = true;  // of every lane's face: faces of both facings never share a call
    // Lanes that hold a covered fragment that passed the depth test. The other lanes run the
    // shader too (their results are thrown away); a shader with side effects checks this.
    Mask<N> active{true};

    F operator[](int i) const { return varyings[i]; }
    Vec2<F> vec2_at(int i) const { return {varyings[i], varyings[i + 1]}; }
    Vec3<F> vec3_at(int i) const { return {varyings[i], varyings[i + 1], varyings[i + 2]}; }
    Vec4<F> vec4_at(int i) const {
        return {varyings[i], varyings[i + 1], varyings[i + 2], varyings[i + 3]};
    }

    // Exact screen-space derivatives of varying i: d(P/q) = (dP - v dq) / q, with 1/q = w.
    F ddx(int i) const {
        return (gradient(gradients->dx[i]) - varyings[i] * gradient(gradients->dq_dx)) * w;
    }
    F ddy(int i) const {
        return (gradient(gradients->dy[i]) - varyings[i] * gradient(gradients->dq_dy)) * w;
    }
    Vec2<F> ddx2(int i) const { return {ddx(i), ddx(i + 1)}; }
    Vec2<F> ddy2(int i) const { return {ddy(i), ddy(i + 1)}; }

    // One gradient (a member of gradients[0]) on every lane, from each lane's own face.
    F gradient(const float& of_first_face) const {
        if (one_face) return F(of_first_face);
        return gather(&of_first_face, gradient_index * Int<N>(kGradientFloats));
    }
    static constexpr int kGradientFloats = int(sizeof(VaryingGradients<K>) / sizeof(float));
    static_assert(sizeof(VaryingGradients<K>) % sizeof(float) == 0);
};

// The colours of colour targets 0 .. Targets - 1 (Shader's color_formats) and the discards.
template <int N, int Targets = 1>
struct FragmentOutput {
    static_assert(Targets >= 1 && Targets <= kMaxColorTargets);
    Vec4<Float<N>> color{Float<N>(0.0f)};                   // target 0's
    std::array<Vec4<Float<N>>, Targets - 1> more_colors{};  // targets 1 .. Targets - 1
    Mask<N> discarded{false};

    Vec4<Float<N>>& target(int i) { return i == 0 ? color : more_colors[size_t(i - 1)]; }
    const Vec4<Float<N>>& target(int i) const {
        return i == 0 ? color : more_colors[size_t(i - 1)];
    }

    // Drops the fragments whose lanes are set in m: no depth or colour write for them.
    void discard(Mask<N> m) { discarded |= m; }
    void discard() { discarded = Mask<N>(true); }
};

// A vertex shader that takes the instance index (it is called instead of vertex(v)).
template <class S>
concept InstancedVertexShader = requires(const S& shader, const typename S::Vertex& vertex,
                                         uint32_t instance) {
    { shader.vertex(vertex, instance) } -> std::same_as<VertexOutput<S::varying_count>>;
};

// The formats of a shader's colour outputs: its color_formats, or one RGBA8 target.
template <class S>
constexpr auto color_formats_of() {
    if constexpr (requires { S::color_formats; })
        return S::color_formats;
    else
        return std::array<ColorFormat, 1>{ColorFormat::rgba8};
}
template <class S>
inline constexpr int kColorOutputs = int(color_formats_of<S>().size());

// What fragment<N> of shader S writes.
template <class S, int N>
using FragmentOutputOf = FragmentOutput<N, kColorOutputs<S>>;

template <class S>
concept Shader = requires(const S& shader, const typename S::Vertex& vertex,
                          const FragmentInput<1, S::varying_count>& in,
                          FragmentOutput<1, kColorOutputs<S>>& out) {
    requires S::varying_count >= 0 && S::varying_count <= kMaxVaryings;
    requires kColorOutputs<S>
    >= 1 && kColorOutputs<S> <= kMaxColorTargets;
    requires InstancedVertexShader<S> || requires {
        { shader.vertex(vertex) } -> std::same_as<VertexOutput<S::varying_count>>;
    };
    shader.template fragment<1>(in, out);
};

namespace detail {
// The vertex shader of instance `instance` (shaders without the instanced form ignore it).
template <class S>
[[gnu::always_inline]] inline VertexOutput<S::varying_count> shade_vertex(
    const S& shader, const typename S::Vertex& vertex, uint32_t instance) {
    if constexpr (InstancedVertexShader<S>)
        return shader.vertex(vertex, instance);
    else
        return shader.vertex(vertex);
}
}  // namespace detail

}  // namespace tessera
