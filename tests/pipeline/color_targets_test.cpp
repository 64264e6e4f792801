// Multiple render targets and float targets (Framebuffer::colors, a shader's color_formats): one
// fragment shader writing RGBA8, R32F, RGBA16F and RGBA32F targets at once.
//  - against expectations computed here, pixel by pixel (the shader's values at the pixel
//    centres, stored by this file's own rounding: to 8 bits, to a half by double arithmetic),
//    blending by hand, clears and resolves;
//  - the fast pipeline against the reference, texel for texel, for every ISA and a spread of
//    thread, tile and batch counts: every blend state per target (independent blend), discards,
//    the stencil test, multisampled targets, the fragment queue's small faces;
//  - the checks of a draw's targets against its shader's outputs;
//  - a float target sampled by a later draw.
// The shader's float outputs depend only on a face's id and the pixel's position, which both
// pipelines give exactly, so the fast pipeline must match bit for bit (NaNs as NaNs).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/scenes.h"
#include "tessera/texture.h"

namespace tessera::test {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();

constexpr std::array<ColorFormat, 4> kEveryFormat = {ColorFormat::rgba8, ColorFormat::r32f,
                                                     ColorFormat::rgba16f, ColorFormat::rgba32f};

// What GBufferShader writes to its four targets for face `id` at pixel centre (x, y), in plain
// floats: the shader computes the same on lanes.
struct GBufferValues {
    vec4 target[4];
};

// a - floor(a): in [0, 1).
float fraction(float a) { return a - std::floor(a); }

GBufferValues gbuffer_values(float id, float x, float y) {
    GBufferValues v;
    // RGBA8: some channels above 1 and below 0, which its store clamps.
    v.target[0] = {fraction(id * 0.618034f), fraction(id * 0.377f), x * 0.03f - 0.2f,
                   0.25f + fraction(id * 0.1f)};
    // R32F: negative and large values, and infinities and NaN on some faces.
    const int i = int(id);
    float r = id * 1.5f - 40.0f + x * 0.25f;
    if (i % 13 == 5) r = kInf;
    if (i % 17 == 3) r = -kInf;
    if (i % 19 == 7) r = kNaN;
    v.target[1] = {r, 0.0f, 0.0f, 1.0f};
    // RGBA16F: overflow to infinity (x * 1000 from 65520 up), subnormal halves, rounding.
    v.target[2] = {x * 1000.0f, y * 1e-6f, id * 0.1f - 3.0f, -y};
    // RGBA32F: the position and id as they are, an alpha outside [0, 1] for blend factors.
    v.target[3] = {x, y, id, id * 0.01f - 1.0f};
    return v;
}

// Writes gbuffer_values, or `constant` to every target when it is set.
struct GBufferShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 6;
    static constexpr std::array<ColorFormat, 4> color_formats = kEveryFormat;

    bool discard_pattern = false;
    std::optional<vec4> constant;

    VertexOutput<6> vertex(const Vertex& v) const { return {v.position, v.attr}; }

    template <int N>
    void fragment(const FragmentInput<N, 6>& in, FragmentOutput<N, 4>& out) const {
        using F = Float<N>;
        using I = Int<N>;
        if (constant) {
            for (int t = 0; t < 4; ++t) out.target(t) = splat<F>(*constant);
            return;
        }
        const F id = floor(in[0] + F(0.5f)), x = in.position.x, y = in.position.y;
        const auto fract = [](F a) { return a - floor(a); };
        out.color = {fract(id * F(0.618034f)), fract(id * F(0.377f)), x * F(0.03f) - F(0.2f),
                     F(0.25f) + fract(id * F(0.1f))};
        const I i = truncate_to_int(id);
        const auto mod = [&](int m) {
            return i - truncate_to_int(id * F(1.0f / float(m)) + F(0.01f)) * I(m);
        };
        F r = id * F(1.5f) - F(40.0f) + x * F(0.25f);
        r = select(mod(13) == I(5), F(kInf), r);
        r = select(mod(17) == I(3), F(-kInf), r);
        r = select(mod(19) == I(7), F(kNaN), r);
        out.more_colors[0] = {r, F(0.0f), F(0.0f), F(1.0f)};
        out.more_colors[1] = {x * F(1000.0f), y * F(1e-6f), id * F(0.1f) - F(3.0f), -y};
        out.more_colors[2] = {x, y, id, id * F(0.01f) - F(1.0f)};
        if (discard_pattern) {
            const I px = truncate_to_int(x), py = truncate_to_int(y);
            out.discard(((px + py * I(2)) & I(3)) == I(0));
        }
    }
};

