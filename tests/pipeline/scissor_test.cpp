// The scissor rectangle (DrawState::scissor). The expectation is computed here: the same scene
// drawn without a scissor, kept inside the rectangle and the untouched background outside it.
// The reference pipeline must match it exactly, and the fast pipeline must match the reference
// on every ISA, with rectangles inside the target, across its borders, beyond it, of one pixel
// and empty, over faces from below a pixel to whole tiles.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

struct NamedRect {
    std::string name;
    Scissor scissor;
};

std::vector<NamedRect> rects(int w, int h) {
    return {{"inside", {true, 13, 9, 37, 21}},
            {"one pixel", {true, 20, 17, 1, 1}},
            {"block aligned", {true, 8, 16, 32, 24}},
            {"across the top left", {true, -40, -7, 61, 30}},
            {"across the bottom right", {true, w - 19, h - 11, 500, 400}},
            {"whole target and more", {true, -5, -5, w + 10, h + 10}},
            {"beyond the target", {true, w + 3, 2, 10, 10}},
            {"empty", {true, 10, 10, 0, 25}},
            {"disabled", {false, 10, 10, 0, 0}}};
}

bool inside(const Scissor& s, int x, int y) {
    return !s.enabled || (x >= s.x && y >= s.y && int64_t(x) < int64_t(s.x) + s.width &&
                          int64_t(y) < int64_t(s.y) + s.height);
}

TEST(Scissor, DrawsTheUnscissoredPictureInsideTheRectangleOnly) {
    const int w = 91, h = 67;
    const Mesh background = soup_2d(401, w, h, 30, true);
    const Mesh faces = soup_2d(402, w, h, 160, false, 1000);
    for (const NamedRect& r : rects(w, h)) {
        auto scene = [&](auto& c, const Scissor& scissor) {
            SceneShader s;
            s.record = c.record();
            DrawState st = last_face_wins();
            c.draw(s, background.vertices, background.indices, st);
            st.scissor = scissor;
            st.depth_func = DepthFunc::lequal;
            s.paint = Paint::lit;
            c.draw(s, faces.vertices, faces.indices, st);
        };
        const Frame unscissored = render_reference(w, h, [&](auto& c) { scene(c, Scissor{}); });
        const Frame first_only = render_reference(w, h, [&](auto& c) {
            scene(c, Scissor{true, 0, 0, 0, 0});  // the background alone
        });
        const Frame scissored = render_reference(w, h, [&](auto& c) { scene(c, r.scissor); });
        ASSERT_TRUE(scissored.status.ok()) << scissored.status.message();
        uint64_t wrong = 0, inside_count = 0;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const bool in = inside(r.scissor, x, y);
                inside_count += in;
                const Frame& expected = in ? unscissored : first_only;
                if (scissored.targets.color.at(x, y) != expected.targets.color.at(x, y) ||
                    scissored.targets.depth.at(x, y) != expected.targets.depth.at(x, y)) {
                    if (wrong++ == 0)
                        ADD_FAILURE() << r.name << ": pixel (" << x << ", " << y << ") "
                                      << (in ? "inside" : "outside") << " the rectangle is "
                                      << rgba(scissored.targets.color.at(x, y)) << ", expected "
                                      << rgba(expected.targets.color.at(x, y));
                }
            }
        }
        EXPECT_EQ(wrong, 0u) << r.name;
        // Fragments are shaded inside the rectangle only.
        uint64_t shaded_inside = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if (inside(r.scissor, x, y))
                    shaded_inside += unscissored.record.count[unscissored.record.index(x, y)] -
                                     first_only.record.count[first_only.record.index(x, y)];
        EXPECT_EQ(scissored.per_draw.at(1).fragments_shaded, shaded_inside) << r.name;
        if (r.name == "disabled") {
            EXPECT_EQ(inside_count, uint64_t(w) * uint64_t(h));
        }

        std::vector<PipelineConfig> configs = configs_for_every_isa();
        for (const PipelineConfig& c : some_configs()) configs.push_back(c);
        expect_matches_reference(
            "scissor " + r.name, w, h, [&](auto& c) { scene(c, r.scissor); }, configs);
    }
}

// Large faces (whole tiles accepted by the binner) and a scissor that cuts tiles and blocks.
TEST(Scissor, CutsWholeTilesAndBlocks) {
    const int w = 300, h = 170;
    Mesh big;
    std::mt19937 rng(5);
    // Each covers the whole target, the second in front of the first.
    big.add_triangle({-5, -5, 0.5f, 1}, {15, -5, 0.5f, 1}, {-5, 15, 0.5f, 1}, 1, rng);
    big.add_triangle({-5, -5, 0.25f, 1}, {-5, 15, 0.25f, 1}, {15, -5, 0.25f, 1}, 2, rng);
    for (const Scissor& scissor : {Scissor{true, 37, 21, 190, 101}, Scissor{true, 64, 64, 128, 64},
                                   Scissor{true, 63, 1, 3, 168}}) {
        auto scene = [&](auto& c) {
            SceneShader s;
            s.record = c.record();
            DrawState st;
            st.cull = CullMode::none;
            st.scissor = scissor;
            c.draw(s, big.vertices, big.indices, st);
        };
        const Frame f = render_reference(w, h, scene);
        EXPECT_EQ(f.per_draw.at(0).fragments_shaded, 2u * uint64_t(scissor.width) * scissor.height);
        expect_matches_reference("big faces", w, h, scene, some_configs());
    }
}

TEST(Scissor, ANegativeSizeIsRefused) {
    for (const Scissor& bad : {Scissor{true, 0, 0, -1, 4}, Scissor{false, 0, 0, 4, -3}}) {
        DrawState st;
        st.scissor = bad;
        expect_refused(st, "scissor");
    }
}

}  // namespace
}  // namespace tessera::test
