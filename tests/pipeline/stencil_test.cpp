// The stencil test (DrawState::stencil). Expectations are computed here from OpenGL's rules
// (glStencilFunc's comparison of masked values, glStencilOp's table, the write mask), written
// independently of the pipelines' own tables; both pipelines are checked against them, and the
// fast one against the reference on random scenes with depth tests, discards and both facings.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

constexpr int kW = 40, kH = 24;

// Two triangles covering the whole target, counter-clockwise in the picture (front faces),
// ids 2 and 3, at depth `z_ndc`.
Mesh screen_quad(float z_ndc = 0.0f) {
    Mesh m;
    std::mt19937 rng(1);
    m.add_triangle({-1, -1, z_ndc, 1}, {1, -1, z_ndc, 1}, {1, 1, z_ndc, 1}, 2, rng);
    m.add_triangle({-1, -1, z_ndc, 1}, {1, 1, z_ndc, 1}, {-1, 1, z_ndc, 1}, 3, rng);
    return m;
}

uint8_t pattern(int x, int y) { return uint8_t(x * 7 + y * 13); }

void fill_pattern(StencilImage& s) {
    for (int y = 0; y < s.height(); ++y)
        for (int x = 0; x < s.width(); ++x) s.at(x, y) = pattern(x, y);
}

// OpenGL's comparison, as the set of orderings of a against b that pass.
bool gl_compare(CompareFunc f, int a, int b) {
    struct Orderings {
        bool less, equal, greater;
    };
    static constexpr Orderings kTable[] = {
        {false, false, false},  // never
        {true, false, false},   // less
        {true, true, false},    // lequal
        {false, true, false},   // equal
        {false, false, true},   // greater
        {false, true, true},    // gequal
        {true, false, true},    // notequal
        {true, true, true},     // always
    };
    const Orderings& o = kTable[int(f)];
    return a < b ? o.less : a == b ? o.equal : o.greater;
}

// glStencilOp's result, computed in int.
int gl_op(StencilOp op, int reference, int s) {
    const int results[] = {s,
                           0,
                           reference,
                           std::min(s + 1, 255),
                           (s + 1) % 256,
                           std::max(s - 1, 0),
                           (s + 255) % 256,
                           255 - s};
    return results[int(op)];
}

constexpr CompareFunc kFuncs[] = {CompareFunc::never,    CompareFunc::less,    CompareFunc::lequal,
                                  CompareFunc::equal,    CompareFunc::greater, CompareFunc::gequal,
                                  CompareFunc::notequal, CompareFunc::always};
constexpr StencilOp kOps[] = {StencilOp::keep,           StencilOp::zero,
                              StencilOp::replace,        StencilOp::increment,
                              StencilOp::increment_wrap, StencilOp::decrement,
                              StencilOp::decrement_wrap, StencilOp::invert};

DrawState stencil_state(const StencilFace& face) {
    DrawState st;
    st.cull = CullMode::none;
    st.depth_func = DepthFunc::always;
    st.stencil.enabled = true;
    st.stencil.front = st.stencil.back = face;
    return st;
}

TEST(Stencil, EveryFunctionPassesWhereOpenGLsComparisonDoes) {
    const Mesh quad = screen_quad();
    for (const CompareFunc func : kFuncs) {
        for (const uint8_t reference : {uint8_t(0), uint8_t(100), uint8_t(200)}) {
            for (const uint8_t read_mask : {uint8_t(0xff), uint8_t(0xf0), uint8_t(0)}) {
                StencilFace face;
                face.func = func;
                face.reference = reference;
                face.read_mask = read_mask;
                auto scene = [&](auto& c) {
                    fill_pattern(c.targets().stencil);
                    SceneShader s;
                    c.draw(s, quad.vertices, quad.indices, stencil_state(face));
                };
                const std::string what = "func " + std::to_string(int(func)) + " reference " +
                                         std::to_string(reference) + " read mask " +
                                         std::to_string(read_mask);
                const Frame f = render_reference(kW, kH, scene);
                ASSERT_TRUE(f.status.ok()) << f.status.message();
                for (int y = 0; y < kH; ++y)
                    for (int x = 0; x < kW; ++x) {
                        const bool expected =
                            gl_compare(func, reference & read_mask, pattern(x, y) & read_mask);
                        ASSERT_EQ(f.targets.color.at(x, y).a != 0, expected)
                            << what << " at (" << x << ", " << y << ")";
                        ASSERT_EQ(f.targets.stencil.at(x, y), pattern(x, y)) << what;
                    }
                expect_matches_reference(what, kW, kH, scene, some_configs());
            }
        }
    }
}

