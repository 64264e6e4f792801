// The render contract's shaders over RenderVertex: a depth-only pass from the light, and one
// shader per shading mode. Texturing, alpha and shadowing are template parameters, so the
// fragment loops carry no branch on them. Every one places its vertices with the batch's
// InstancePlacement (draw_batches.h), which the renderer sets for each draw.
#pragma once

#include <array>
#include <limits>

#include "render/draw_batches.h"
#include "tessera/isa_kernels.h"
#include "tessera/shader.h"
#include "tessera/texture_sampling.h"

namespace tessera::render {

// Where a shader's base colour comes from: baseColorFactor and COLOR_0 alone, times the base
// colour texture too, or with the alpha a as well for MASK and BLEND materials (the texture is
// then always sampled: a material without one is given a white texel).
enum class BaseSource { factor, texture, texture_and_alpha };

constexpr bool with_alpha(BaseSource s) { return s == BaseSource::texture_and_alpha; }

// The contract's base colour and alpha from varyings uv (at `uv`), COLOR_0.rgb (at `uv + 2`) and,
// with alpha, COLOR_0.a (at `uv + 5`).
struct BaseColor {
    vec4 factor{1.0f, 1.0f, 1.0f, 1.0f};
    TextureView texture;
    Sampler sampler{Filter::trilinear, Wrap::repeat, Wrap::repeat};
    // MASK: a below the cutoff is discarded and the rest stored opaque (alpha_floor 1, so that
    // the picture's alpha stays 1). BLEND: nothing is discarded (-infinity) and a is the
    // blend's source alpha (floor 0).
    float alpha_cutoff = -std::numeric_limits<float>::infinity();
    float alpha_floor = 0.0f;

    // rgb = base, w = a (1 without alpha).
    template <BaseSource kSource, int N, int K>
    Vec4<Float<N>> at(const FragmentInput<N, K>& in, int uv) const {
        using F = Float<N>;
        Vec4<F> base(splat<F>(vec3(factor.x, factor.y, factor.z)), F(1.0f));
        if constexpr (kSource != BaseSource::factor) {
            const Vec4<F> t = sample<N>(texture, sampler, in.vec2_at(uv), in.ddx2(uv), in.ddy2(uv));
            base = Vec4<F>(base.xyz() * t.xyz(), with_alpha(kSource) ? F(factor.w) * t.w : F(1.0f));
        }
        if constexpr (with_alpha(kSource)) base.w = base.w * in[uv + 5];
        return Vec4<F>(base.xyz() * in.vec3_at(uv + 2), base.w);
    }

    // a alone, from uv (at `uv`) and COLOR_0.a (at `color_alpha`): for passes without colour.
    template <int N, int K>
    Float<N> alpha_at(const FragmentInput<N, K>& in, int uv, int color_alpha) const {
        using F = Float<N>;
        const Vec4<F> t = sample<N>(texture, sampler, in.vec2_at(uv), in.ddx2(uv), in.ddy2(uv));
        return F(factor.w) * t.w * in[color_alpha];
    }

    // Discards the fragments the alpha mode drops; returns the alpha to store.
    template <int N>
    Float<N> apply_alpha(Float<N> a, FragmentOutput<N>& out) const {
        out.discard(a < Float<N>(alpha_cutoff));
        return max(a, Float<N>(alpha_floor));
    }
};

// The varyings BaseColor::at reads from a vertex: uv, COLOR_0.rgb and, with alpha, COLOR_0.a.
template <BaseSource kSource>
constexpr int base_varying_count = with_alpha(kSource) ? 6 : 5;

template <BaseSource kSource, size_t K>
void put_base_varyings(const RenderVertex& v, std::array<float, K>& out, size_t at) {
    const float values[6] = {v.uv.x, v.uv.y, v.color.x, v.color.y, v.color.z, v.color.w};
    for (int i = 0; i < base_varying_count<kSource>; ++i) out[at + size_t(i)] = values[i];
}

// The clip position and, with kAlpha, the varyings BaseColor::alpha_at reads at 0 and 2: uv
// and COLOR_0.a.
template <bool kAlpha>
VertexOutput<kAlpha ? 3 : 0> position_and_alpha(const mat4& view_projection,
                                                const RenderVertex& v) {
    VertexOutput<kAlpha ? 3 : 0> o{view_projection * vec4(v.position, 1.0f)};
    if constexpr (kAlpha) o.varyings = {v.uv.x, v.uv.y, v.color.w};
    return o;
}

// The shadow pass: depth only; with kAlphaTested (MASK materials) the fragments the main pass
// discards are discarded here too, from uv and COLOR_0.a.
template <bool kAlphaTested>
struct DepthOnlyShader {
    using Vertex = RenderVertex;
    static constexpr int varying_count = kAlphaTested ? 3 : 0;
    mat4 view_projection;
    BaseColor base;
    InstancePlacement placement;

