#include "gl_shaders.h"

namespace tessera::gl_peer {
namespace {

std::string header(const ProgramVariant& v) {
    std::string s = "#version 330 core\n";
    if (v.textured) s += "#define TEXTURED 1\n";
    if (v.shadowed) s += "#define SHADOWED 1\n";
    if (v.alpha) s += "#define ALPHA 1\n";
    if (v.y_down) s += "#define Y_DOWN 1\n";
    if (v.instanced) s += "#define INSTANCED 1\n";
    return s;
}

// gl_Position is the contract's clip position; with Y_DOWN its y is negated (exactly), so that
// GL's row 0 is the image's top row and llvmpipe's top-left fill rule is the contract's.
constexpr const char* kVertexCommon = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_color;
uniform mat4 u_view_projection;
// Render space: as render::InstancePlacement places an instanced batch's vertices.
#ifdef INSTANCED
layout(location = 4) in mat4 a_world;
layout(location = 8) in mat4 a_normal_matrix;
uniform float u_render_scale;
vec3 placed_position() { return (a_world * vec4(a_position, 1.0)).xyz * u_render_scale; }
vec3 placed_normal() { return (a_normal_matrix * vec4(a_normal, 0.0)).xyz; }
#else
vec3 placed_position() { return a_position; }
vec3 placed_normal() { return a_normal; }
#endif
void set_position(vec3 p) {
    gl_Position = u_view_projection * vec4(p, 1.0);
#ifdef Y_DOWN
    gl_Position.y = -gl_Position.y;  // exact: GL row 0 becomes the image's top row
#endif
}
)";

constexpr const char* kShadowVertex = R"(
void main() {
    set_position(placed_position());
}
)";

constexpr const char* kShadowFragment = R"(
void main() {}
)";

// MASK materials in the shadow pass: discarded where the main pass discards them.
constexpr const char* kMaskedShadowFragment = R"(
BASE_COLOR
void main() {
    stored_alpha(base_color().a);
}
)";

// Every main-pass program (and the shadow pass's with alpha) takes all of RenderVertex; the
// linker drops what a fragment shader does not read.
constexpr const char* kMainVertex = R"(
out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
out vec4 v_color;
void main() {
    v_position = placed_position();
    set_position(v_position);
    v_normal = placed_normal();
    v_uv = a_uv;
    v_color = a_color;
}
)";

// base = baseColorFactor.rgb * texture.rgb * COLOR_0.rgb; with ALPHA, a = baseColorFactor.a *
// texture.a * COLOR_0.a (else 1).
constexpr const char* kBaseColor = R"(
in vec2 v_uv;
in vec4 v_color;
uniform vec4 u_base_factor;
uniform sampler2D u_base_texture;
uniform float u_alpha_cutoff;
uniform float u_alpha_floor;
vec4 base_color() {
    vec4 base = vec4(u_base_factor.rgb, 1.0);
#ifdef TEXTURED
    vec4 t = texture(u_base_texture, v_uv);
    base.rgb = base.rgb * t.rgb;
#ifdef ALPHA
    base.a = u_base_factor.a * t.a;
#endif
#else
#ifdef ALPHA
    base.a = u_base_factor.a;
#endif
#endif
#ifdef ALPHA
    base.a = base.a * v_color.a;
#endif
    return vec4(base.rgb * v_color.rgb, base.a);
}
// MASK: discarded below the cutoff, the rest stored opaque; BLEND: the blend's source alpha.
float stored_alpha(float a) {
#ifdef ALPHA
    if (a < u_alpha_cutoff) discard;
    return max(a, u_alpha_floor);
#else
    return 1.0;
#endif
}
)";

