// The built-in demo scene, the seed's Figure 5.1 rebuilt without downloads: a sculpted figure
// of about 33,000 triangles generated in code, standing on a floor with a tiled texture, seen
// by the scene's own camera. Lit by the contract's default light (--light-dir).
#pragma once

#include "scene/scene.h"

namespace tessera::scene {

Scene make_demo_scene();

}  // namespace tessera::scene