// One RGBA32F target: a texture's texel at the pixel (fetch: the sampled path through every filter
// is float_texture_test's), or without one 2x - y, y, x, 1.
struct FloatCopyShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 6;
    static constexpr std::array<ColorFormat, 1> color_formats = {ColorFormat::rgba32f};

    TextureView texture;

    VertexOutput<6> vertex(const Vertex& v) const { return {v.position, v.attr}; }

    template <int N>
    void fragment(const FragmentInput<N, 6>& in, FragmentOutput<N, 1>& out) const {
        using F = Float<N>;
        const F x = in.position.x, y = in.position.y;
        if (texture.empty()) {
            out.color = {F(2.0f) * x - y, y, x, F(1.0f)};
            return;
        }
        out.color = fetch(texture, 0, truncate_to_int(x), truncate_to_int(y));
    }
};

// ---------------------------------------------------------------------------------------------
// Stores computed here, independently of the library's.

uint8_t expected_unorm8(float c) {
    if (!(c > 0.0f)) return 0;
    if (c >= 1.0f) return 255;
    return uint8_t(std::lround(c * 255.0f));  // ties away from zero
}

Rgba8 expected_rgba8(const vec4& c) {
    return {expected_unorm8(c.x), expected_unorm8(c.y), expected_unorm8(c.z), expected_unorm8(c.w)};
}

// The half nearest to f (ties to even) as a float, by double arithmetic: halves are multiples
// of 2^(e - 10) for the binade [2^e, 2^(e+1)), e >= -14, and of 2^-24 below; from 65520 up
// (halfway to the next binade's first value, 65536, past the largest half 65504) infinity.
float expected_half(float f) {
    if (std::isnan(f)) return f;
    const double a = std::fabs(double(f));
    if (a >= 65520.0) return std::copysign(kInf, f);
    int e = a == 0.0 ? -14 : std::ilogb(a);
    if (e < -14) e = -14;
    const double step = std::ldexp(1.0, e - 10);
    const double rounded = std::nearbyint(a / step) * step;  // ties to even (the default mode)
    return float(std::copysign(rounded, double(f)));
}

// The texel a target of `format` holds after storing c, as it reads back.
vec4 expected_texel(ColorFormat format, const vec4& c) {
    switch (format) {
        case ColorFormat::rgba8:
            return to_vec4(expected_rgba8(c));
        case ColorFormat::r32f:
            return {c.x, 0.0f, 0.0f, 1.0f};
        case ColorFormat::rgba16f:
            return {expected_half(c.x), expected_half(c.y), expected_half(c.z), expected_half(c.w)};
        case ColorFormat::rgba32f:
            return c;
    }
    return c;
}

// Equal bits, or both NaN (a NaN's sign and payload may differ between scalar and vector code).
bool same_value(float a, float b) {
    return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b) ||
           (std::isnan(a) && std::isnan(b));
}

std::string show(const vec4& v) {
    char text[160];
    std::snprintf(text, sizeof text, "(%.9g, %.9g, %.9g, %.9g)", v.x, v.y, v.z, v.w);
    return text;
}

// ---------------------------------------------------------------------------------------------
// The four targets, and their comparison.

struct ColorTargets {
    ColorImage rgba8;
    FloatImage r32f, rgba16f, rgba32f;
    DepthImage depth;
    StencilImage stencil;

    ColorTargets(int w, int h, int samples = 1)
        : rgba8(ColorImage::create(w, h, samples).value()),
          r32f(FloatImage::create(w, h, ColorFormat::r32f, samples).value()),
          rgba16f(FloatImage::create(w, h, ColorFormat::rgba16f, samples).value()),
          rgba32f(FloatImage::create(w, h, ColorFormat::rgba32f, samples).value()),
          depth(DepthImage::create(w, h, samples).value()),
          stencil(StencilImage::create(w, h).value()) {
        rgba8.clear(Rgba8{30, 60, 90, 120});
        r32f.clear(vec4(0.5f, 0, 0, 0));
        rgba16f.clear(vec4(1.0f, -2.0f, 0.25f, 0.75f));
        rgba32f.clear(vec4(-3.0f, 4.0f, 0.0f, 0.5f));
    }
    int samples() const { return rgba8.samples(); }
    Framebuffer framebuffer(bool with_depth = true, bool with_stencil = false) {
        Framebuffer f;
        f.colors = {&rgba8, &r32f, &rgba16f, &rgba32f};
        f.depth = with_depth ? &depth : nullptr;
        f.stencil = with_stencil ? &stencil : nullptr;
        return f;
    }
    // Texel (x, y) of sample s of target t, as it reads back.
    vec4 read(int t, int x, int y, int s = 0) const {
        switch (t) {
            case 0:
                return to_vec4(rgba8.sample_row(s, y)[x]);
            case 1:
                return r32f.read(x, y, s);
            case 2:
                return rgba16f.read(x, y, s);
            default:
                return rgba32f.read(x, y, s);
        }
    }
};