// Each op in each of the three places (stencil test failed, depth test failed, both passed),
// through a write mask.
TEST(Stencil, EveryOpStoresOpenGLsResultThroughTheWriteMask) {
    enum class Slot { stencil_fail, depth_fail, pass };
    const Mesh quad = screen_quad(0.5f);
    for (const Slot slot : {Slot::stencil_fail, Slot::depth_fail, Slot::pass}) {
        for (const StencilOp op : kOps) {
            for (const uint8_t write_mask : {uint8_t(0xff), uint8_t(0x3c)}) {
                StencilFace face;
                face.reference = 0x5a;
                face.write_mask = write_mask;
                face.func = slot == Slot::stencil_fail ? CompareFunc::never : CompareFunc::always;
                (slot == Slot::stencil_fail ? face.stencil_fail
                 : slot == Slot::depth_fail ? face.depth_fail
                                            : face.pass) = op;
                DrawState st = stencil_state(face);
                st.depth_func = DepthFunc::less;  // the depth is cleared to 0.25 or 1
                auto scene = [&](auto& c) {
                    fill_pattern(c.targets().stencil);
                    c.targets().depth.clear(slot == Slot::depth_fail ? 0.25f : 1.0f);
                    SceneShader s;
                    c.draw(s, quad.vertices, quad.indices, st);
                };
                const std::string what = "slot " + std::to_string(int(slot)) + " op " +
                                         std::to_string(int(op)) + " write mask " +
                                         std::to_string(write_mask);
                const Frame f = render_reference(kW, kH, scene);
                ASSERT_TRUE(f.status.ok()) << f.status.message();
                for (int y = 0; y < kH; ++y)
                    for (int x = 0; x < kW; ++x) {
                        const int s = pattern(x, y);
                        const int expected =
                            (s & ~write_mask & 255) | (gl_op(op, 0x5a, s) & write_mask);
                        ASSERT_EQ(int(f.targets.stencil.at(x, y)), expected)
                            << what << " at (" << x << ", " << y << ")";
                        ASSERT_EQ(f.targets.color.at(x, y).a != 0, slot == Slot::pass) << what;
                    }
                expect_matches_reference(what, kW, kH, scene, some_configs());
            }
        }
    }
}

// Twice the area of a triangle of clip-space corners (w = 1), positive when counter-clockwise
// with y up: counter-clockwise in the picture, a front face.
float signed_area(const Mesh& m, size_t t) {
    const vec4 a = m.vertices[m.indices[3 * t]].position;
    const vec4 b = m.vertices[m.indices[3 * t + 1]].position;
    const vec4 c = m.vertices[m.indices[3 * t + 2]].position;
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

TEST(Stencil, FrontAndBackFacesUseTheirOwnState) {
    // Flat layers, one id per triangle, drawn with the last face winning: each pixel's stored
    // value is that of the facing of the last triangle covering it.
    const Mesh soup = soup_2d(5, kW, kH, 60, true);
    DrawState st = stencil_state({});
    st.stencil.front.pass = st.stencil.back.pass = StencilOp::replace;
    st.stencil.front.reference = 11;
    st.stencil.back.reference = 22;
    st.stencil.back.write_mask = 0x0f;  // 22 & 0x0f = 6 over 0
    auto scene = [&](auto& c) {
        SceneShader s;
        s.paint = Paint::id;
        c.draw(s, soup.vertices, soup.indices, st);
    };
    const Frame f = render_reference(kW, kH, scene);
    ASSERT_TRUE(f.status.ok()) << f.status.message();
    int fronts = 0, backs = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const Rgba8 c = f.targets.color.at(x, y);
            if (c.a == 0) {
                EXPECT_EQ(f.targets.stencil.at(x, y), 0);
                continue;
            }
            const uint32_t id = c.r | uint32_t(c.g) << 8;
            const bool front = signed_area(soup, id - 1) > 0;
            (front ? fronts : backs)++;
            ASSERT_EQ(int(f.targets.stencil.at(x, y)), front ? 11 : 6)
                << "(" << x << ", " << y << ") id " << id;
        }
    EXPECT_GT(fronts, 50);
    EXPECT_GT(backs, 50);
    expect_matches_reference("facings", kW, kH, scene, configs_for_every_isa());
}

