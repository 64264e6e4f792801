// tessera-gl-targets: multiple and float colour targets against llvmpipe. The same draws (a
// full-target quad, then blended rectangles whose edges lie between pixel centres, so that both
// rasterizers cover the same pixels) go to four targets at once, RGBA8, R32F, RGBA16F and
// RGBA32F, once through OpenGL 3.3 core (EGL without a window: Mesa's llvmpipe) and once through
// Tessera's fast pipeline; every texel of every target is then compared. The shaders' values
// depend only on the pixel centre and a flat per-rectangle id, as exact in GL as here.
//
// Usage: tessera-gl-targets [--size WxH]. Prints, per target, how many texels are identical,
// how many within the tolerance and the largest difference. The tolerances: 1 in 255 for RGBA8
// (llvmpipe blends 8-bit targets in fixed point); 4 float ulps for R32F and RGBA32F (it may fuse
// a multiply and an add); 2 half ulps for RGBA16F, whose rounding to a half OpenGL leaves to the
// implementation: llvmpipe's blended stores round toward zero (65504 where Tessera's nearest
// even gives infinity), Tessera's to nearest even, and a blend reads back the other's rounding.
// Exit status: 0 every texel within tolerance, 1 a difference beyond it, 2 usage or no GL
// context.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <GL/gl.h>
#include <GL/glext.h>

#include "gl_context.h"
#include "tessera/math/half.h"
#include "tessera/pipeline.h"

namespace {

using namespace tessera;

// A rectangle of the scene, in pixels (edges at whole pixels: between pixel centres), its id, its
// blending (0 none, 1 additive, 2 straight alpha, 3 max) and its depth.
struct Rectangle {
    float x0, y0, x1, y1;
    float id;
    int blend;
};

const Rectangle kScene[] = {
    {0, 0, 1e4f, 1e4f, 1, 0},  // the whole target (clipped)
    {3, 2, 40, 30, 2, 1},     {20, 10, 61, 50, 3, 1}, {8, 20, 50, 44, 4, 2},
    {30, 5, 70, 25, 5, 3},    {10, 35, 33, 60, 6, 2}, {0, 0, 17, 13, 7, 1},
};

// The values every target gets, in GLSL and in C++ alike: functions of the pixel centre (x, y)
// and the face's id. RGBA8 is clamped by its store; the float targets get values far outside
// [0, 1], and halves to round (but no RGBA16F sum past 65504: llvmpipe's blended stores round
// toward zero, so where Tessera's round to infinity llvmpipe keeps 65504, and later blends of
// the two differ by far more than a rounding; the library's tests check the overflow).
constexpr const char* kFragmentShader = R"(#version 330 core
flat in float v_id;
layout(location = 0) out vec4 o_rgba8;
layout(location = 1) out vec4 o_r32f;
layout(location = 2) out vec4 o_rgba16f;
layout(location = 3) out vec4 o_rgba32f;
void main() {
    float x = gl_FragCoord.x, y = gl_FragCoord.y, id = v_id;
    o_rgba8 = vec4(fract(id * 0.618034), x * 0.03 - 0.2, y * 0.02, 0.25 + fract(id * 0.1));
    o_r32f = vec4(id * 1.5 - 40.0 + x * 0.25, 0.0, 0.0, 1.0);
    o_rgba16f = vec4(fract(x * 0.37) * 20000.0, y * 0.1 + id, id * 0.1 - 3.0, 0.5 + id * 0.05);
    o_rgba32f = vec4(x, -y, id * 7.0, id * 0.1 - 0.1);
}
)";

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_position;
layout(location = 1) in float a_id;
uniform vec2 u_size;
flat out float v_id;
void main() {
    // Pixels to clip space, y the other way up from Tessera's, so that GL's row 0 (the first that
    // glReadPixels returns, gl_FragCoord.y = 0.5) is the image's top row.
    gl_Position = vec4(a_position.x / u_size.x * 2.0 - 1.0, a_position.y / u_size.y * 2.0 - 1.0,
                       0.0, 1.0);
    v_id = a_id;
}
)";

struct TargetsShader {
    struct Vertex {
        vec2 position;
        float id;
    };
    static constexpr int varying_count = 1;
    static constexpr std::array<ColorFormat, 4> color_formats = {
        ColorFormat::rgba8, ColorFormat::r32f, ColorFormat::rgba16f, ColorFormat::rgba32f};
    vec2 size;