    VertexOutput<varying_count> vertex(const Vertex& v, uint32_t instance) const {
        return position_and_alpha<kAlphaTested>(view_projection, placement(v, instance));
    }
    template <int N>
    void fragment(const FragmentInput<N, varying_count>& in, FragmentOutput<N>& out) const {
        if constexpr (kAlphaTested) base.apply_alpha(base.alpha_at(in, 0, 2), out);
    }
};

template <BaseSource kSource>
struct UnlitShader {
    using Vertex = RenderVertex;
    static constexpr int varying_count = base_varying_count<kSource>;
    mat4 view_projection;
    BaseColor base;
    InstancePlacement placement;

    VertexOutput<varying_count> vertex(const Vertex& vertex, uint32_t instance) const {
        const RenderVertex v = placement(vertex, instance);
        VertexOutput<varying_count> o{view_projection * vec4(v.position, 1.0f)};
        put_base_varyings<kSource>(v, o.varyings, 0);
        return o;
    }
    template <int N>
    void fragment(const FragmentInput<N, varying_count>& in, FragmentOutput<N>& out) const {
        const Vec4<Float<N>> b = base.at<kSource>(in, 0);
        out.color = Vec4<Float<N>>(
            b.xyz(), with_alpha(kSource) ? base.apply_alpha(b.w, out) : Float<N>(1.0f));
    }
};

// Normal and depth shading show no base colour, but MASK and BLEND still apply: with
// kAlpha, uv and COLOR_0.a follow what the mode itself needs.
template <bool kAlpha>
struct NormalShader {
    using Vertex = RenderVertex;
    static constexpr int varying_count = kAlpha ? 6 : 3;
    mat4 view_projection;
    BaseColor base;
    InstancePlacement placement;

    VertexOutput<varying_count> vertex(const Vertex& vertex, uint32_t instance) const {
        const RenderVertex v = placement(vertex, instance);
        VertexOutput<varying_count> o{view_projection * vec4(v.position, 1.0f)};
        o.varyings[0] = v.normal.x;
        o.varyings[1] = v.normal.y;
        o.varyings[2] = v.normal.z;
        if constexpr (kAlpha) {
            o.varyings[3] = v.uv.x;
            o.varyings[4] = v.uv.y;
            o.varyings[5] = v.color.w;
        }
        return o;
    }
    template <int N>
    void fragment(const FragmentInput<N, varying_count>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        F alpha(1.0f);
        if constexpr (kAlpha) alpha = base.apply_alpha(base.alpha_at(in, 3, 5), out);
        out.color = Vec4<F>(normalize(in.vec3_at(0)) * F(0.5f) + Vec3<F>(F(0.5f)), alpha);
    }
};

template <bool kAlpha>
struct DepthShader {
    using Vertex = RenderVertex;
    static constexpr int varying_count = kAlpha ? 3 : 0;
    mat4 view_projection;
    BaseColor base;
    InstancePlacement placement;

    VertexOutput<varying_count> vertex(const Vertex& v, uint32_t instance) const {
        return position_and_alpha<kAlpha>(view_projection, placement(v, instance));
    }
    template <int N>
    void fragment(const FragmentInput<N, varying_count>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        F alpha(1.0f);
        if constexpr (kAlpha) alpha = base.apply_alpha(base.alpha_at(in, 0, 2), out);
        out.color = Vec4<F>(Vec3<F>(in.depth), alpha);
    }
};

template <BaseSource kSource, bool kShadowed>
struct LitShader {
    using Vertex = RenderVertex;
    // World position, normal, then the base colour's.
    static constexpr int varying_count = 6 + base_varying_count<kSource>;