::testing::AssertionResult same_targets(const ColorTargets& expected, const ColorTargets& actual) {
    const int w = expected.rgba8.width(), h = expected.rgba8.height();
    for (int t = 0; t < 4; ++t)
        for (int s = 0; s < expected.samples(); ++s)
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const vec4 e = expected.read(t, x, y, s), a = actual.read(t, x, y, s);
                    for (int c = 0; c < 4; ++c)
                        if (!same_value(e[c], a[c]))
                            return ::testing::AssertionFailure()
                                   << format_name(kEveryFormat[size_t(t)]) << " target, sample "
                                   << s << ", pixel (" << x << ", " << y << "): expected "
                                   << show(e) << ", got " << show(a);
                }
    return ::testing::AssertionSuccess();
}

// ---------------------------------------------------------------------------------------------
// Against expectations computed here.

// A quad over the whole target (two triangles of face id `id`).
Mesh full_quad(uint32_t id, float z = 0.0f) {
    Mesh m;
    const vec4 p[4] = {{-1, -1, z, 1}, {1, -1, z, 1}, {1, 1, z, 1}, {-1, 1, z, 1}};
    for (const vec4& q : p) m.vertices.push_back({q, {float(id), 0, 0, 0, 0, 0}});
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

template <class Draw>
void expect_every_texel_is_the_shaders(const char* pipeline, Draw&& draw) {
    const int w = 70, h = 9;  // x * 1000 passes 65520 at x = 65.52: the last columns overflow
    for (uint32_t id : {7u, 18u, 20u, 26u}) {  // (ordinary, 13k + 5, 17k + 3, 19k + 7)
        ColorTargets targets(w, h);
        const Mesh quad = full_quad(id);
        DrawState state;
        state.cull = CullMode::none;
        ASSERT_TRUE(draw(GBufferShader{}, quad, state, targets.framebuffer()).ok());
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const GBufferValues v = gbuffer_values(float(id), float(x) + 0.5f, float(y) + 0.5f);
                for (int t = 0; t < 4; ++t) {
                    const vec4 e = expected_texel(kEveryFormat[size_t(t)], v.target[t]);
                    const vec4 a = targets.read(t, x, y);
                    for (int c = 0; c < 4; ++c)
                        ASSERT_TRUE(same_value(e[c], a[c]))
                            << pipeline << ", face " << id << ", "
                            << format_name(kEveryFormat[size_t(t)]) << " target, pixel (" << x
                            << ", " << y << "): expected " << show(e) << ", got " << show(a);
                }
            }
    }
}

TEST(ColorTargets, EveryTargetHoldsTheShadersOutputStoredInItsFormat) {
    expect_every_texel_is_the_shaders(
        "reference", [](const auto& s, const Mesh& m, const DrawState& st, const Framebuffer& f) {
            return reference::draw(s, std::span<const SceneVertex>(m.vertices), Indices(m.indices),
                                   st, f);
        });
    for (const PipelineConfig& config : configs_for_every_isa()) {
        std::optional<Pipeline> p = make_pipeline(config);
        ASSERT_TRUE(p);
        expect_every_texel_is_the_shaders(
            describe(config).c_str(),
            [&](const auto& s, const Mesh& m, const DrawState& st, const Framebuffer& f) {
                return p->draw(s, std::span<const SceneVertex>(m.vertices), Indices(m.indices), st,
                               f);
            });
    }
}