    VertexOutput<1> vertex(const Vertex& v) const {
        return {vec4(v.position.x / size.x * 2.0f - 1.0f, 1.0f - v.position.y / size.y * 2.0f, 0.0f,
                     1.0f),
                {v.id}};
    }
    template <int N>
    void fragment(const FragmentInput<N, 1>& in, FragmentOutput<N, 4>& out) const {
        using F = Float<N>;
        const F x = in.position.x, y = in.position.y;
        const F id = floor(in[0] + F(0.5f));  // flat: every corner holds it
        const auto fract = [](F a) { return a - floor(a); };
        out.color = {fract(id * F(0.618034f)), x * F(0.03f) - F(0.2f), y * F(0.02f),
                     F(0.25f) + fract(id * F(0.1f))};
        out.more_colors[0] = {id * F(1.5f) - F(40.0f) + x * F(0.25f), F(0.0f), F(0.0f), F(1.0f)};
        out.more_colors[1] = {fract(x * F(0.37f)) * F(20000.0f), y * F(0.1f) + id,
                              id * F(0.1f) - F(3.0f), F(0.5f) + id * F(0.05f)};
        out.more_colors[2] = {x, -y, id * F(7.0f), id * F(0.1f) - F(0.1f)};
    }
};

BlendState blend_state(int kind) {
    switch (kind) {
        case 1:
            return BlendState::additive();
        case 2:
            return BlendState::alpha();
        case 3: {
            BlendState b;
            b.enabled = true;
            b.color_op = b.alpha_op = BlendOp::max;
            return b;
        }
        default:
            return BlendState{};
    }
}

void gl_blend(int kind) {
    if (kind == 0) {
        glDisable(GL_BLEND);
        return;
    }
    glEnable(GL_BLEND);
    if (kind == 1) {
        glBlendEquation(GL_FUNC_ADD);
        glBlendFunc(GL_ONE, GL_ONE);
    } else if (kind == 2) {
        glBlendEquation(GL_FUNC_ADD);
        glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    } else {
        glBlendEquation(GL_MAX);
    }
}

std::vector<TargetsShader::Vertex> corners(const Rectangle& r, int w, int h) {
    const float x0 = std::max(r.x0, 0.0f), y0 = std::max(r.y0, 0.0f);
    const float x1 = std::min(r.x1, float(w)), y1 = std::min(r.y1, float(h));
    return {{{x0, y0}, r.id}, {{x1, y0}, r.id}, {{x1, y1}, r.id},
            {{x0, y0}, r.id}, {{x1, y1}, r.id}, {{x0, y1}, r.id}};
}

GLuint compile(GLenum type, const char* source) {
    const GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = GL_FALSE;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        std::fprintf(stderr, "tessera-gl-targets: shader does not compile: %s\n", log);
        std::exit(2);
    }
    return s;
}

// The four targets as floats, 4 a texel (R32F as (r, 0, 0, 1), RGBA8 as bytes / 255), row 0 on
// top.
using Texels = std::array<std::vector<float>, 4>;

Texels draw_gl(int w, int h) {
    const GLenum internal[4] = {GL_RGBA8, GL_R32F, GL_RGBA16F, GL_RGBA32F};
    GLuint fbo = 0, textures[4] = {};
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenTextures(4, textures);
    for (int t = 0; t < 4; ++t) {
        glBindTexture(GL_TEXTURE_2D, textures[t]);
        glTexStorage2D(GL_TEXTURE_2D, 1, internal[t], w, h);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + t), GL_TEXTURE_2D,
                               textures[t], 0);
    }
    const GLenum buffers[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                               GL_COLOR_ATTACHMENT3};
    glDrawBuffers(4, buffers);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        std::fprintf(stderr, "tessera-gl-targets: the four-target framebuffer is incomplete\n");
        std::exit(2);
    }
    glViewport(0, 0, w, h);
    const GLuint program = glCreateProgram();
    glAttachShader(program, compile(GL_VERTEX_SHADER, kVertexShader));
    glAttachShader(program, compile(GL_FRAGMENT_SHADER, kFragmentShader));
    glLinkProgram(program);
    glUseProgram(program);
    glUniform2f(glGetUniformLocation(program, "u_size"), float(w), float(h));
    const float zero[4] = {0, 0, 0, 0};
    for (int t = 0; t < 4; ++t) glClearBufferfv(GL_COLOR, t, zero);
    GLuint vao = 0, vbo = 0;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    const GLsizei stride = sizeof(TargetsShader::Vertex);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, nullptr);
    glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(TargetsShader::Vertex, id)));
    for (const Rectangle& r : kScene) {
        const std::vector<TargetsShader::Vertex> v = corners(r, w, h);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof v[0]), v.data(), GL_STREAM_DRAW);
        gl_blend(r.blend);
        glDrawArrays(GL_TRIANGLES, 0, GLsizei(v.size()));
    }
    glFinish();
    Texels out;
    for (int t = 0; t < 4; ++t) {
        out[t].resize(size_t(w) * size_t(h) * 4);
        glReadBuffer(GLenum(GL_COLOR_ATTACHMENT0 + t));
        if (t == 0) {
            std::vector<uint8_t> bytes(out[t].size());
            glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
            for (size_t i = 0; i < bytes.size(); ++i) out[t][i] = float(bytes[i]) / 255.0f;
        } else {
            glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, out[t].data());
        }
    }
    return out;
}

