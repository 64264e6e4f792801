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
    // World positions times render_scale are the positions drawn ("render space"): 1 for a scene
    // of ordinary size; for one far larger or smaller than 2^+-40 the power of two that brings R
    // near 1, so that the shaders' and cameras' squared lengths stay inside float. A power of
    // two scales exactly: the picture is the one the world-space numbers describe.
    float render_scale = 1.0f;
};

// The render_scale for a scene of radius R (a power of two; 1 unless R is beyond 2^+-40).
float render_scale_for_radius(double radius);

struct CameraOptions {
    std::optional<vec3> eye, target, up;
    std::optional<float> fov_degrees, near_z, far_z;
};

// eye, near_z and far_z are in world units; view and projection take render-space positions
// (world times render_scale, see SceneBounds).
struct ViewCamera {
    mat4 view, projection;
    vec3 eye;
    float fov_degrees = 45.0f, near_z = 0.0f, far_z = 0.0f;
    float render_scale = 1.0f;
    std::vector<std::string> warnings;  // options that were ignored

    vec3 render_eye() const { return eye * render_scale; }
};

// The camera's perspective projection for the aspect ratio W/H (as after a resize).
mat4 camera_projection(const ViewCamera& camera, float aspect);

// The contract's camera rules, in order: --eye (with --target or C), else the scene's glTF
// camera, else the automatic camera; explicit --fov, --near and --far always win.
// Errors: invalid_argument for eye on the target, up parallel to the view direction, near >= far
// or not positive; out_of_range for a scene too large for its automatic camera to be a float.
Result<ViewCamera> choose_view_camera(const scene::Scene& scene, const SceneBounds& bounds,
                                      const CameraOptions& options, int width, int height);

// `start` orbited by `degrees` about the vertical (+y) axis through the bounds' centre, as a
// turntable turns: the eye moves counter-clockwise seen from above, the projection and the
// camera's orientation relative to the scene's centre stay. The view is start.view times the
// opposite rotation of the scene about that axis, so 0 degrees gives start's matrices exactly.
ViewCamera orbit_camera(const ViewCamera& start, const SceneBounds& bounds, float degrees);

// ortho(-R, R, -R, R, R, 3R) * look_at(C - 2R d, C, up) with d = normalize(light_dir).
// light_dir must not be zero.
mat4 light_view_projection(const SceneBounds& bounds, const vec3& light_dir);

// `v` itself when float can normalise it; otherwise (a length that overflows float, as for
// -1e30,-1e30,0) the unit vector in its direction, computed in double. Not zero for a non-zero
// finite `v`.
vec3 usable_direction(const vec3& v);

}  // namespace tessera::render