constexpr const char* kLitFragment = R"(
in vec3 v_position;
in vec3 v_normal;
layout(location = 0) out vec4 o_color;
uniform vec3 u_eye;
uniform vec3 u_light_dir;  // the direction light travels
uniform mat4 u_light_view_projection;
uniform sampler2D u_shadow_map;  // DEPTH_COMPONENT32F; GL row 0: light +y (Y_DOWN), else -y
BASE_COLOR
// The fraction of the 3x3 texels around p's texel that the light reaches, with the contract's
// slope-scaled bias; texels off the map, and points whose own texel is off it, count as lit.
float shadow_factor(vec3 p, float n_dot_l) {
    vec4 c = u_light_view_projection * vec4(p, 1.0);  // orthographic: w = 1
    float u = c.x * 0.5 + 0.5;
    float v = c.y * 0.5 + 0.5;
    float depth = c.z * 0.5 + 0.5;
    int size = textureSize(u_shadow_map, 0).x;
    float cos_angle = min(max(n_dot_l, 0.05), 1.0);
    float bias = 0.0005 + 1.5 * sqrt(1.0 - cos_angle * cos_angle) / cos_angle / float(size);
    float biased = depth - bias;
    // Tessera reads row N - 1 - floor(v N) counted from the light's +y side: the same row when
    // drawn y-down, GL row floor(v N) (counted from -y) when upright.
    int column = int(floor(u * float(size)));
#ifdef Y_DOWN
    int row = size - 1 - int(floor(v * float(size)));
#else
    int row = int(floor(v * float(size)));
#endif
    int lit = 0;
    for (int j = -1; j <= 1; ++j) {
        for (int i = -1; i <= 1; ++i) {
            ivec2 texel = ivec2(column + i, row + j);
            bool off_map = texel.x < 0 || texel.x >= size || texel.y < 0 || texel.y >= size;
            float stored = texelFetch(u_shadow_map, clamp(texel, ivec2(0), ivec2(size - 1)), 0).r;
            if (off_map || biased <= stored) lit += 1;
        }
    }
    bool outside = u < 0.0 || u >= 1.0 || v < 0.0 || v >= 1.0;
    return outside ? 1.0 : float(lit) / 9.0;
}
void main() {
    vec3 p = v_position;
    vec3 n = normalize(v_normal);
    vec3 l = -normalize(u_light_dir);
    vec3 v = normalize(u_eye - p);
    vec3 h = normalize(l + v);
    float n_dot_l = dot(n, l);
    float s = 1.0;
#ifdef SHADOWED
    s = shadow_factor(p, n_dot_l);
#endif
    float spec = max(dot(n, h), 0.0);
    spec = spec * spec;  // pow(x, 32) as five squarings
    spec = spec * spec;
    spec = spec * spec;
    spec = spec * spec;
    spec = spec * spec;
    spec = n_dot_l > 0.0 ? 0.25 * s * spec : 0.0;
    float diffuse = 0.2 + 0.8 * max(n_dot_l, 0.0) * s;
    vec4 base = base_color();
    o_color = vec4(base.rgb * diffuse + vec3(spec), stored_alpha(base.a));
}
)";

constexpr const char* kUnlitFragment = R"(
layout(location = 0) out vec4 o_color;
BASE_COLOR
void main() {
    vec4 base = base_color();
    o_color = vec4(base.rgb, stored_alpha(base.a));
}
)";

constexpr const char* kNormalFragment = R"(
in vec3 v_normal;
layout(location = 0) out vec4 o_color;
BASE_COLOR
void main() {
    o_color = vec4(normalize(v_normal) * 0.5 + vec3(0.5), stored_alpha(base_color().a));
}
)";

constexpr const char* kDepthFragment = R"(
layout(location = 0) out vec4 o_color;
BASE_COLOR
void main() {
    // Window depth in [0, 1].
    o_color = vec4(vec3(gl_FragCoord.z), stored_alpha(base_color().a));
}
)";

std::string with_base_color(const char* source) {
    std::string s = source;
    const std::string marker = "BASE_COLOR";
    const size_t at = s.find(marker);
    if (at != std::string::npos) s.replace(at, marker.size(), kBaseColor);
    return s;
}

}  // namespace

std::string vertex_source(const ProgramVariant& v) {
    const std::string s = header(v) + kVertexCommon;
    if (v.kind == ProgramKind::shadow_depth && !v.alpha) return s + kShadowVertex;
    return s + kMainVertex;
}

std::string fragment_source(const ProgramVariant& v) {
    switch (v.kind) {
        case ProgramKind::shadow_depth:
            return header(v) + (v.alpha ? with_base_color(kMaskedShadowFragment) : kShadowFragment);
        case ProgramKind::lit:
            return header(v) + with_base_color(kLitFragment);
        case ProgramKind::unlit:
            return header(v) + with_base_color(kUnlitFragment);
        case ProgramKind::normal:
            return header(v) + with_base_color(kNormalFragment);
        case ProgramKind::depth:
            break;
    }
    return header(v) + with_base_color(kDepthFragment);
}

std::string variant_name(const ProgramVariant& v) {
    std::string name;
    switch (v.kind) {
        case ProgramKind::shadow_depth:
            name = "shadow depth";
            break;
        case ProgramKind::lit:
            name = "lit";
            break;
        case ProgramKind::unlit:
            name = "unlit";
            break;
        case ProgramKind::normal:
            name = "normal";
            break;
        case ProgramKind::depth:
            name = "depth";
            break;
    }
    if (v.textured) name += ", textured";
    if (v.shadowed) name += ", shadowed";
    if (v.alpha) name += ", alpha";
    if (v.instanced) name += ", instanced";
    return name;
}

}  // namespace tessera::gl_peer