// A fragment its shader discards changes nothing, even one that failed a test: the shader runs
// on it because its op would write.
TEST(Stencil, ADiscardedFragmentKeepsItsStencil) {
    const Mesh quad = screen_quad(0.5f);
    for (const bool stencil_fails : {true, false}) {
        StencilFace face;
        face.func = stencil_fails ? CompareFunc::never : CompareFunc::always;
        face.stencil_fail = StencilOp::increment;
        face.depth_fail = StencilOp::invert;
        DrawState st = stencil_state(face);
        st.depth_func = DepthFunc::less;
        auto scene = [&](auto& c) {
            fill_pattern(c.targets().stencil);
            c.targets().depth.clear(0.0f);  // every depth test fails
            SceneShader s;
            s.discard_pattern = true;  // (x + 3y) % 4 == 0
            s.record = c.record();
            c.draw(s, quad.vertices, quad.indices, st);
        };
        const Frame f = render_reference(kW, kH, scene);
        ASSERT_TRUE(f.status.ok()) << f.status.message();
        EXPECT_EQ(f.stats.fragments_shaded, uint64_t(kW * kH));
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) {
                const int s = pattern(x, y);
                const bool discarded = (x + 3 * y) % 4 == 0;
                const int changed = stencil_fails ? std::min(s + 1, 255) : 255 - s;
                ASSERT_EQ(int(f.targets.stencil.at(x, y)), discarded ? s : changed)
                    << "(" << x << ", " << y << ")";
                ASSERT_EQ(f.targets.color.at(x, y).a, 0);
            }
        expect_matches_reference(stencil_fails ? "discard, stencil fails" : "discard, depth fails",
                                 kW, kH, scene, some_configs());
    }
}

// Shadow-volume style counting: random faces of both facings increment and decrement where
// they pass the depth test of a random scene drawn first, then a pass colours where the count
// is not zero. With discards, and faces of every size (small ones are queued without stencil).
TEST(Stencil, CountingPassesMatchTheReference) {
    constexpr int w = 160, h = 96;
    const Mesh scene_faces = soup_2d(11, w, h, 80, true, 1);
    const Mesh volumes = soup_2d(12, w, h, 400, false, 1000);
    const Mesh quad = screen_quad(-0.999f);
    for (const bool discards : {false, true}) {
        auto scene = [&](auto& c) {
            SceneShader s;
            s.discard_pattern = discards;
            s.record = c.record();
            DrawState plain;
            plain.cull = CullMode::none;
            c.draw(s, scene_faces.vertices, scene_faces.indices, plain);
            DrawState count = plain;
            count.depth_write = false;
            count.color_write = false;
            count.stencil.enabled = true;
            count.stencil.front.pass = StencilOp::increment_wrap;
            count.stencil.back.pass = StencilOp::decrement_wrap;
            count.stencil.front.depth_fail = StencilOp::increment;
            count.stencil.back.depth_fail = StencilOp::decrement;
            c.draw(s, volumes.vertices, volumes.indices, count);
            DrawState shade = plain;
            shade.depth_func = DepthFunc::always;
            shade.stencil.enabled = true;
            shade.stencil.front.func = shade.stencil.back.func = CompareFunc::notequal;
            shade.stencil.front.read_mask = shade.stencil.back.read_mask = 0x7f;
            shade.blend = BlendState::alpha();
            c.draw(s, quad.vertices, quad.indices, shade);
        };
        expect_matches_reference(discards ? "counting, discards" : "counting", w, h, scene,
                                 configs_for_every_isa());
    }
}

