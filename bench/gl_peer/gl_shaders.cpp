#include "gl_shaders.h"

namespace tessera::gl_peer {
namespace {

std::string header(const ProgramVariant& v) {
    std::string s = "#version 330 core\n";
    if (v.textured) s += "#define TEXTURED 1\n";
    if (v.shadowed) s += "#define SHADOWED 1\n";
    if (v.y_down) s += "#define Y_DOWN 1\n";
    return s;
}

// gl_Position is the contract's clip position; with Y_DOWN its y is negated (exactly), so that
// GL's row 0 is the image's top row and llvmpipe's top-left fill rule is the contract's.
constexpr const char* kVertexCommon = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec3 a_color;
uniform mat4 u_view_projection;
void set_position(vec3 p) {
    gl_Position = u_view_projection * vec4(p, 1.0);
#ifdef Y_DOWN
    gl_Position.y = -gl_Position.y;  // exact: GL row 0 becomes the image's top row
#endif
}
)";

constexpr const char* kShadowVertex = R"(
void main() {
    set_position(a_position);
}
)";

constexpr const char* kShadowFragment = R"(
void main() {}
)";

constexpr const char* kLitVertex = R"(
out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
out vec3 v_color;
void main() {
    set_position(a_position);
    v_position = a_position;
    v_normal = a_normal;
    v_uv = a_uv;
    v_color = a_color;
}
)";

constexpr const char* kUnlitVertex = R"(
out vec2 v_uv;
out vec3 v_color;
void main() {
    set_position(a_position);
    v_uv = a_uv;
    v_color = a_color;
}
)";

constexpr const char* kNormalVertex = R"(
out vec3 v_normal;
void main() {
    set_position(a_position);
    v_normal = a_normal;
}
)";

constexpr const char* kDepthVertex = kShadowVertex;

// base = baseColorFactor.rgb * texture.rgb * COLOR_0.rgb
constexpr const char* kBaseColor = R"(
uniform vec3 u_base_factor;
uniform sampler2D u_base_texture;
vec3 base_color() {
    vec3 base = u_base_factor;
#ifdef TEXTURED
    base = base * texture(u_base_texture, v_uv).rgb;
#endif
    return base * v_color;
}
)";

constexpr const char* kLitFragment = R"(
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
in vec3 v_color;
layout(location = 0) out vec4 o_color;
uniform vec3 u_eye;
uniform vec3 u_light_dir;  // the direction light travels
uniform mat4 u_light_view_projection;
uniform sampler2D u_shadow_map;  // DEPTH_COMPONENT32F; GL row 0: light +y (Y_DOWN), else -y
BASE_COLOR
// 1 where the light reaches p, 0 in shadow; outside the map counts as lit.
float shadow_factor(vec3 p) {
    vec4 c = u_light_view_projection * vec4(p, 1.0);  // orthographic: w = 1
    float u = c.x * 0.5 + 0.5;
    float v = c.y * 0.5 + 0.5;
    float depth = c.z * 0.5 + 0.5;
    int size = textureSize(u_shadow_map, 0).x;
    // Tessera reads row N - 1 - floor(v N) counted from the light's +y side: the same row when
    // drawn y-down, GL row floor(v N) (counted from -y) when upright.
    int column = clamp(int(floor(u * float(size))), 0, size - 1);
#ifdef Y_DOWN
    int row = clamp(size - 1 - int(floor(v * float(size))), 0, size - 1);
#else
    int row = clamp(int(floor(v * float(size))), 0, size - 1);
#endif
    float stored = texelFetch(u_shadow_map, ivec2(column, row), 0).r;
    bool outside = u < 0.0 || u >= 1.0 || v < 0.0 || v >= 1.0;
    bool lit = outside || depth - 0.002 <= stored;
    return lit ? 1.0 : 0.0;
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
    s = shadow_factor(p);
#endif
    float spec = max(dot(n, h), 0.0);
    spec = spec * spec;  // pow(x, 32) as five squarings
    spec = spec * spec;
    spec = spec * spec;
    spec = spec * spec;
    spec = spec * spec;
    spec = n_dot_l > 0.0 ? 0.25 * s * spec : 0.0;
    float diffuse = 0.2 + 0.8 * max(n_dot_l, 0.0) * s;
    o_color = vec4(base_color() * diffuse + vec3(spec), 1.0);
}
)";

constexpr const char* kUnlitFragment = R"(
in vec2 v_uv;
in vec3 v_color;
layout(location = 0) out vec4 o_color;
BASE_COLOR
void main() {
    o_color = vec4(base_color(), 1.0);
}
)";

constexpr const char* kNormalFragment = R"(
in vec3 v_normal;
layout(location = 0) out vec4 o_color;
void main() {
    o_color = vec4(normalize(v_normal) * 0.5 + vec3(0.5), 1.0);
}
)";

constexpr const char* kDepthFragment = R"(
layout(location = 0) out vec4 o_color;
void main() {
    o_color = vec4(vec3(gl_FragCoord.z), 1.0);  // window depth in [0, 1]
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
    std::string s = header(v) + kVertexCommon;
    switch (v.kind) {
        case ProgramKind::shadow_depth:
            return s + kShadowVertex;
        case ProgramKind::lit:
            return s + kLitVertex;
        case ProgramKind::unlit:
            return s + kUnlitVertex;
        case ProgramKind::normal:
            return s + kNormalVertex;
        case ProgramKind::depth:
            return s + kDepthVertex;
    }
    return s;
}

std::string fragment_source(const ProgramVariant& v) {
    std::string s = header(v);
    switch (v.kind) {
        case ProgramKind::shadow_depth:
            return s + kShadowFragment;
        case ProgramKind::lit:
            return s + with_base_color(kLitFragment);
        case ProgramKind::unlit:
            return s + with_base_color(kUnlitFragment);
        case ProgramKind::normal:
            return s + kNormalFragment;
        case ProgramKind::depth:
            return s + kDepthFragment;
    }
    return s;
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
    return name;
}

}  // namespace tessera::gl_peer
