// The render contract's shaders (tools/render/scene_shaders.h) in GLSL 330 core: the depth-only
// pass from the light and one program per shading mode, textured, alpha and shadowed variants
// chosen
// by #defines so that, as in Tessera, the fragment code carries no branch on them.
#pragma once

#include <string>

namespace tessera::gl_peer {

enum class ProgramKind { shadow_depth, lit, unlit, normal, depth };

struct ProgramVariant {
    ProgramKind kind = ProgramKind::lit;
    bool textured = false;   // base colour texture bound (lit, unlit, and every alpha variant)
    bool shadowed = false;   // lit: shadow map bound
    bool alpha = false;      // MASK or BLEND: a = factor.a * texture.a * COLOR_0.a discarded below
                             // u_alpha_cutoff, stored as max(a, u_alpha_floor)
    bool y_down = false;     // clip y negated: GL row 0 is the image's (and shadow map's) top
    bool instanced = false;  // an instanced batch: a_world and a_normal_matrix per instance
};

// Vertex attribute locations (RenderVertex's fields, in order).
inline constexpr int kPositionLocation = 0;
inline constexpr int kNormalLocation = 1;
inline constexpr int kUvLocation = 2;
inline constexpr int kColorLocation = 3;
// An instanced batch's per-instance matrices (render::InstanceTransform's), four columns each.
inline constexpr int kWorldLocation = 4;
inline constexpr int kNormalMatrixLocation = 8;

// Texture units.
inline constexpr int kBaseColorUnit = 0;
inline constexpr int kShadowMapUnit = 1;

std::string vertex_source(const ProgramVariant& v);
std::string fragment_source(const ProgramVariant& v);
std::string variant_name(const ProgramVariant& v);

}  // namespace tessera::gl_peer
