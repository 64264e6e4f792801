// Blending (BlendState) in the fast pipeline against the reference, byte for byte: every factor
// as a source and as a destination factor, of colour and of alpha, every op, the presets, a
// constant colour outside [0, 1], fragment colours outside [0, 1] and NaN, over a background
// whose alpha varies. Faces from below a pixel to larger than the target, so that blending goes
// through the fragment queue (small faces), pixel groups and whole-tile masks; for every ISA.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

// Colours from the face's uv and id, some channels outside [0, 1] and one face in 11 with a NaN
// red: what blending must clamp.
struct TranslucentShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 6;

    VertexOutput<6> vertex(const Vertex& v) const { return {v.position, v.attr}; }

    template <int N>
    void fragment(const FragmentInput<N, 6>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        const F u = in[1], v = in[2], id = floor(in[0] + F(0.5f));
        const F hue = id * F(0.618034f) - floor(id * F(0.618034f));
        const Int<N> i = truncate_to_int(id);
        const Int<N> eleventh = i - truncate_to_int(id * F(1.0f / 11.0f) + F(0.01f)) * Int<N>(11);
        const F red = select(eleventh == Int<N>(3), F(std::numeric_limits<float>::quiet_NaN()),
                             u * F(1.5f) - F(0.25f));
        out.color = {red, v, hue, (u + v) * F(0.7f) - F(0.2f)};
    }
};

struct NamedBlend {
    std::string name;
    BlendState state;
};

// Each factor once as each of the four factors, beside other factors and under every op.
std::vector<NamedBlend> blend_states() {
    std::vector<NamedBlend> out = {{"alpha", BlendState::alpha()},
                                   {"premultiplied", BlendState::premultiplied_alpha()},
                                   {"additive", BlendState::additive()},
                                   {"one-zero-add", BlendState{.enabled = true}}};
    constexpr int F = int(std::size(kBlendFactors)), O = int(std::size(kBlendOps));
    for (int f = 0; f < F; ++f) {
        BlendState b;
        b.enabled = true;
        b.src_color = kBlendFactors[f];
        b.dst_color = kBlendFactors[(f + 5) % F];
        b.color_op = kBlendOps[f % O];
        b.src_alpha = kBlendFactors[(f + 9) % F];
        b.dst_alpha = kBlendFactors[(f + 2) % F];
        b.alpha_op = kBlendOps[(f + 2) % O];
        b.constant = vec4(0.3f, 1.7f, -0.2f, 0.45f);
        out.push_back({"factor " + std::to_string(f), b});
    }
    return out;
}

TEST(Blending, EveryFactorAndOpMatchesTheReferenceExactly) {
    const int w = 83, h = 57;
    const Mesh background = soup_2d(301, w, h, 40, true);
    const Mesh layers = soup_2d(302, w, h, 120, true, 1000);
    const Mesh unsorted = soup_2d(303, w, h, 80, false, 2000);
    // Colour exact; depth as the fast pipeline promises (its planes are float, not double).
    CompareOptions options;
    options.tolerance = {0, kPromised.depth};
    std::vector<PipelineConfig> configs = configs_for_every_isa();
    for (const PipelineConfig& c : some_configs()) configs.push_back(c);
    for (const NamedBlend& blend : blend_states()) {
        auto scene = [&](auto& c) {
            TranslucentShader s;
            DrawState opaque;
            opaque.cull = CullMode::none;
            c.draw(s, background.vertices, background.indices, opaque);
            // Transparent layers as usually drawn: depth tested, no depth writes.
            DrawState st = opaque;
            st.depth_write = false;
            st.blend = blend.state;
            c.draw(s, layers.vertices, layers.indices, st);
            // Then overlapping faces in submission order only.
            st.depth_func = DepthFunc::always;
            c.draw(s, unsorted.vertices, unsorted.indices, st);
        };
        expect_matches_reference("blend " + blend.name, w, h, scene, configs, options);
    }
}

// Blending with a colour-only target, and after colour writes are turned off (no blending at
// all then: the target keeps its colour).
TEST(Blending, ColourOnlyTargetsAndColourWritesOff) {
    const int w = 40, h = 33;
    const Mesh background = soup_2d(311, w, h, 20, true);
    const Mesh layers = soup_2d(312, w, h, 60, false, 500);
    CompareOptions options;
    options.tolerance = {0, kPromised.depth};
    for (bool color_write : {true, false}) {
        auto scene = [&](auto& c) {
            c.mode = TargetMode::color_only;
            TranslucentShader s;
            DrawState st;
            st.cull = CullMode::none;
            c.draw(s, background.vertices, background.indices, st);
            st.blend = BlendState::alpha();
            st.color_write = color_write;
            c.draw(s, layers.vertices, layers.indices, st);
        };
        expect_matches_reference("colour writes " + std::to_string(color_write), w, h, scene,
                                 some_configs(), options);
    }
}

// A blend state holding a value outside its enumeration is refused by name, by both pipelines.
TEST(Blending, StateOutsideTheEnumerationsIsRefused) {
    const std::pair<const char*, void (*)(BlendState&)> broken[] = {
        {"blend.src_color", [](BlendState& b) { b.src_color = BlendFactor(15); }},
        {"blend.dst_alpha", [](BlendState& b) { b.dst_alpha = BlendFactor(-1); }},
        {"blend.color_op", [](BlendState& b) { b.color_op = BlendOp(5); }},
        {"blend.alpha_op", [](BlendState& b) { b.alpha_op = BlendOp(99); }},
    };
    for (const auto& [field, spoil] : broken) {
        DrawState st;
        st.blend = BlendState::alpha();
        spoil(st.blend);
        expect_refused(st, field);
    }
}

}  // namespace
}  // namespace tessera::test