// Float targets blend without clamping: additive layers sum past 1 and into infinity, source
// alpha above 1 and below 0 weighs as it is, and an R32F target's destination alpha reads 1.
TEST(ColorTargets, FloatTargetsBlendUnclamped) {
    const int w = 5, h = 3;
    struct Layer {
        vec4 colour;
        BlendState blend;
    };
    BlendState over_dst_alpha;  // S * Ad + D * (1 - As)
    over_dst_alpha.enabled = true;
    over_dst_alpha.src_color = over_dst_alpha.src_alpha = BlendFactor::dst_alpha;
    over_dst_alpha.dst_color = over_dst_alpha.dst_alpha = BlendFactor::one_minus_src_alpha;
    BlendState maximum;
    maximum.enabled = true;
    maximum.color_op = maximum.alpha_op = BlendOp::max;
    const Layer layers[] = {
        {{2.5f, -1.0f, 3e38f, 0.5f}, BlendState::additive()},
        {{2.5f, -1.0f, 3e38f, 0.5f}, BlendState::additive()},  // 3e38 * 2 overflows to inf
        {{1.0f, 8.0f, -4.0f, 3.0f}, over_dst_alpha},
        {{0.25f, 100.0f, -kInf, -2.0f}, maximum},
    };
    for (int pipeline = 0; pipeline < 2; ++pipeline) {
        ColorTargets targets(w, h);
        targets.rgba16f.clear(vec4(0.0f));
        targets.rgba32f.clear(vec4(0.0f));
        targets.r32f.clear(vec4(0.0f));
        targets.rgba8.clear(Rgba8{0, 0, 0, 0});
        std::optional<Pipeline> p = make_pipeline({2, 16, 0});
        ASSERT_TRUE(p);
        vec4 expected32 = {0, 0, 0, 0}, expected16 = {0, 0, 0, 0}, expected_r = {0, 0, 0, 1};
        for (const Layer& layer : layers) {
            GBufferShader shader;
            shader.constant = layer.colour;
            DrawState state;
            state.cull = CullMode::none;
            state.depth_func = DepthFunc::always;
            state.depth_write = false;
            state.blend = layer.blend;
            const Mesh quad = full_quad(1);
            const Framebuffer f = targets.framebuffer(false);
            const auto vertices = std::span<const SceneVertex>(quad.vertices);
            ASSERT_TRUE((pipeline == 0
                             ? reference::draw(shader, vertices, Indices(quad.indices), state, f)
                             : p->draw(shader, vertices, Indices(quad.indices), state, f))
                            .ok());
            // By hand: each layer's equation on each format's stored texel.
            const vec4 s = layer.colour;
            const auto blend = [&](vec4 d) {
                vec4 r;
                for (int c = 0; c < 4; ++c) {
                    if (layer.blend.color_op == BlendOp::max)
                        r[c] = s[c] < d[c] ? d[c] : s[c];
                    else if (layer.blend.src_color == BlendFactor::one)  // additive
                        r[c] = s[c] + d[c];
                    else  // over_dst_alpha
                        r[c] = s[c] * d.w + d[c] * (1.0f - s.w);
                }
                return r;
            };
            expected32 = blend(expected32);
            expected16 = expected_texel(ColorFormat::rgba16f, blend(expected16));
            expected_r = expected_texel(ColorFormat::r32f, blend(expected_r));
        }
        const char* name = pipeline == 0 ? "reference" : "fast";
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::pair<int, vec4> checks[] = {
                    {1, expected_r}, {2, expected16}, {3, expected32}};
                for (const auto& [t, e] : checks) {
                    const vec4 a = targets.read(t, x, y);
                    for (int c = 0; c < 4; ++c)
                        ASSERT_TRUE(same_value(e[c], a[c]))
                            << name << ", " << format_name(kEveryFormat[size_t(t)])
                            << " target: expected " << show(e) << ", got " << show(a);
                }
            }
    }
}

// With independent blending each target blends by its own state; without, all by `blend`.
TEST(ColorTargets, IndependentBlendGivesEachTargetItsOwnState) {
    const int w = 4, h = 4;
    for (bool independent : {false, true}) {
        ColorTargets targets(w, h);
        for (FloatImage* f : {&targets.r32f, &targets.rgba16f, &targets.rgba32f})
            f->clear(vec4(1.0f, 2.0f, 3.0f, 0.5f));
        GBufferShader shader;
        shader.constant = vec4(0.25f, 0.5f, 0.75f, 0.5f);
        DrawState state;
        state.cull = CullMode::none;
        state.blend = BlendState::additive();
        state.independent_blend = independent;
        state.other_blend[0] = BlendState{};         // R32F: written
        state.other_blend[1] = BlendState::alpha();  // RGBA16F: over
        state.other_blend[2].enabled = true;         // RGBA32F: S - D
        state.other_blend[2].dst_color = BlendFactor::one;
        state.other_blend[2].color_op = BlendOp::subtract;
        std::optional<Pipeline> p = make_pipeline({1, 16, 0});
        ASSERT_TRUE(p);
        const Mesh quad = full_quad(1);
        ASSERT_TRUE(p->draw(shader, std::span<const SceneVertex>(quad.vertices),
                            Indices(quad.indices), state, targets.framebuffer(false))
                        .ok());
        const vec4 r32 = independent ? vec4(0.25f, 0, 0, 1) : vec4(1.25f, 0, 0, 1);
        const vec4 r16 = independent ? vec4(0.625f, 1.25f, 1.875f, 0.5f)  // S/2 + D/2, A: As + Ad/2
                                     : vec4(1.25f, 2.5f, 3.75f, 1.0f);
        const vec4 r32x4 = independent ? vec4(-0.75f, -1.5f, -2.25f, 0.5f)  // alpha one/zero/add
                                       : vec4(1.25f, 2.5f, 3.75f, 1.0f);
        const std::pair<int, vec4> checks[] = {
            {1, r32}, {2, vec4(r16.x, r16.y, r16.z, 0.75f)}, {3, r32x4}};
        for (const auto& [t, e] : checks) {
            vec4 expect = e;
            if (t == 2 && !independent) expect = r16;
            const vec4 a = targets.read(t, 1, 2);
            for (int c = 0; c < 4; ++c)
                EXPECT_TRUE(same_value(expect[c], a[c]))
                    << (independent ? "independent" : "shared") << ", "
                    << format_name(kEveryFormat[size_t(t)]) << ": expected " << show(expect)
                    << ", got " << show(a);
        }
    }
}

