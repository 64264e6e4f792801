// The demo's two shaders: a depth-only pass from the light, and per-pixel lighting with
// specular and a shadow-map lookup (the render contract's "lit" formula).
#pragma once

#include "demo_scene.h"
#include "tessera/shader.h"
#include "tessera/texture.h"

namespace tessera::demo {

struct ShadowShader {
    using Vertex = MeshVertex;
    static constexpr int varying_count = 0;
    mat4 light_view_projection;

    VertexOutput<0> vertex(const Vertex& v) const {
        return {light_view_projection * vec4(v.position, 1.0f)};
    }
    template <int N>
    void fragment(const FragmentInput<N, 0>&, FragmentOutput<N>&) const {}
};

struct LitShader {
    using Vertex = MeshVertex;
    // world position (3), normal (3), uv (2), vertex colour (3)
    static constexpr int varying_count = 11;

    mat4 view_projection;
    mat4 light_view_projection;
    vec3 eye;
    vec3 light_dir;            // the direction light travels
    TextureView base_texture;  // empty: white
    Sampler base_sampler{Filter::trilinear, Wrap::repeat, Wrap::repeat};
    TextureView shadow_map;  // empty: no shadows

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
        Vec3<F> base = in.vec3_at(8);
        if (!base_texture.empty()) {
            const Vec4<F> t =
                sample<N>(base_texture, base_sampler, in.vec2_at(6), in.ddx2(6), in.ddy2(6));
            base = base * t.xyz();
        }
        const Vec3<F> l = splat<F>(-normalize(light_dir));
        const Vec3<F> v = normalize(splat<F>(eye) - p);
        const Vec3<F> h = normalize(l + v);
        const F n_dot_l = dot(n, l);
        const F s = shadow_factor<N>(p);
        F spec = max(dot(n, h), F(0.0f));
        for (int i = 0; i < 5; ++i) spec = spec * spec;  // pow(x, 32)
        spec = select(n_dot_l > F(0.0f), F(0.25f) * s * spec, F(0.0f));
        const F diffuse = F(0.2f) + F(0.8f) * max(n_dot_l, F(0.0f)) * s;
        out.color = Vec4<F>(base * diffuse + Vec3<F>(spec), F(1.0f));
    }

    // 1 where the light reaches p, 0 in shadow; outside the map counts as lit.
    template <int N>
    Float<N> shadow_factor(const Vec3<Float<N>>& p) const {
        using F = Float<N>;
        if (shadow_map.empty()) return F(1.0f);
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

}  // namespace tessera::demo
