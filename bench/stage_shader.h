// The stage benchmarks' shader (stage_micro_bench.cpp): a little of the lit shader's work, a
// matrix per vertex, a normalised direction and a diffuse term per fragment. Its kernels are
// compiled for every ISA (stage_kernels.cpp), so each stage can be timed at each lane width.
#pragma once

#include "tessera/isa_kernels.h"
#include "tessera/math/mat4.h"
#include "tessera/shader.h"

namespace tessera::bench {

struct StageShader {
    using Vertex = vec4;
    static constexpr int varying_count = 4;
    mat4 transform = mat4::identity();
    VertexOutput<4> vertex(const Vertex& v) const {
        return {transform * v, {v.x, v.y, v.z + 2.0f, 1.0f}};
    }
    template <int N>
    void fragment(const FragmentInput<N, 4>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        const Vec3<F> n = normalize(in.vec3_at(0));
        const F diffuse = max(dot(n, Vec3<F>(F(0.3f), F(0.5f), F(0.8f))), F(0.0f));
        out.color = Vec4<F>(diffuse, diffuse * F(0.8f), in[3] * F(0.5f), F(1.0f));
    }
};

}  // namespace tessera::bench

TESSERA_DECLARE_SHADER_KERNELS(tessera::bench::StageShader)