    mat4 view_projection;
    mat4 light_view_projection;
    vec3 eye;
    // Towards the light: -normalize(the direction light travels). Uniforms hold what is the same
    // for every fragment of a draw, worked out once when the draw is set up, not once per call.
    vec3 to_light;
    BaseColor base;
    TextureView shadow_map;  // a DepthImage's: r32f, rows of width floats
    InstancePlacement placement;

    VertexOutput<varying_count> vertex(const Vertex& vertex, uint32_t instance) const {
        const RenderVertex v = placement(vertex, instance);
        VertexOutput<varying_count> o{view_projection * vec4(v.position, 1.0f)};
        const float world[6] = {v.position.x, v.position.y, v.position.z,
                                v.normal.x,   v.normal.y,   v.normal.z};
        for (int i = 0; i < 6; ++i) o.varyings[size_t(i)] = world[i];
        put_base_varyings<kSource>(v, o.varyings, 6);
        return o;
    }

    template <int N>
    void fragment(const FragmentInput<N, varying_count>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        const Vec3<F> p = in.vec3_at(0);
        const Vec3<F> n = normalize(in.vec3_at(3));
        const Vec3<F> l = splat<F>(to_light);
        const Vec3<F> v = normalize(splat<F>(eye) - p);
        const Vec3<F> h = normalize(l + v);
        const F n_dot_l = dot(n, l);
        F s(1.0f);
        if constexpr (kShadowed) s = shadow_factor<N>(p, n_dot_l);
        F spec = max(dot(n, h), F(0.0f));
        for (int i = 0; i < 5; ++i) spec = spec * spec;  // pow(x, 32)
        spec = select(n_dot_l > F(0.0f), F(0.25f) * s * spec, F(0.0f));
        const F diffuse = F(0.2f) + F(0.8f) * max(n_dot_l, F(0.0f)) * s;
        const Vec4<F> b = base.at<kSource>(in, 6);
        out.color = Vec4<F>(b.xyz() * diffuse + Vec3<F>(spec),
                            with_alpha(kSource) ? base.apply_alpha(b.w, out) : F(1.0f));
    }

    // The fraction of the 3x3 texels around p's texel that the light reaches (the contract's
    // percentage-closer filter), with a bias that grows as the light grazes the surface (the
    // depth a texel spans across a slope), so a lit slope does not shadow itself. Texels off
    // the map, and points whose own texel is off it, count as lit.
    template <int N>
    Float<N> shadow_factor(const Vec3<Float<N>>& p, Float<N> n_dot_l) const {
        using F = Float<N>;
        using I = Int<N>;
        // Orthographic: w = 1, so clip space is NDC.
        const Vec4<F> c = light_view_projection * Vec4<F>(p, F(1.0f));
        const F u = c.x * F(0.5f) + F(0.5f), v = c.y * F(0.5f) + F(0.5f);
        const F depth = c.z * F(0.5f) + F(0.5f);
        const int size = shadow_map.width();
        const F cos_angle = min(max(n_dot_l, F(0.05f)), F(1.0f));
        const F bias = F(0.0005f) +
                       F(1.5f) * sqrt(F(1.0f) - cos_angle * cos_angle) / cos_angle / F(float(size));
        const F biased = depth - bias;
        // The map's row 0 is the light's +y side: v counts rows from the bottom.
        const I column = truncate_to_int(floor(u * F(float(size))));
        const I row = I(size - 1) - truncate_to_int(floor(v * F(float(size))));
        const float* texels = static_cast<const float*>(shadow_map.levels[0].texels);
        F lit(0.0f);
        if (size >= 4 && all((column >= I(1)) & (column <= I(size - 3)) & (row >= I(1)) &
                             (row <= I(size - 2)))) {
            // Nearly every group: no lane's 3x3 texels leave the map, so each row's three are the
            // first of four read together (gather_quad: one 128-bit load a lane instead of three
            // gathers). The texels, and so the result, are those of the general case below.
            const I first = (row - I(1)) * I(size) + column - I(1);
            for (int j = 0; j < 3; ++j) {
                F stored[4];
                gather_quad(texels, first + I(j * size), stored);
                for (int i = 0; i < 3; ++i)
                    lit = lit + select(biased <= stored[i], F(1.0f), F(0.0f));
            }
        } else {
            // The three columns and rows around p's texel, clamped into the map for reading (the
            // gathers stay inside it) and marked where they leave it (those texels count as lit).
            const I last(size - 1);
            I columns[3], row_starts[3];
            Mask<N> column_off[3], row_off[3];
            for (int k = 0; k < 3; ++k) {
                const I x = column + I(k - 1), y = row + I(k - 1);
                column_off[k] = (x < I(0)) | (x > last);
                row_off[k] = (y < I(0)) | (y > last);
                columns[k] = min(max(x, I(0)), last);
                row_starts[k] = min(max(y, I(0)), last) * I(size);
            }
            for (int j = 0; j < 3; ++j)
                for (int i = 0; i < 3; ++i) {
                    const F stored = gather(texels, row_starts[j] + columns[i]);
                    const Mask<N> reached = row_off[j] | column_off[i] | (biased <= stored);
                    lit = lit + select(reached, F(1.0f), F(0.0f));
                }
        }
        const Mask<N> outside = (u < F(0.0f)) | (u >= F(1.0f)) | (v < F(0.0f)) | (v >= F(1.0f));
        return select(outside, F(1.0f), lit / F(9.0f));
    }
};

}  // namespace tessera::render

