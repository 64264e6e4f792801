// Shared helpers of the reference pipeline tests: simple shaders and independent oracles.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tessera/math/mat4.h"
#include "tessera/reference.h"

namespace tessera::test {

// Every BlendFactor and BlendOp, in their enumerations' order.
inline constexpr BlendFactor kBlendFactors[] = {
    BlendFactor::zero,
    BlendFactor::one,
    BlendFactor::src_color,
    BlendFactor::one_minus_src_color,
    BlendFactor::dst_color,
    BlendFactor::one_minus_dst_color,
    BlendFactor::src_alpha,
    BlendFactor::one_minus_src_alpha,
    BlendFactor::dst_alpha,
    BlendFactor::one_minus_dst_alpha,
    BlendFactor::constant_color,
    BlendFactor::one_minus_constant_color,
    BlendFactor::constant_alpha,
    BlendFactor::one_minus_constant_alpha,
    BlendFactor::src_alpha_saturate,
};
inline constexpr BlendOp kBlendOps[] = {BlendOp::add, BlendOp::subtract, BlendOp::reverse_subtract,
                                        BlendOp::min, BlendOp::max};

// A vertex given directly in clip space, with four free attributes.
struct ClipSpaceVertex {
    vec4 position;
    std::array<float, 4> attributes{};
};

// Passes positions through, colours each fragment with its attributes, and counts how many
// times each pixel is shaded (only lanes that are active).
struct CountingShader {
    using Vertex = ClipSpaceVertex;
    static constexpr int varying_count = 4;

    std::vector<int>* hits = nullptr;
    int width = 0;

    VertexOutput<4> vertex(const Vertex& v) const { return {v.position, v.attributes}; }

    template <int N>
    void fragment(const FragmentInput<N, 4>& in, FragmentOutput<N>& out) const {
        if (hits) {
            for (int l = 0; l < N; ++l) {
                if (!in.active.lane(l)) continue;
                const int x = int(in.position.x.lane(l)), y = int(in.position.y.lane(l));
                ++(*hits)[size_t(y) * size_t(width) + size_t(x)];
            }
        }
        out.color = in.vec4_at(0);
    }
};

// Clip-space position (w = 1) of the window position (x, y) given in 1/256 pixel on a
// width x height target. Exact in float for power-of-two sizes up to 4096, so the pipeline
// snaps it back to exactly (x, y).
inline vec4 window_fixed_to_clip(int64_t x, int64_t y, int width, int height) {
    const double nx = double(x) / (128.0 * width) - 1.0;
    const double ny = 1.0 - double(y) / (128.0 * height);
    return {float(nx), float(ny), 0.0f, 1.0f};
}

struct Fixed2 {
    int64_t x, y;
};

// Independent coverage rule, phrased geometrically rather than as the pipeline's biased edge
// functions: a pixel centre strictly inside is covered; one exactly on an edge is covered when
// that edge is a top edge (horizontal, the triangle below it in the picture) or a left edge
// (the triangle to its right).
inline bool oracle_covers(Fixed2 p0, Fixed2 p1, Fixed2 p2, int px, int py) {
    const Fixed2 c{int64_t(px) * 256 + 128, int64_t(py) * 256 + 128};
    const Fixed2 v[3] = {p0, p1, p2};
    auto cross = [](Fixed2 a, Fixed2 b, Fixed2 p) {
        return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    };
    if (cross(p0, p1, p2) == 0) return false;
    for (int i = 0; i < 3; ++i) {
        const Fixed2 a = v[i], b = v[(i + 1) % 3], r = v[(i + 2) % 3];
        const int64_t s = cross(a, b, c), sr = cross(a, b, r);
        if (s == 0) {
            bool top_or_left;
            if (a.y == b.y) {
                top_or_left = r.y > a.y;  // triangle below a horizontal edge: top edge
            } else {
                // x of the edge's line at the height of r, compared exactly as fractions.
                const int64_t num = a.x * (b.y - a.y) + (r.y - a.y) * (b.x - a.x);
                const int64_t den = b.y - a.y;
                top_or_left = den > 0 ? r.x * den > num : r.x * den < num;
            }
            if (!top_or_left) return false;
        } else if ((s > 0) != (sr > 0)) {
            return false;
        }
    }
    return true;
}

// A colour + depth framebuffer for tests.
struct Targets {
    ColorImage color;
    DepthImage depth;
    StencilImage stencil;  // all 0
    Targets(int w, int h) {
        color = std::move(ColorImage::create(w, h).value());
        depth = std::move(DepthImage::create(w, h).value());
        stencil = std::move(StencilImage::create(w, h).value());
        color.clear(Rgba8{0, 0, 0, 0});
        depth.clear(1.0f);
    }
    Framebuffer framebuffer() { return {&color, &depth, &stencil}; }
};

}  // namespace tessera::test
