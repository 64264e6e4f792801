// MSAA 4x (image.h's multisampled targets). The expectations are computed here, independently of
// how either pipeline rasterizes samples:
//   - a triangle covers sample s of pixel p exactly when it covers the centre of p with the
//     triangle moved by minus the sample's offset from the centre (the fixed-point rule is the
//     same at every point, and the scenes' corners lie on the 1/256-pixel grid, so the moved
//     scene is exact). So each sample plane of a flat-coloured, flat-depth scene must equal the
//     one-sample picture of the moved scene, in both pipelines;
//   - a pixel is shaded once per triangle that covers one of its samples;
//   - lines and points cover every sample of the pixels they cover;
//   - resolve() is the rounded mean of the samples.
// Then the fast pipeline must match the reference, sample for sample, on smooth shading with
// depth tests, blending, discards, sample masks, lines and points, on every ISA.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

constexpr int kW = 128, kH = 64;  // powers of two: window positions on the 1/256 grid are exact
constexpr int kGrid = 256;        // fixed-point units a pixel (kSamplePositions' unit)
constexpr int kCentre = 128;      // a pixel's centre in them

struct Multisampled {
    ColorImage color;
    DepthImage depth;
    explicit Multisampled(int samples = kMultisampleCount) {
        color = std::move(ColorImage::create(kW, kH, samples).value());
        depth = std::move(DepthImage::create(kW, kH, samples).value());
    }
    Framebuffer framebuffer() { return {&color, &depth}; }
};

// The scene's corners snapped to the 1/256-pixel grid, then moved by (dx, dy) in 1/256 pixel.
Mesh snapped(const Mesh& m, int dx = 0, int dy = 0) {
    Mesh out = m;
    for (SceneVertex& v : out.vertices) {
        const double X = std::round((double(v.position.x) + 1.0) * 0.5 * kW * kGrid);
        const double Y = std::round((1.0 - double(v.position.y)) * 0.5 * kH * kGrid);
        v.position.x = float(2.0 * (X + dx) / (kW * kGrid) - 1.0);
        v.position.y = float(1.0 - 2.0 * (Y + dy) / (kH * kGrid));
    }
    return out;
}

int sample_dx(int s) { return kSamplePositions[s].x - kCentre; }
int sample_dy(int s) { return kSamplePositions[s].y - kCentre; }

template <class Backend>
Result<DrawStats> draw_to(Backend& backend, const SceneShader& shader, const Mesh& mesh,
                          const DrawState& state, const Framebuffer& target) {
    return backend.draw(shader, std::span<const SceneVertex>(mesh.vertices),
                        Indices(std::span<const uint32_t>(mesh.indices)), state, target);
}

struct Backends {
    ReferenceBackend reference;
    std::vector<std::pair<std::string, Pipeline>> fast;
    Backends() {
        std::vector<PipelineConfig> configs = configs_for_every_isa();
        for (const PipelineConfig& c : some_configs()) configs.push_back(c);
        for (const PipelineConfig& c : configs) {
            std::optional<Pipeline> p = make_pipeline(c);
            if (p)
                fast.emplace_back(describe(c) + " isa " + std::to_string(int(c.max_isa)),
                                  std::move(*p));
        }
    }
};

// Calls f(name, draw) for the reference and each fast configuration, draw(shader, mesh, state,
// target) drawing with it.
template <class F>
void for_each_pipeline(Backends& b, F&& f) {
    f(std::string("reference"),
      [&](const SceneShader& s, const Mesh& m, const DrawState& st, const Framebuffer& t) {
          return draw_to(b.reference, s, m, st, t);
      });
    for (auto& [name, pipeline] : b.fast) {
        FastBackend fast{&pipeline};
        f(name, [&](const SceneShader& s, const Mesh& m, const DrawState& st,
                    const Framebuffer& t) { return draw_to(fast, s, m, st, t); });
    }
}

