// Fixed-function state through the fast pipeline: the eight depth functions (ties included),
// depth and colour write masks, colour-only and depth-only targets, discard and face culling,
// each diffed against the reference's picture and DrawStats.
#include <gtest/gtest.h>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

// A full-screen quad whose corners have different w and z (two triangles in different planes,
// perspective-correct varyings), moved in depth by `shift` in NDC: the window depth of every
// pixel moves by exactly shift / 2, so layers drawn with different shifts never tie and layers
// drawn with the same shift tie bit for bit (same vertices, same arithmetic).
Mesh tilted_quad(float shift, uint32_t id) {
    const float x[4] = {-1, 1, 1, -1}, y[4] = {-1, -1, 1, 1};
    const float z[4] = {-0.6f, 0.2f, 0.7f, -0.1f}, w[4] = {1.0f, 2.0f, 0.7f, 1.4f};
    const float u[4] = {0, 1, 1, 0}, v[4] = {0, 0, 1, 1};
    Mesh m;
    for (int i = 0; i < 4; ++i)
        m.vertices.push_back({{x[i] * w[i], y[i] * w[i], (z[i] + shift) * w[i], w[i]},
                              {float(id), u[i], v[i], 0, 0, 0}});
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

// A full-screen quad at one NDC depth.
Mesh flat_quad(float z, uint32_t id) {
    Mesh m;
    for (vec4 p : {vec4(-1, -1, z, 1), vec4(1, -1, z, 1), vec4(1, 1, z, 1), vec4(-1, 1, z, 1)})
        m.vertices.push_back({p, {float(id), 0.3f, 0.6f, 0, 0, 0}});
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

const char* func_name(DepthFunc f) {
    switch (f) {
        case DepthFunc::never:
            return "never";
        case DepthFunc::less:
            return "less";
        case DepthFunc::lequal:
            return "lequal";
        case DepthFunc::equal:
            return "equal";
        case DepthFunc::greater:
            return "greater";
        case DepthFunc::gequal:
            return "gequal";
        case DepthFunc::notequal:
            return "notequal";
        case DepthFunc::always:
            return "always";
    }
    return "?";
}

class DepthFunctions : public ::testing::TestWithParam<DepthFunc> {};

// A first layer with DepthFunc::always, then a second one in front of it, at exactly its depth,
// and behind it, with the function under test: all three decide every pixel the same way in
// both pipelines, ties included.
TEST_P(DepthFunctions, SecondLayerPassesWhereTheReferenceSays) {
    const DepthFunc func = GetParam();
    const int w = 67, h = 45;
    const Mesh base = tilted_quad(0.0f, 1);
    for (float shift : {-0.2f, 0.0f, 0.2f}) {
        const Mesh second = tilted_quad(shift, 7);
        auto scene = [&](auto& c) {
            SceneShader s;
            s.record = c.record();
            DrawState first;
            first.cull = CullMode::none;
            first.depth_func = DepthFunc::always;
            c.draw(s, base.vertices, base.indices, first);
            DrawState test = first;
            test.depth_func = func;
            s.paint = Paint::id;
            c.draw(s, second.vertices, second.indices, test);
        };
        expect_matches_reference(std::string(func_name(func)) + " shift " + std::to_string(shift),
                                 w, h, scene, some_configs());
    }
}

// Against the cleared depth instead of a drawn layer (0 lets greater-like functions pass). No
// layer of the soup lies exactly at a clear value, so no test here hinges on rounding.
TEST_P(DepthFunctions, AgainstTheClearValue) {
    const DepthFunc func = GetParam();
    const int w = 50, h = 33;
    const Mesh m = soup_2d(81, w, h, 60, true);
    for (float clear : {0.0f, 0.3f, 1.0f}) {
        auto scene = [&](auto& c) {
            c.targets().depth.clear(clear);
            SceneShader s;
            s.record = c.record();
            DrawState st;
            st.cull = CullMode::none;
            st.depth_func = func;
            c.draw(s, m.vertices, m.indices, st);
        };
        expect_matches_reference(std::string(func_name(func)) + " clear " + std::to_string(clear),
                                 w, h, scene, {{1, 16, 0}, {3, 32, 7}});
    }
}

INSTANTIATE_TEST_SUITE_P(All, DepthFunctions,
                         ::testing::Values(DepthFunc::never, DepthFunc::less, DepthFunc::lequal,
                                           DepthFunc::equal, DepthFunc::greater, DepthFunc::gequal,
                                           DepthFunc::notequal, DepthFunc::always),
                         [](const auto& info) { return std::string(func_name(info.param)); });

// Flat layers drawn with the masks under test, then a quad behind all of them with LESS: where
// the layers stored their depth the quad fails, elsewhere it shows.
TEST(WriteMasks, DepthAndColourWritesBehaveAsInTheReference) {
    const int w = 70, h = 41;
    const Mesh front = soup_2d(91, w, h, 40, true), back = flat_quad(0.98f, 9);
    for (bool depth_write : {true, false}) {
        for (bool color_write : {true, false}) {
            auto scene = [&](auto& c) {
                SceneShader s;
                s.record = c.record();
                DrawState st;
                st.cull = CullMode::none;
                st.depth_write = depth_write;
                st.color_write = color_write;
                c.draw(s, front.vertices, front.indices, st);
                s.paint = Paint::id;
                st.depth_write = true;
                st.color_write = true;
                c.draw(s, back.vertices, back.indices, st);
            };
            expect_matches_reference("depth_write " + std::to_string(depth_write) +
                                         " color_write " + std::to_string(color_write),
                                     w, h, scene, some_configs());
        }
    }
}

// Without a depth target there is no depth test at all (even DepthFunc::never shades), and
// without a colour target only depth is written.
TEST(WriteMasks, ColourOnlyAndDepthOnlyTargets) {
    const int w = 45, h = 70;
    const Mesh m = soup_2d(92, w, h, 60, true);
    for (TargetMode mode : {TargetMode::color_only, TargetMode::depth_only}) {
        for (DepthFunc func : {DepthFunc::less, DepthFunc::never, DepthFunc::greater}) {
            auto scene = [&](auto& c) {
                c.mode = mode;
                SceneShader s;
                s.record = c.record();
                DrawState st;
                st.cull = CullMode::none;
                st.depth_func = func;
                c.draw(s, m.vertices, m.indices, st);
            };
            expect_matches_reference(
                std::string(mode == TargetMode::color_only ? "colour-only" : "depth-only") + " " +
                    func_name(func),
                w, h, scene, some_configs());
        }
    }
}

TEST(Discard, DiscardedFragmentsWriteNothingAndAreCounted) {
    const int w = 96, h = 64;
    const Mesh always = soup_2d(93, w, h, 120), layers = soup_2d(94, w, h, 200, true, 500);
    auto scene = [&](auto& c) {
        SceneShader s;
        s.record = c.record();
        s.discard_pattern = true;
        DrawState st;
        st.cull = CullMode::none;
        st.depth_func = DepthFunc::always;
        // No depth writes here: the layers below would otherwise test against a continuously
        // varying depth, where ties between the two pipelines' roundings are legitimate.
        st.depth_write = false;
        c.draw(s, always.vertices, always.indices, st);
        // Discarded fragments store no depth, so later layers show through them.
        st.depth_func = DepthFunc::less;
        st.depth_write = true;
        c.draw(s, layers.vertices, layers.indices, st);
    };
    const Frame ref = render_reference(w, h, scene);
    ASSERT_GT(ref.stats.fragments_discarded, 1000u);
    ASSERT_GT(ref.stats.fragments_shaded, ref.stats.fragments_discarded);
    expect_matches_reference("discard", w, h, scene, some_configs());
}

TEST(Culling, BackFrontAndNone) {
    const int w = 80, h = 60;
    const Mesh m = soup_2d(95, w, h, 150);
    for (CullMode cull : {CullMode::back, CullMode::front, CullMode::none}) {
        auto scene = [&](auto& c) {
            SceneShader s;
            s.record = c.record();
            DrawState st;
            st.cull = cull;
            st.depth_func = DepthFunc::always;
            c.draw(s, m.vertices, m.indices, st);
        };
        const char* name = cull == CullMode::back    ? "back"
                           : cull == CullMode::front ? "front"
                                                     : "none";
        expect_matches_reference(std::string("cull ") + name, w, h, scene, some_configs());
    }
}

}  // namespace
}  // namespace tessera::test