TEST(Stencil, ClearsAndStencilOnlyTargets) {
    StencilImage stencil = std::move(StencilImage::create(kW, kH).value());
    Result<Pipeline> p = Pipeline::create({2, 16, 0});
    ASSERT_TRUE(p.ok());
    ASSERT_TRUE(p->clear({nullptr, nullptr, &stencil}, vec4(0), 1.0f, 7).ok());
    for (const uint8_t v : stencil.values()) ASSERT_EQ(v, 7);

    // A target of the stencil image alone: the shape of the quad is written by both pipelines.
    const Mesh soup = soup_2d(3, kW, kH, 20);
    StencilFace face;
    face.pass = StencilOp::increment;
    const DrawState st = stencil_state(face);
    StencilImage by_reference = std::move(StencilImage::create(kW, kH).value());
    const SceneShader s;
    const std::span<const SceneVertex> v(soup.vertices);
    ASSERT_TRUE(
        reference::draw(s, v, Indices(soup.indices), st, {nullptr, nullptr, &by_reference}).ok());
    ASSERT_TRUE(p->clear({nullptr, nullptr, &stencil}, vec4(0), 1.0f, 0).ok());
    ASSERT_TRUE(p->draw(s, v, Indices(soup.indices), st, {nullptr, nullptr, &stencil}).ok());
    int written = 0;
    for (size_t i = 0; i < stencil.values().size(); ++i) {
        ASSERT_EQ(stencil.values()[i], by_reference.values()[i]) << i;
        written += stencil.values()[i] > 1;
    }
    EXPECT_GT(written, 10);

    // Sizes must agree.
    Targets t(kW, kH);
    StencilImage small = std::move(StencilImage::create(kW, kH - 1).value());
    const Result<DrawStats> r =
        p->draw(s, v, Indices(soup.indices), st, {&t.color, &t.depth, &small});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::mismatch);
    EXPECT_NE(r.status().message().find("stencil"), std::string::npos) << r.status().message();
}

// Enabled without a stencil image, every fragment passes and nothing is stored (OpenGL's rule):
// the picture of the same draw without stencil.
TEST(Stencil, WithoutAStencilImageEveryFragmentPasses) {
    const Mesh soup = soup_2d(4, kW, kH, 40);
    StencilFace face;
    face.func = CompareFunc::never;
    for (const bool enabled : {false, true}) {
        DrawState st = stencil_state(face);
        st.stencil.enabled = enabled;
        st.depth_func = DepthFunc::less;
        Targets t(kW, kH);
        const SceneShader s;
        ASSERT_TRUE(reference::draw(s, std::span<const SceneVertex>(soup.vertices),
                                    Indices(soup.indices), st, {&t.color, &t.depth})
                        .ok());
        Targets u(kW, kH);
        Result<Pipeline> p = Pipeline::create({2, 16, 0});
        ASSERT_TRUE(p.ok());
        ASSERT_TRUE(p->draw(s, std::span<const SceneVertex>(soup.vertices), Indices(soup.indices),
                            st, {&u.color, &u.depth})
                        .ok());
        EXPECT_TRUE(images_match(t, u, kPromised));
        int drawn = 0;
        for (const Rgba8& c : t.color.pixels()) drawn += c.a != 0;
        EXPECT_GT(drawn, 100);
    }
}

TEST(Stencil, ValuesOutsideTheEnumerationsAreRefused) {
    DrawState st;
    st.stencil.enabled = true;
    st.stencil.front.func = CompareFunc(9);
    expect_refused(st, "stencil.front.func");
    st = {};
    st.stencil.back.pass = StencilOp(8);
    expect_refused(st, "stencil.back.pass");
    st = {};
    st.stencil.front.depth_fail = StencilOp(-1);
    expect_refused(st, "stencil.front.depth_fail");
}

}  // namespace
}  // namespace tessera::test