TEST(Multisample, EachSamplePlaneIsTheOneSamplePictureOfTheMovedScene) {
    Backends backends;
    for (const bool depth_test : {false, true}) {
        const Mesh scene = snapped(soup_2d(depth_test ? 903 : 901, kW, kH, 140, true));
        DrawState state = last_face_wins();
        if (depth_test) state.depth_func = DepthFunc::less;
        SceneShader shader;
        shader.paint = Paint::id;
        // The oracle: per sample, the one-sample reference picture of the moved scene, and which
        // triangles cover that sample of each pixel.
        std::vector<Targets> expected;
        std::vector<PixelRecord> covering;
        for (int s = 0; s < kMultisampleCount; ++s) {
            expected.emplace_back(kW, kH);
            covering.emplace_back(kW, kH, true);
            SceneShader recording = shader;
            recording.record = &covering.back();
            DrawState plain = last_face_wins();  // every covering triangle recorded
            Targets scratch(kW, kH);
            ASSERT_TRUE(draw_to(backends.reference, recording,
                                snapped(scene, -sample_dx(s), -sample_dy(s)), plain,
                                {&scratch.color, &scratch.depth})
                            .ok());
            ASSERT_TRUE(draw_to(backends.reference, shader,
                                snapped(scene, -sample_dx(s), -sample_dy(s)), state,
                                {&expected[s].color, &expected[s].depth})
                            .ok());
        }
        for_each_pipeline(backends, [&](const std::string& name, auto&& draw) {
            Multisampled target;
            target.color.clear(Rgba8{0, 0, 0, 0});
            PixelRecord shaded(kW, kH, true);
            SceneShader recording = shader;
            recording.record = &shaded;
            Result<DrawStats> r = draw(recording, scene, state, target.framebuffer());
            ASSERT_TRUE(r.ok()) << name << ": " << r.status().message();
            uint64_t wrong = 0, covered_samples = 0;
            for (int y = 0; y < kH; ++y) {
                for (int x = 0; x < kW; ++x) {
                    std::set<uint32_t> covering_ids;
                    for (int s = 0; s < kMultisampleCount; ++s) {
                        const Rgba8 want = expected[s].color.at(x, y);
                        const Rgba8 got = target.color.sample_row(s, y)[x];
                        const float want_z = expected[s].depth.at(x, y);
                        const float got_z = target.depth.sample_row(s, y)[x];
                        covered_samples += want.a != 0;
                        if ((want != got || want_z != got_z) && wrong++ < 3)
                            ADD_FAILURE() << name << (depth_test ? ", depth tested" : "")
                                          << ": sample " << s << " of pixel (" << x << ", " << y
                                          << ") is " << rgba(got) << " depth " << got_z
                                          << ", expected " << rgba(want) << " depth " << want_z;
                        const auto& ids = covering[s].ids[covering[s].index(x, y)];
                        covering_ids.insert(ids.begin(), ids.end());
                    }
                    // Shaded once per triangle with a covered sample here (no depth test: every
                    // one is shaded; with it, a shaded one has a sample that passed).
                    const auto& ids = shaded.ids[shaded.index(x, y)];
                    const std::set<uint32_t> shaded_ids(ids.begin(), ids.end());
                    if (ids.size() != shaded_ids.size() && wrong++ < 3)
                        ADD_FAILURE()
                            << name << ": pixel (" << x << ", " << y << ") shaded a triangle twice";
                    if (!depth_test && shaded_ids != covering_ids && wrong++ < 3)
                        ADD_FAILURE() << name << ": pixel (" << x << ", " << y << ") shaded "
                                      << shaded_ids.size() << " triangles, " << covering_ids.size()
                                      << " cover a sample";
                    if (depth_test &&
                        !std::includes(covering_ids.begin(), covering_ids.end(), shaded_ids.begin(),
                                       shaded_ids.end()) &&
                        wrong++ < 3)
                        ADD_FAILURE() << name << ": pixel (" << x << ", " << y
                                      << ") shaded a triangle that covers none of its samples";
                }
            }
            EXPECT_EQ(wrong, 0u) << name;
            EXPECT_GT(covered_samples, uint64_t(kW * kH));  // the scene covers something
            EXPECT_EQ(shaded.outside, 0u) << name;
        });
    }
}