// Clears fill float targets with the colour as they store it (no clamp; RGBA16F rounded).
TEST(ColorTargets, ClearsStoreTheColourInEachFormat) {
    ColorTargets targets(9, 5);
    std::optional<Pipeline> p = make_pipeline({2, 16, 0});
    ASSERT_TRUE(p);
    const vec4 colour(2.5f, -1.0f, 1e5f, 0.1f);
    ASSERT_TRUE(p->clear(targets.framebuffer(), colour, 0.25f).ok());
    for (int t = 0; t < 4; ++t) {
        const vec4 e = expected_texel(kEveryFormat[size_t(t)], colour);
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 9; ++x) {
                const vec4 a = targets.read(t, x, y);
                for (int c = 0; c < 4; ++c)
                    ASSERT_TRUE(same_value(e[c], a[c]))
                        << format_name(kEveryFormat[size_t(t)]) << ": expected " << show(e)
                        << ", got " << show(a);
            }
    }
    EXPECT_EQ(targets.depth.at(3, 3), 0.25f);
}

// A float image's resolve is each channel's ((s0 + s1) + (s2 + s3)) / 4 (halves widened, the mean
// rounded to a half).
TEST(ColorTargets, FloatImagesResolveToTheirSamplesMean) {
    for (ColorFormat format : {ColorFormat::r32f, ColorFormat::rgba16f, ColorFormat::rgba32f}) {
        FloatImage image = FloatImage::create(3, 2, format, 4).value();
        for (int s = 0; s < 4; ++s)
            for (int y = 0; y < 2; ++y)
                for (int x = 0; x < 3; ++x)
                    image.write(x, y, vec4(float(s) + 0.1f * float(x), -float(y * s), 1e4f, 0.3f),
                                s);
        FloatImage out;
        ASSERT_TRUE(resolve(image, out).ok());
        ASSERT_EQ(out.samples(), 1);
        ASSERT_EQ(out.format(), format);
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x) {
                vec4 sum(0.0f);
                vec4 s[4];
                for (int k = 0; k < 4; ++k) s[k] = image.read(x, y, k);
                for (int c = 0; c < 4; ++c)
                    sum[c] = ((s[0][c] + s[1][c]) + (s[2][c] + s[3][c])) / 4;
                const vec4 e = expected_texel(format, sum), a = out.read(x, y);
                for (int c = 0; c < 4; ++c)
                    EXPECT_TRUE(same_value(e[c], a[c]))
                        << format_name(format) << " (" << x << ", " << y << "): expected "
                        << show(e) << ", got " << show(a);
            }
    }
}

