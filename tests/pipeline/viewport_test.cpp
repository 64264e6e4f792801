// The viewport and depth range (DrawState::viewport). The expectations are computed here: a
// viewport at (x, y) of size w x h draws exactly what a w x h target draws, moved by (x, y)
// and cut by the target (edge functions and barycentrics do not change under a whole-pixel
// move); the depth range maps each stored depth d to n + (f - n) * d; a reversed range with
// the reversed test shows the same faces. The fast pipeline must match the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

// Faces of a w x h target's clip space: the same buffers draw into a viewport of that size.
struct ViewportScene {
    Mesh background, faces;
    ViewportScene(int w, int h)
        : background(soup_2d(501, w, h, 20, true)), faces(soup_2d(502, w, h, 150, false, 1000)) {}

    template <class Canvas>
    void draw(Canvas& c, const Viewport& viewport, const Scissor& scissor = {},
              Paint paint = Paint::lit, DepthFunc depth = DepthFunc::less) const {
        SceneShader s;
        s.record = c.record();
        s.paint = paint;
        DrawState st;
        st.cull = CullMode::none;
        st.viewport = viewport;
        st.scissor = scissor;
        st.depth_func = depth;
        c.draw(s, background.vertices, background.indices, st);
        c.draw(s, faces.vertices, faces.indices, st);
    }
};

TEST(Viewport, DrawsWhatATargetOfItsSizeDrawsMovedIntoPlace) {
    const int W = 120, H = 90;
    struct Case {
        Viewport viewport;
        const char* name;
    };
    const Case cases[] = {{{17, 11, 64, 48}, "inside"},
                          {{-23, 40, 70, 80}, "across the left and bottom"},
                          {{60, -30, 100, 50}, "across the top and right"},
                          {{-50, -40, 300, 200}, "larger than the target"},
                          {{0, 0, W, H}, "the target"}};
    for (const Case& c : cases) {
        const Viewport& vp = c.viewport;
        const ViewportScene scene(vp.width, vp.height);
        const Frame small =
            render_reference(vp.width, vp.height, [&](auto& canvas) { scene.draw(canvas, {}); });
        const Frame placed = render_reference(W, H, [&](auto& canvas) { scene.draw(canvas, vp); });
        ASSERT_TRUE(placed.status.ok()) << placed.status.message();
        uint64_t wrong = 0;
        for (int y = 0; y < H; ++y) {
            for (int x = 0; x < W; ++x) {
                const int sx = x - vp.x, sy = y - vp.y;
                const bool in = sx >= 0 && sy >= 0 && sx < vp.width && sy < vp.height;
                const Rgba8 expected_colour = in ? small.targets.color.at(sx, sy) : Rgba8{};
                const float expected_depth = in ? small.targets.depth.at(sx, sy) : 1.0f;
                if (placed.targets.color.at(x, y) != expected_colour ||
                    placed.targets.depth.at(x, y) != expected_depth) {
                    if (wrong++ == 0)
                        ADD_FAILURE() << c.name << ": pixel (" << x << ", " << y << ") is "
                                      << rgba(placed.targets.color.at(x, y)) << ", expected "
                                      << rgba(expected_colour);
                }
            }
        }
        EXPECT_EQ(wrong, 0u) << c.name;

        std::vector<PipelineConfig> configs = configs_for_every_isa();
        for (const PipelineConfig& config : some_configs()) configs.push_back(config);
        expect_matches_reference(
            std::string("viewport ") + c.name, W, H, [&](auto& canvas) { scene.draw(canvas, vp); },
            configs);
        // With a scissor as well: the drawn pixels are those of both rectangles.
        expect_matches_reference(
            std::string("viewport and scissor ") + c.name, W, H,
            [&](auto& canvas) {
                scene.draw(canvas, vp, Scissor{true, 30, 20, 50, 100});
            },
            some_configs());
    }
}

TEST(Viewport, TheDepthRangeMapsEveryStoredDepth) {
    const int w = 80, h = 60;
    const ViewportScene scene(w, h);
    for (const auto& [n, f] : {std::pair{0.25f, 0.75f}, std::pair{0.0f, 0.5f},
                               std::pair{1.0f, 0.0f}, std::pair{0.6f, 0.6f}}) {
        // A reversed range, drawn with `always` (the targets are cleared to depth 1), stores
        // 1 - d under the same faces; a range of one depth stores that depth, and then the first
        // face drawn at a pixel stays (less). Paint::id: colours that do not depend on depth.
        const DepthFunc test = n > f ? DepthFunc::always : DepthFunc::less;
        const Frame plain =
            render_reference(w, h, [&](auto& c) { scene.draw(c, {}, {}, Paint::id, test); });
        const Viewport vp{0, 0, 0, 0, n, f};
        auto ranged_scene = [&](auto& c) { scene.draw(c, vp, {}, Paint::id, test); };
        const Frame ranged = render_reference(w, h, ranged_scene);
        ASSERT_TRUE(ranged.status.ok()) << ranged.status.message();
        uint64_t wrong = 0;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const float d = plain.targets.depth.at(x, y);
                const bool written = plain.targets.color.at(x, y).a != 0;
                const double expected = written ? n + (double(f) - n) * d : 1.0;
                const bool same_face =
                    n == f || ranged.targets.color.at(x, y) == plain.targets.color.at(x, y);
                if (!(std::fabs(ranged.targets.depth.at(x, y) - expected) <= 1e-6) || !same_face)
                    if (wrong++ == 0)
                        ADD_FAILURE() << "range " << n << " .. " << f << " at (" << x << ", " << y
                                      << "): depth " << ranged.targets.depth.at(x, y)
                                      << ", expected " << expected;
            }
        }
        EXPECT_EQ(wrong, 0u);
        expect_matches_reference("depth range " + std::to_string(n) + " .. " + std::to_string(f), w,
                                 h, ranged_scene, some_configs());
    }
}

TEST(Viewport, OutOfRangeValuesAreRefused) {
    const Viewport bad[] = {{0, 0, 10, 0},
                            {0, 0, -4, 4},
                            {0, 0, 8193, 4},
                            {-8193, 0, 10, 10},
                            {8000, 0, 500, 10},
                            {0, 0, 0, 0, NAN, 1.0f},
                            {0, 0, 4, 4, 0.0f, INFINITY}};
    for (const Viewport& vp : bad) {
        DrawState st;
        st.viewport = vp;
        expect_refused(st, "viewport");
    }
}

}  // namespace
}  // namespace tessera::test