// The fast pipeline against the reference on what the exact test above leaves out: smooth
// varyings at the pixel centre, depth at the samples, blending per sample, discards, sample
// masks, lines and points.
TEST(Multisample, FastMatchesTheReferenceSampleForSample) {
    Backends backends;
    const Mesh background = soup_2d(911, kW, kH, 25, true);
    const Mesh faces = soup_2d(912, kW, kH, 200, true, 1000);
    Mesh lines = soup_2d(913, kW, kH, 40, true, 3000);
    struct Case {
        std::string name;
        DrawState state;
        Paint paint;
        bool discard;
    };
    std::vector<Case> cases;
    {
        DrawState s;
        s.cull = CullMode::none;
        cases.push_back({"depth less, lit", s, Paint::lit, false});
        s.depth_func = DepthFunc::greater;
        s.depth_write = false;
        cases.push_back({"depth greater, no writes, gradient", s, Paint::gradient, false});
        s = DrawState{};
        s.cull = CullMode::none;
        s.blend = BlendState::additive();
        s.blend.src_color = BlendFactor::constant_color;
        s.blend.constant = vec4(0.3f, 0.5f, 0.7f, 0.5f);
        cases.push_back({"blended, discards", s, Paint::lit, true});
        s = DrawState{};
        s.cull = CullMode::none;
        s.sample_mask = 0b0101;
        cases.push_back({"sample mask 0101", s, Paint::gradient, false});
        s.sample_mask = 0b1000;
        s.depth_func = DepthFunc::always;
        cases.push_back({"sample mask 1000, always", s, Paint::derivatives, true});
        s = DrawState{};
        s.cull = CullMode::none;
        s.color_write = false;
        cases.push_back({"depth only", s, Paint::gradient, false});
        s = DrawState{};
        s.primitive = Primitive::lines;
        cases.push_back({"lines", s, Paint::gradient, false});
        s.primitive = Primitive::points;
        s.point_size = 3.0f;
        cases.push_back({"points", s, Paint::gradient, false});
    }
    for (const Case& c : cases) {
        std::optional<Multisampled> expected;
        DrawStats expected_stats;
        for_each_pipeline(backends, [&](const std::string& name, auto&& draw) {
            Multisampled target;
            target.color.clear(Rgba8{0, 0, 0, 0});
            SceneShader shader;
            DrawState first;
            first.cull = CullMode::none;
            ASSERT_TRUE(draw(shader, background, first, target.framebuffer()).ok());
            shader.paint = c.paint;
            shader.discard_pattern = c.discard;
            const Mesh& mesh = is_line(c.state.primitive) || c.state.primitive == Primitive::points
                                   ? lines
                                   : faces;
            Result<DrawStats> r = draw(shader, mesh, c.state, target.framebuffer());
            ASSERT_TRUE(r.ok()) << name << ": " << r.status().message();
            if (!expected) {
                expected.emplace(std::move(target));
                expected_stats = r.value();
                EXPECT_GT(expected_stats.fragments_shaded, 100u) << c.name;
                return;
            }
            uint64_t wrong = 0;
            for (int s = 0; s < kMultisampleCount; ++s) {
                for (int y = 0; y < kH; ++y) {
                    for (int x = 0; x < kW; ++x) {
                        const Rgba8 a = expected->color.sample_row(s, y)[x];
                        const Rgba8 b = target.color.sample_row(s, y)[x];
                        const int dc = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g),
                                                 std::abs(a.b - b.b), std::abs(a.a - b.a)});
                        const float za = expected->depth.sample_row(s, y)[x];
                        const float zb = target.depth.sample_row(s, y)[x];
                        if ((dc > 1 || (a.a == 0) != (b.a == 0) || std::fabs(za - zb) > 1e-6f) &&
                            wrong++ < 3)
                            ADD_FAILURE() << c.name << ", " << name << ": sample " << s << " of ("
                                          << x << ", " << y << ") is " << rgba(b) << " depth " << zb
                                          << ", reference " << rgba(a) << " depth " << za;
                    }
                }
            }
            EXPECT_EQ(wrong, 0u) << c.name << ", " << name;
            EXPECT_EQ(r.value().fragments_shaded, expected_stats.fragments_shaded)
                << c.name << ", " << name;
            EXPECT_EQ(r.value().fragments_discarded, expected_stats.fragments_discarded)
                << c.name << ", " << name;
        });
    }
}

TEST(Multisample, LinesAndPointsCoverEverySampleOfTheirPixels) {
    Backends backends;
    const Mesh lines = snapped(soup_2d(921, kW, kH, 60, true));
    for (const Primitive primitive : {Primitive::lines, Primitive::points}) {
        DrawState state = last_face_wins();
        state.primitive = primitive;
        state.point_size = 2.5f;
        SceneShader shader;
        shader.paint = Paint::id;
        Targets one(kW, kH);
        ASSERT_TRUE(
            draw_to(backends.reference, shader, lines, state, {&one.color, &one.depth}).ok());
        for_each_pipeline(backends, [&](const std::string& name, auto&& draw) {
            Multisampled target;
            ASSERT_TRUE(draw(shader, lines, state, target.framebuffer()).ok());
            uint64_t wrong = 0;
            for (int s = 0; s < kMultisampleCount; ++s)
                for (int y = 0; y < kH; ++y)
                    for (int x = 0; x < kW; ++x)
                        if (target.color.sample_row(s, y)[x] != one.color.at(x, y) && wrong++ < 3)
                            ADD_FAILURE()
                                << name << ": sample " << s << " of (" << x << ", " << y << ") is "
                                << rgba(target.color.sample_row(s, y)[x])
                                << ", the one-sample picture " << rgba(one.color.at(x, y));
            EXPECT_EQ(wrong, 0u) << name;
        });
    }
}