// A draw's targets must be its shader's outputs: all of them in the declared formats, or none.
TEST(ColorTargets, TargetsThatAreNotTheShadersOutputsAreRefused) {
    ColorTargets targets(8, 8);
    ColorTargets small(4, 8);
    ColorTargets multisampled(8, 8, 4);
    const Mesh quad = full_quad(1);
    struct Case {
        const char* what;
        Framebuffer framebuffer;
        ErrorCode code;
        const char* message;
    };
    std::vector<Case> cases;
    {
        Framebuffer f = targets.framebuffer();
        f.colors[2] = nullptr;
        cases.push_back({"a declared target missing", f, ErrorCode::invalid_argument,
                         "colour target 2 is missing"});
    }
    {
        Framebuffer f = targets.framebuffer();
        f.colors[1] = &targets.rgba32f;
        f.colors[3] = &targets.r32f;
        cases.push_back({"formats swapped", f, ErrorCode::mismatch,
                         "colour target 1 is RGBA32F but the shader writes R32F"});
    }
    {
        Framebuffer f = targets.framebuffer();
        f.colors[3] = &targets.rgba16f;
        cases.push_back({"one image twice", f, ErrorCode::invalid_argument,
                         "colour targets 2 and 3 are the same image"});
    }
    {
        Framebuffer f = targets.framebuffer();
        f.color = &targets.rgba8;
        cases.push_back(
            {"target 0 twice", f, ErrorCode::invalid_argument, "colour target 0 is given twice"});
    }
    {
        Framebuffer f = targets.framebuffer();
        f.colors[1] = &small.r32f;
        cases.push_back({"a target of another size", f, ErrorCode::mismatch, "4x8"});
    }
    {
        Framebuffer f = targets.framebuffer(false);
        f.colors[2] = &multisampled.rgba16f;
        cases.push_back({"a target of other samples", f, ErrorCode::mismatch, "samples"});
    }
    for (const Case& c : cases) {
        std::optional<Pipeline> p = make_pipeline({1, 16, 0});
        ASSERT_TRUE(p);
        const auto vertices = std::span<const SceneVertex>(quad.vertices);
        DrawState state;
        for (const Status& s :
             {reference::draw(GBufferShader{}, vertices, Indices(quad.indices), state,
                              c.framebuffer)
                  .status(),
              p->draw(GBufferShader{}, vertices, Indices(quad.indices), state, c.framebuffer)
                  .status(),
              p->submit(GBufferShader{}, vertices, Indices(quad.indices), state, c.framebuffer)}) {
            EXPECT_EQ(s.code(), c.code) << c.what << ": " << s.message();
            EXPECT_NE(s.message().find(c.message), std::string::npos)
                << c.what << ": " << s.message();
        }
    }
    // A shader of one RGBA8 output given a second target, and a float shader an RGBA8 one.
    std::optional<Pipeline> p = make_pipeline({1, 16, 0});
    ASSERT_TRUE(p);
    Framebuffer extra;
    extra.color = &targets.rgba8;
    extra.colors[1] = &targets.r32f;
    const Status s = p->draw(SceneShader{}, std::span<const SceneVertex>(quad.vertices),
                             Indices(quad.indices), DrawState{}, extra)
                         .status();
    EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
    EXPECT_NE(s.message().find("the shader writes 1 colour target"), std::string::npos)
        << s.message();
    Framebuffer rgba8;
    rgba8.color = &targets.rgba8;
    const Status f = p->draw(FloatCopyShader{}, std::span<const SceneVertex>(quad.vertices),
                             Indices(quad.indices), DrawState{}, rgba8)
                         .status();
    EXPECT_EQ(f.code(), ErrorCode::mismatch);
    EXPECT_NE(f.message().find("is RGBA8 but the shader writes RGBA32F"), std::string::npos)
        << f.message();
    // A depth pass of the four-target shader: no colour target at all is fine.
    Framebuffer depth_only;
    depth_only.depth = &targets.depth;
    EXPECT_TRUE(p->draw(GBufferShader{}, std::span<const SceneVertex>(quad.vertices),
                        Indices(quad.indices), DrawState{}, depth_only)
                    .ok());
    EXPECT_EQ(targets.depth.at(2, 2), 0.5f);  // z = 0 in clip space
}

// ---------------------------------------------------------------------------------------------
// The fast pipeline against the reference.

struct NamedStates {
    std::string name;
    std::array<BlendState, 4> blend;
};

// Per target: every factor and op somewhere, constants outside [0, 1], disabled targets beside
// blending ones.
std::vector<NamedStates> target_blend_states() {
    std::vector<NamedStates> out;
    out.push_back(
        {"alpha everywhere",
         {BlendState::alpha(), BlendState::alpha(), BlendState::alpha(), BlendState::alpha()}});
    out.push_back({"additive, off, premultiplied, additive",
                   {BlendState::additive(), BlendState{}, BlendState::premultiplied_alpha(),
                    BlendState::additive()}});
    constexpr int F = int(std::size(kBlendFactors)), O = int(std::size(kBlendOps));
    for (int k = 0; k < 4; ++k) {
        NamedStates n{"factors " + std::to_string(k), {}};
        for (int t = 0; t < 4; ++t) {
            const int f = (k * 4 + t) % F;
            BlendState& b = n.blend[size_t(t)];
            b.enabled = true;
            b.src_color = kBlendFactors[f];
            b.dst_color = kBlendFactors[(f + 5 + t) % F];
            b.color_op = kBlendOps[(f + t) % O];
            b.src_alpha = kBlendFactors[(f + 9) % F];
            b.dst_alpha = kBlendFactors[(f + 2 + k) % F];
            b.alpha_op = kBlendOps[(f + 2) % O];
            b.constant = vec4(0.3f, 1.7f, -0.2f, 0.45f + float(t));
        }
        out.push_back(n);
    }
    return out;
}