Texels draw_tessera(int w, int h) {
    ColorImage rgba8 = ColorImage::create(w, h).value();
    FloatImage r32f = FloatImage::create(w, h, ColorFormat::r32f).value();
    FloatImage rgba16f = FloatImage::create(w, h, ColorFormat::rgba16f).value();
    FloatImage rgba32f = FloatImage::create(w, h, ColorFormat::rgba32f).value();
    Framebuffer f;
    f.colors = {&rgba8, &r32f, &rgba16f, &rgba32f};
    Pipeline pipeline = Pipeline::create().value();
    if (!pipeline.clear(f, vec4(0.0f)).ok()) std::exit(2);
    TargetsShader shader;
    shader.size = vec2(float(w), float(h));
    for (const Rectangle& r : kScene) {
        const std::vector<TargetsShader::Vertex> v = corners(r, w, h);
        const std::vector<uint32_t> indices = {0, 1, 2, 3, 4, 5};
        DrawState state;
        state.cull = CullMode::none;
        state.blend = blend_state(r.blend);
        const Result<DrawStats> drawn = pipeline.draw(
            shader, std::span<const TargetsShader::Vertex>(v), Indices(indices), state, f);
        if (!drawn.ok()) {
            std::fprintf(stderr, "tessera-gl-targets: %s\n", drawn.status().message().c_str());
            std::exit(2);
        }
    }
    Texels out;
    for (int t = 0; t < 4; ++t) out[t].resize(size_t(w) * size_t(h) * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = (size_t(y) * size_t(w) + size_t(x)) * 4;
            const vec4 v[4] = {to_vec4(rgba8.at(x, y)), r32f.read(x, y), rgba16f.read(x, y),
                               rgba32f.read(x, y)};
            for (int t = 0; t < 4; ++t)
                for (int c = 0; c < 4; ++c) out[t][i + size_t(c)] = v[t][c];
        }
    return out;
}

// Distance in units in the last place (floats of one sign; 0 for equal values and both NaN).
int64_t ulps(float a, float b) {
    if (a == b || (std::isnan(a) && std::isnan(b))) return 0;
    if (std::isnan(a) || std::isnan(b) || std::signbit(a) != std::signbit(b)) return INT64_MAX;
    return std::llabs(int64_t(std::bit_cast<uint32_t>(a)) - int64_t(std::bit_cast<uint32_t>(b)));
}

// The same between two halves (values a half holds exactly), their bit patterns read as a
// number line (infinity one past the largest half, 65504).
int64_t half_ulps(float a, float b) {
    if (a == b || (std::isnan(a) && std::isnan(b))) return 0;
    const auto line = [](float f) {
        const int32_t bits = half_from_float(f);
        return bits & 0x8000 ? -(bits & 0x7fff) : bits;
    };
    return std::llabs(int64_t(line(a)) - int64_t(line(b)));
}

}  // namespace

int main(int argc, char** argv) {
    int w = 71, h = 61;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--size") == 0 && i + 1 < argc &&
            std::sscanf(argv[i + 1], "%dx%d", &w, &h) == 2 && w > 0 && h > 0 && w <= 4096 &&
            h <= 4096) {
            ++i;
            continue;
        }
        std::fprintf(stderr, "usage: tessera-gl-targets [--size WxH]\n");
        return 2;
    }
    gl_peer::GlContext context;
    if (Status s = context.create(); !s.ok()) {
        std::fprintf(stderr, "tessera-gl-targets: %s\n", s.message().c_str());
        return 2;
    }
    std::printf("GL: %s, %s; Tessera ISA %s\n", context.renderer().c_str(),
                context.version().c_str(), simd::isa_name(Pipeline::create().value().isa()));
    const Texels gl = draw_gl(w, h), tessera = draw_tessera(w, h);
    const char* names[4] = {"RGBA8", "R32F", "RGBA16F", "RGBA32F"};
    bool within = true;
    for (int t = 0; t < 4; ++t) {
        size_t identical = 0, close = 0;
        double largest = 0.0;
        for (size_t i = 0; i < gl[t].size(); i += 4) {
            bool same = true, near = true;
            for (int c = 0; c < 4; ++c) {
                const float a = gl[t][i + size_t(c)], b = tessera[t][i + size_t(c)];
                const bool equal = std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b) ||
                                   (std::isnan(a) && std::isnan(b));
                same = same && equal;
                const bool ok = t == 0   ? std::fabs(a - b) <= 1.5f / 255.0f
                                : t == 2 ? half_ulps(a, b) <= 2
                                         : ulps(a, b) <= 4;
                near = near && ok;
                if (!equal && std::isfinite(a) && std::isfinite(b))
                    largest = std::max(largest, double(std::fabs(a - b)));
                if (!ok && within) {
                    std::printf("%s texel %zu channel %d: llvmpipe %.9g, Tessera %.9g\n", names[t],
                                i / 4, c, double(a), double(b));
                }
                within = within && ok;
            }
            identical += same;
            close += near;
        }
        const size_t texels = gl[t].size() / 4;
        std::printf("%-8s %zu texels: %zu identical, %zu within tolerance, largest difference %g\n",
                    names[t], texels, identical, close, largest);
    }
    return within ? 0 : 1;
}