// A triangle over the whole target with the sample mask 0110: samples 1 and 2 are drawn, 0 and
// 3 keep the clear colour, in every pipeline; a mask of 0 draws nothing and shades nothing.
TEST(Multisample, TheSampleMaskLeavesItsClearedSamplesAlone) {
    Backends backends;
    Mesh cover;
    std::mt19937 rng(5);
    cover.add_triangle({-1, 1, 0.5f, 1}, {3, 1, 0.5f, 1}, {-1, -3, 0.5f, 1}, 7, rng);
    for (const uint32_t mask : {0b0110u, 0u, 0xfffffff9u}) {
        for_each_pipeline(backends, [&](const std::string& name, auto&& draw) {
            Multisampled target;
            target.color.clear(Rgba8{1, 2, 3, 4});
            DrawState state;
            state.cull = CullMode::none;
            state.sample_mask = mask;
            SceneShader shader;
            shader.paint = Paint::id;
            Result<DrawStats> r = draw(shader, cover, state, target.framebuffer());
            ASSERT_TRUE(r.ok()) << name;
            EXPECT_EQ(r.value().fragments_shaded, (mask & 0xf) ? uint64_t(kW * kH) : 0u) << name;
            for (int s = 0; s < kMultisampleCount; ++s) {
                const bool on = (mask >> s) & 1u;
                const Rgba8 want = on ? id_colour(7) : Rgba8{1, 2, 3, 4};
                const float want_z = on ? 0.75f : 1.0f;
                uint64_t wrong = 0;
                for (int y = 0; y < kH; ++y)
                    for (int x = 0; x < kW; ++x)
                        wrong += target.color.sample_row(s, y)[x] != want ||
                                 target.depth.sample_row(s, y)[x] != want_z;
                EXPECT_EQ(wrong, 0u) << name << ", mask " << mask << ", sample " << s;
            }
        });
    }
}

TEST(Multisample, ResolveIsTheRoundedMeanOfTheSamples) {
    ColorImage image = std::move(ColorImage::create(3, 2, kMultisampleCount).value());
    for (int s = 0; s < kMultisampleCount; ++s)
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x)
                image.sample_row(s, y)[x] = {uint8_t(s * 60 + x), uint8_t(255 * (s & 1)),
                                             uint8_t(s == 3 ? 1 : 0), uint8_t(y * 100 + s)};
    ColorImage out;
    ASSERT_TRUE(resolve(image, out).ok());
    ASSERT_EQ(out.samples(), 1);
    ASSERT_EQ(out.width(), 3);
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 3; ++x) {
            // red (0 + 60 + 120 + 180 + 4x) / 4 = 90 + x; green 510 / 4 = 127.5 -> 128;
            // blue 1 / 4 -> 0; alpha (400y + 6 + 2) / 4
            const Rgba8 want{uint8_t(90 + x), 128, 0, uint8_t((400 * y + 6 + 2) / 4)};
            EXPECT_EQ(out.at(x, y), want) << x << ", " << y;
        }
    }
    // A one-sample image is copied; errors for an empty image and for the image itself.
    ColorImage copy;
    ASSERT_TRUE(resolve(out, copy).ok());
    EXPECT_TRUE(std::equal(copy.pixels().begin(), copy.pixels().end(), out.pixels().begin()));
    EXPECT_EQ(resolve(ColorImage{}, copy).code(), ErrorCode::invalid_argument);
    EXPECT_EQ(resolve(out, out).code(), ErrorCode::invalid_argument);
}