struct Scene {
    Mesh background, layers, unsorted;
};

Scene scene_for(int w, int h, uint32_t seed) {
    return {soup_2d(seed, w, h, 40, true), soup_2d(seed + 1, w, h, 150, true, 1000),
            soup_2d(seed + 2, w, h, 80, false, 2000)};
}

// The scene's three draws: opaque, blended depth-tested layers, blended unsorted faces.
template <class Draw>
void draw_scene(const Scene& scene, const NamedStates& blend, const GBufferShader& shader,
                ColorTargets& targets, bool stencil, Draw&& draw) {
    DrawState opaque;
    opaque.cull = CullMode::none;
    if (stencil) {
        opaque.stencil.enabled = true;
        opaque.stencil.front = {
            CompareFunc::always, 0, 0xff, 0xff, StencilOp::keep, StencilOp::keep,
            StencilOp::increment};
        opaque.stencil.back = opaque.stencil.front;
    }
    const Framebuffer f = targets.framebuffer(true, stencil);
    draw(shader, scene.background, opaque, f);
    DrawState st = opaque;
    st.depth_write = false;
    st.blend = blend.blend[0];
    st.independent_blend = true;
    for (int t = 0; t < 3; ++t) st.other_blend[size_t(t)] = blend.blend[size_t(t) + 1];
    if (stencil) {
        st.stencil.front = {CompareFunc::lequal, 1, 0xff, 0xff, StencilOp::keep, StencilOp::invert,
                            StencilOp::increment};
        st.stencil.back = st.stencil.front;
    }
    draw(shader, scene.layers, st, f);
    st.depth_func = DepthFunc::always;
    draw(shader, scene.unsorted, st, f);
}

void expect_fast_matches_reference(const std::string& what, int w, int h, int samples,
                                   const GBufferShader& shader, bool stencil,
                                   const std::vector<PipelineConfig>& configs) {
    const Scene scene = scene_for(w, h, 401);
    for (const NamedStates& blend : target_blend_states()) {
        ColorTargets expected(w, h, samples);
        draw_scene(scene, blend, shader, expected, stencil,
                   [](const auto& s, const Mesh& m, const DrawState& st, const Framebuffer& f) {
                       ASSERT_TRUE(reference::draw(s, std::span<const SceneVertex>(m.vertices),
                                                   Indices(m.indices), st, f)
                                       .ok());
                   });
        for (const PipelineConfig& config : configs) {
            std::optional<Pipeline> p = make_pipeline(config);
            ASSERT_TRUE(p);
            ColorTargets actual(w, h, samples);
            draw_scene(
                scene, blend, shader, actual, stencil,
                [&](const auto& s, const Mesh& m, const DrawState& st, const Framebuffer& f) {
                    ASSERT_TRUE(p->draw(s, std::span<const SceneVertex>(m.vertices),
                                        Indices(m.indices), st, f)
                                    .ok());
                });
            ASSERT_TRUE(same_targets(expected, actual))
                << what << ", " << blend.name << ", " << describe(config) << " isa "
                << int(config.max_isa);
        }
    }
}

std::vector<PipelineConfig> every_isa_and_some() {
    std::vector<PipelineConfig> configs = configs_for_every_isa();
    for (const PipelineConfig& c : some_configs()) configs.push_back(c);
    return configs;
}

TEST(ColorTargets, FastMatchesReferenceForEveryBlendPerTarget) {
    expect_fast_matches_reference("one sample", 83, 57, 1, GBufferShader{}, false,
                                  every_isa_and_some());
}

TEST(ColorTargets, FastMatchesReferenceWithDiscardsAndStencil) {
    GBufferShader shader;
    shader.discard_pattern = true;
    expect_fast_matches_reference("discards", 61, 45, 1, shader, false, configs_for_every_isa());
    expect_fast_matches_reference("stencil", 61, 45, 1, GBufferShader{}, true,
                                  configs_for_every_isa());
}

TEST(ColorTargets, FastMatchesReferenceOnMultisampledTargets) {
    expect_fast_matches_reference("4 samples", 53, 41, 4, GBufferShader{}, false,
                                  configs_for_every_isa());
}

