// The demo's statue as a signed distance field: a classical standing youth in contrapposto
// (weight on the right leg), a cloth hanging from his bent left forearm, a tree stump carved
// beside the right leg as marble statues have. Negative inside.
#pragma once

#include "tessera/math/vec.h"

namespace tessera::scene {

// In the figure's own space: the soles at y = 0 (cut flat just below it, to sit on a
// pedestal), facing +z, right hand toward -x, about 1.8 units tall.
float demo_figure_distance(const vec3& p);

// The same without skipping far parts: slower, for checking that the skipping changes nothing
// near the surface.
float demo_figure_distance_unbounded(const vec3& p);

// Where the demo scene puts the figure: turned by kDemoStatueYaw radians about +y (so that
// its front, +z, turns toward +x) and raised onto a pedestal whose top is at kDemoPedestalTop.
inline constexpr float kDemoStatueYaw = 0.4f;
inline constexpr float kDemoPedestalTop = 0.24f;

// A box that holds the figure's surface with a margin.
inline constexpr vec3 kDemoFigureLo{-0.42f, -0.06f, -0.30f};
inline constexpr vec3 kDemoFigureHi{0.46f, 1.86f, 0.40f};

}  // namespace tessera::scene