// Pipeline::resolve runs after the recorded draws and gives resolve()'s picture.
TEST(Multisample, ThePipelinesResolveWaitsForItsDrawsAndMatchesResolve) {
    for (const PipelineConfig& config : {PipelineConfig{1, 16, 0}, PipelineConfig{2, 32, 7}}) {
        std::optional<Pipeline> p = make_pipeline(config);
        ASSERT_TRUE(p);
        const Mesh faces = soup_2d(931, kW, kH, 150, true);
        Multisampled target;
        SceneShader shader;
        shader.paint = Paint::lit;
        DrawState state;
        state.cull = CullMode::none;
        ASSERT_TRUE(p->submit(shader, std::span<const SceneVertex>(faces.vertices),
                              Indices(std::span<const uint32_t>(faces.indices)), state,
                              target.framebuffer())
                        .ok());
        p->flush();
        ColorImage by_pipeline, by_function;
        ASSERT_TRUE(p->resolve(target.color, by_pipeline).ok());
        // The draw is done, its stats kept for finish().
        const Result<std::vector<DrawStats>> stats = p->finish();
        ASSERT_TRUE(stats.ok());
        ASSERT_EQ(stats->size(), 1u);
        EXPECT_GT(stats->front().fragments_shaded, 0u);
        ASSERT_TRUE(resolve(target.color, by_function).ok());
        ASSERT_EQ(by_pipeline.width(), kW);
        EXPECT_TRUE(std::equal(by_pipeline.pixels().begin(), by_pipeline.pixels().end(),
                               by_function.pixels().begin()));
        int drawn = 0;
        for (const Rgba8& c : by_function.pixels()) drawn += c.a != 0;
        EXPECT_GT(drawn, kW * kH / 4);
        EXPECT_EQ(p->resolve(target.color, target.color).code(), ErrorCode::invalid_argument);
    }
}

TEST(Multisample, ClearFillsEverySample) {
    std::optional<Pipeline> p = make_pipeline({2, 16, 0});
    ASSERT_TRUE(p);
    Multisampled target;
    ASSERT_TRUE(p->clear(target.framebuffer(), vec4(1.0f, 0.0f, 0.2f, 1.0f), 0.25f).ok());
    const Rgba8 want = to_rgba8(vec4(1.0f, 0.0f, 0.2f, 1.0f));
    for (const Rgba8& c : target.color.pixels()) ASSERT_EQ(c, want);
    for (const float z : target.depth.depths()) ASSERT_EQ(z, 0.25f);
    EXPECT_EQ(target.color.pixels().size(), size_t(kW * kH * kMultisampleCount));
}

TEST(Multisample, BadSampleCountsAndMixedTargetsAreRefused) {
    for (const int samples : {0, 2, 3, 8, -1}) {
        EXPECT_EQ(ColorImage::create(4, 4, samples).status().code(), ErrorCode::invalid_argument)
            << samples;
        EXPECT_EQ(DepthImage::create(4, 4, samples).status().code(), ErrorCode::invalid_argument)
            << samples;
    }
    ColorImage four = std::move(ColorImage::create(8, 8, 4).value());
    DepthImage one = std::move(DepthImage::create(8, 8).value());
    DepthImage four_depth = std::move(DepthImage::create(8, 8, 4).value());
    StencilImage stencil = std::move(StencilImage::create(8, 8).value());
    Mesh cover;
    std::mt19937 rng(5);
    cover.add_triangle({-1, 1, 0.5f, 1}, {3, 1, 0.5f, 1}, {-1, -3, 0.5f, 1}, 7, rng);
    std::optional<Pipeline> p = make_pipeline({});
    ASSERT_TRUE(p);
    ReferenceBackend reference;
    FastBackend fast{&*p};
    const SceneShader shader;
    const struct {
        Framebuffer target;
        ErrorCode code;
        const char* words;
    } cases[] = {{{&four, &one}, ErrorCode::mismatch, "samples"},
                 {{&four, &four_depth, &stencil}, ErrorCode::invalid_argument, "stencil"},
                 {{nullptr, &four_depth, &stencil}, ErrorCode::invalid_argument, "stencil"}};
    for (const auto& c : cases) {
        for (Result<DrawStats> r : {draw_to(reference, shader, cover, DrawState{}, c.target),
                                    draw_to(fast, shader, cover, DrawState{}, c.target)}) {
            EXPECT_EQ(r.status().code(), c.code);
            EXPECT_NE(r.status().message().find(c.words), std::string::npos)
                << r.status().message();
        }
        EXPECT_EQ(p->clear(c.target, vec4(0.0f)).code(), c.code);
    }
}

}  // namespace
}  // namespace tessera::test
