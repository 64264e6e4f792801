// The render contract's shaders over RenderVertex: a depth-only pass from the light, and one
// shader per shading mode. Texturing and shadowing are template parameters, so the fragment
// loops carry no branch on them.
#pragma once

#include "render/draw_batches.h"
#include "tessera/isa_kernels.h"
#include "tessera/shader.h"
#include "tessera/texture_sampling.h"

namespace tessera::render {

struct DepthOnlyShader {
    using Vertex = RenderVertex;
    static constexpr int varying_count = 0;
    mat4 view_projection;

    VertexOutput<0> vertex(const Vertex& v) const {
        return {view_projection * vec4(v.position, 1.0f)};
    }
    template <int N>
    void fragment(const FragmentInput<N, 0>&, FragmentOutput<N>&) const {}
};

// base = baseColorFactor.rgb * texture.rgb * COLOR_0.rgb, from varyings uv (at `uv`) and
// colour (at `uv + 2`).
struct BaseColor {
    vec3 factor{1.0f, 1.0f, 1.0f};
    TextureView texture;
    Sampler sampler{Filter::trilinear, Wrap::repeat, Wrap::repeat};

    template <bool kTextured, int N, int K>
    Vec3<Float<N>> at(const FragmentInput<N, K>& in, int uv) const {
        using F = Float<N>;
        Vec3<F> base = splat<F>(factor);
        if constexpr (kTextured) {
            const Vec4<F> t = sample<N>(texture, sampler, in.vec2_at(uv), in.ddx2(uv), in.ddy2(uv));
            base = base * t.xyz();
        }
        return base * in.vec3_at(uv + 2);
    }
};

template <bool kTextured>
struct UnlitShader {
    using Vertex = RenderVertex;
    static constexpr int varying_count = 5;  // uv, colour
    mat4 view_projection;
    BaseColor base;

    VertexOutput<5> vertex(const Vertex& v) const {
        return {view_projection * vec4(v.position, 1.0f),
                {v.uv.x, v.uv.y, v.color.x, v.color.y, v.color.z}};
    }
    template <int N>
    void fragment(const FragmentInput<N, 5>& in, FragmentOutput<N>& out) const {
        out.color = Vec4<Float<N>>(base.at<kTextured>(in, 0), Float<N>(1.0f));
    }
};

struct NormalShader {
    using Vertex = RenderVertex;
    static constexpr int varying_count = 3;
    mat4 view_projection;

    VertexOutput<3> vertex(const Vertex& v) const {
        return {view_projection * vec4(v.position, 1.0f), {v.normal.x, v.normal.y, v.normal.z}};
    }
    template <int N>
    void fragment(const FragmentInput<N, 3>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        out.color = Vec4<F>(normalize(in.vec3_at(0)) * F(0.5f) + Vec3<F>(F(0.5f)), F(1.0f));
    }
};

struct DepthShader {
    using Vertex = RenderVertex;
    static constexpr int varying_count = 0;
    mat4 view_projection;

    VertexOutput<0> vertex(const Vertex& v) const {
        return {view_projection * vec4(v.position, 1.0f)};
    }
    template <int N>
    void fragment(const FragmentInput<N, 0>& in, FragmentOutput<N>& out) const {
        out.color = Vec4<Float<N>>(Vec3<Float<N>>(in.depth), Float<N>(1.0f));
    }
};

template <bool kTextured, bool kShadowed>
struct LitShader {
    using Vertex = RenderVertex;
    static constexpr int varying_count = 11;  // world position, normal, uv, colour

    mat4 view_projection;
    mat4 light_view_projection;
    vec3 eye;
    // Towards the light: -normalize(the direction light travels). Uniforms hold what is the same
    // for every fragment of a draw, worked out once when the draw is set up, not once per call.
    vec3 to_light;
    BaseColor base;
    TextureView shadow_map;

    VertexOutput<11> vertex(const Vertex& v) const {
        return {view_projection * vec4(v.position, 1.0f),
                {v.position.x, v.position.y, v.position.z, v.normal.x, v.normal.y, v.normal.z,
                 v.uv.x, v.uv.y, v.color.x, v.color.y, v.color.z}};
    }

    template <int N>
    void fragment(const FragmentInput<N, 11>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        const Vec3<F> p = in.vec3_at(0);
        const Vec3<F> n = normalize(in.vec3_at(3));
        const Vec3<F> l = splat<F>(to_light);
        const Vec3<F> v = normalize(splat<F>(eye) - p);
        const Vec3<F> h = normalize(l + v);
        const F n_dot_l = dot(n, l);
        F s(1.0f);
        if constexpr (kShadowed) s = shadow_factor<N>(p);
        F spec = max(dot(n, h), F(0.0f));
        for (int i = 0; i < 5; ++i) spec = spec * spec;  // pow(x, 32)
        spec = select(n_dot_l > F(0.0f), F(0.25f) * s * spec, F(0.0f));
        const F diffuse = F(0.2f) + F(0.8f) * max(n_dot_l, F(0.0f)) * s;
        out.color = Vec4<F>(base.at<kTextured>(in, 6) * diffuse + Vec3<F>(spec), F(1.0f));
    }

    // 1 where the light reaches p, 0 in shadow; outside the map counts as lit.
    template <int N>
    Float<N> shadow_factor(const Vec3<Float<N>>& p) const {
        using F = Float<N>;
        // Orthographic: w = 1, so clip space is NDC.
        const Vec4<F> c = light_view_projection * Vec4<F>(p, F(1.0f));
        const F u = c.x * F(0.5f) + F(0.5f), v = c.y * F(0.5f) + F(0.5f);
        const F depth = c.z * F(0.5f) + F(0.5f);
        // The map's row 0 is the light's +y side: v counts rows from the bottom.
        const int size = shadow_map.width();
        const Int<N> column = truncate_to_int(floor(u * F(float(size))));
        const Int<N> row = Int<N>(size - 1) - truncate_to_int(floor(v * F(float(size))));
        const F stored = fetch<N>(shadow_map, 0, column, row).x;
        const auto outside = (u < F(0.0f)) | (u >= F(1.0f)) | (v < F(0.0f)) | (v >= F(1.0f));
        const auto lit = outside | (depth - F(0.002f) <= stored);
        return select(lit, F(1.0f), F(0.0f));
    }
};

}  // namespace tessera::render

// Kernels for every ISA (scene_kernels.cpp): the tools run on any x86-64 with its widest lanes.
TESSERA_DECLARE_SHADER_KERNELS(tessera::render::DepthOnlyShader)
TESSERA_DECLARE_SHADER_KERNELS(tessera::render::UnlitShader<false>)
TESSERA_DECLARE_SHADER_KERNELS(tessera::render::UnlitShader<true>)
TESSERA_DECLARE_SHADER_KERNELS(tessera::render::NormalShader)
TESSERA_DECLARE_SHADER_KERNELS(tessera::render::DepthShader)
TESSERA_DECLARE_SHADER_KERNELS(tessera::render::LitShader<false, false>)
TESSERA_DECLARE_SHADER_KERNELS(tessera::render::LitShader<false, true>)
TESSERA_DECLARE_SHADER_KERNELS(tessera::render::LitShader<true, false>)
TESSERA_DECLARE_SHADER_KERNELS(tessera::render::LitShader<true, true>)