// The main pass's shaders, and with the shadow pass's every shader of the frame, as lists for
// X-macros: TESSERA_SCENE_SHADERS(TESSERA_DECLARE_SHADER_KERNELS) declares their kernels. In
// three groups of about equal compile time, one kernels file each (scene_kernels_*.cpp), so that
// a build compiles them side by side.
#define TESSERA_SCENE_VIEW_SHADERS(X)                                               \
    X(tessera::render::UnlitShader<tessera::render::BaseSource::factor>)            \
    X(tessera::render::UnlitShader<tessera::render::BaseSource::texture>)           \
    X(tessera::render::UnlitShader<tessera::render::BaseSource::texture_and_alpha>) \
    X(tessera::render::NormalShader<false>)                                         \
    X(tessera::render::NormalShader<true>)                                          \
    X(tessera::render::DepthShader<false>)                                          \
    X(tessera::render::DepthShader<true>)
#define TESSERA_SCENE_LIT_SHADERS(X)                                          \
    X(tessera::render::LitShader<tessera::render::BaseSource::factor, false>) \
    X(tessera::render::LitShader<tessera::render::BaseSource::factor, true>)  \
    X(tessera::render::LitShader<tessera::render::BaseSource::texture, false>)
#define TESSERA_SCENE_LIT_TEXTURED_SHADERS(X)                                            \
    X(tessera::render::LitShader<tessera::render::BaseSource::texture, true>)            \
    X(tessera::render::LitShader<tessera::render::BaseSource::texture_and_alpha, false>) \
    X(tessera::render::LitShader<tessera::render::BaseSource::texture_and_alpha, true>)
#define TESSERA_SCENE_MAIN_SHADERS(X) \
    TESSERA_SCENE_VIEW_SHADERS(X)     \
    TESSERA_SCENE_LIT_SHADERS(X)      \
    TESSERA_SCENE_LIT_TEXTURED_SHADERS(X)
#define TESSERA_SCENE_SHADOW_SHADERS(X)        \
    X(tessera::render::DepthOnlyShader<false>) \
    X(tessera::render::DepthOnlyShader<true>)
#define TESSERA_SCENE_SHADERS(X)    \
    TESSERA_SCENE_SHADOW_SHADERS(X) \
    TESSERA_SCENE_MAIN_SHADERS(X)

// Kernels for every ISA (scene_kernels_*.cpp): the tools run on any x86-64 with its widest
// lanes.
TESSERA_SCENE_SHADERS(TESSERA_DECLARE_SHADER_KERNELS)