// ---------------------------------------------------------------------------------------------
// A float target sampled by a later draw (render to texture).

TEST(ColorTargets, FloatTargetsAreSampledByLaterDraws) {
    const int w = 37, h = 23;
    const Mesh quad = full_quad(1);
    const auto vertices = std::span<const SceneVertex>(quad.vertices);
    DrawState state;
    state.cull = CullMode::none;
    for (ColorFormat format : {ColorFormat::r32f, ColorFormat::rgba16f, ColorFormat::rgba32f}) {
        std::optional<Pipeline> p = make_pipeline({2, 16, 0});
        ASSERT_TRUE(p);
        // Pass 1: the four-target shader into a float target of `format` among the others.
        ColorTargets first(w, h);
        Framebuffer f = first.framebuffer(false);
        FloatImage written = FloatImage::create(w, h, format).value();
        const int slot = format == ColorFormat::r32f ? 1 : format == ColorFormat::rgba16f ? 2 : 3;
        f.colors[size_t(slot)] = &written;
        const GBufferShader gbuffer;  // (a submitted draw's shader lives until finish())
        ASSERT_TRUE(p->submit(gbuffer, vertices, Indices(quad.indices), state, f).ok());
        // Pass 2, recorded behind it: each pixel reads its texel into RGBA32F.
        FloatImage copy = FloatImage::create(w, h, ColorFormat::rgba32f).value();
        FloatCopyShader shader;
        shader.texture = written.as_texture();
        Framebuffer g;
        g.colors[0] = &copy;
        ASSERT_TRUE(p->submit(shader, vertices, Indices(quad.indices), state, g).ok());
        ASSERT_TRUE(p->finish().ok());
        // A texture made from it holds the same bytes in the same format.
        const Texture texture = Texture::from_image(written, true).value();
        const TextureView view = texture.view();
        EXPECT_EQ(view.format, written.as_texture().format);
        EXPECT_EQ(texture.level_count(), 6);  // 37x23 .. 1x1
        EXPECT_EQ(std::memcmp(view.levels[0].texels, written.data(), written.size_bytes()), 0);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const vec4 e = written.read(x, y), a = copy.read(x, y);
                const vec4 drawn = expected_texel(
                    format,
                    gbuffer_values(1.0f, float(x) + 0.5f, float(y) + 0.5f).target[size_t(slot)]);
                for (int c = 0; c < 4; ++c) {
                    ASSERT_TRUE(same_value(drawn[c], e[c]))
                        << format_name(format) << " drawn (" << x << ", " << y << ")";
                    ASSERT_TRUE(same_value(e[c], a[c]))
                        << format_name(format) << " sampled (" << x << ", " << y << "): expected "
                        << show(e) << ", got " << show(a);
                }
            }
    }
}

// One float output (no RGBA8 target at all) through both pipelines, on small and large faces.
TEST(ColorTargets, ASingleFloatTargetMatchesTheReference) {
    const int w = 47, h = 31;
    const Mesh soup = soup_2d(411, w, h, 200, true);
    DrawState state;
    state.cull = CullMode::none;
    FloatImage expected = FloatImage::create(w, h, ColorFormat::rgba32f).value();
    Framebuffer f;
    f.colors[0] = &expected;
    ASSERT_TRUE(reference::draw(FloatCopyShader{}, std::span<const SceneVertex>(soup.vertices),
                                Indices(soup.indices), state, f)
                    .ok());
    for (const PipelineConfig& config : every_isa_and_some()) {
        std::optional<Pipeline> p = make_pipeline(config);
        ASSERT_TRUE(p);
        FloatImage actual = FloatImage::create(w, h, ColorFormat::rgba32f).value();
        Framebuffer g;
        g.colors[0] = &actual;
        ASSERT_TRUE(p->draw(FloatCopyShader{}, std::span<const SceneVertex>(soup.vertices),
                            Indices(soup.indices), state, g)
                        .ok());
        ASSERT_EQ(std::memcmp(expected.data(), actual.data(), expected.size_bytes()), 0)
            << describe(config);
    }
    // Covered pixels hold 2x - y, y, x, 1 at their centres.
    int covered = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const vec4 v = expected.read(x, y);
            if (v.w == 0.0f) continue;
            ++covered;
            const float cx = float(x) + 0.5f, cy = float(y) + 0.5f;
            EXPECT_EQ(v.x, 2.0f * cx - cy);
            EXPECT_EQ(v.y, cy);
            EXPECT_EQ(v.z, cx);
        }
    EXPECT_GT(covered, w * h / 2);
}

}  // namespace
}  // namespace tessera::test
