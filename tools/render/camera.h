// The render contract's cameras: the view camera (explicit options, the glTF camera, or the
// automatic one framing the scene bounds) and the orthographic light camera of the shadow map.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "tessera/status.h"

namespace tessera::render {

// C and R of the contract: the centre and half the diagonal of the world-space box around the
// vertices of the triangles drawn (C = 0, R = 1 for an empty scene).
struct SceneBounds {
    vec3 center{0.0f, 0.0f, 0.0f};
    float radius = 1.0f;
};

struct CameraOptions {
    std::optional<vec3> eye, target, up;
    std::optional<float> fov_degrees, near_z, far_z;
};

struct ViewCamera {
    mat4 view, projection;
    vec3 eye;
    float fov_degrees = 45.0f, near_z = 0.0f, far_z = 0.0f;
    std::vector<std::string> warnings;  // options that were ignored
};

// The contract's camera rules, in order: --eye (with --target or C), else the scene's glTF
// camera, else the automatic camera; explicit --fov, --near and --far always win.
// Errors (invalid_argument): eye on the target, up parallel to the view direction,
// near >= far or not positive.
Result<ViewCamera> choose_view_camera(const scene::Scene& scene, const SceneBounds& bounds,
                                      const CameraOptions& options, int width, int height);

// ortho(-R, R, -R, R, R, 3R) * look_at(C - 2R d, C, up) with d = normalize(light_dir).
// light_dir must not be zero.
mat4 light_view_projection(const SceneBounds& bounds, const vec3& light_dir);

// `v` itself when float can normalise it; otherwise (a length that overflows float, as for
// -1e30,-1e30,0) the unit vector in its direction, computed in double. Not zero for a non-zero
// finite `v`.
vec3 usable_direction(const vec3& v);

}  // namespace tessera::render
