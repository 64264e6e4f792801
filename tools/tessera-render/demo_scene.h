// The built-in demo scene: meshes generated in code, so nothing is downloaded.
#pragma once

#include <cstdint>
#include <vector>

#include "tessera/math/mat4.h"
#include "tessera/texture.h"

namespace tessera::demo {

struct MeshVertex {
    vec3 position;
    vec3 normal;
    vec2 uv;
    vec3 color;
};

struct Mesh {
    std::vector<MeshVertex> vertices;
    std::vector<uint32_t> indices;
    const Texture* texture = nullptr;  // base colour texture, or none (white)
};

struct Scene {
    std::vector<Mesh> meshes;
    Texture floor_texture;
    vec3 bounds_min, bounds_max;
    vec3 eye, target;  // the demo's camera (vertical field of view 45 degrees)
};

// A textured floor with a few lit objects standing on it.
Scene make_demo_scene();

}  // namespace tessera::demo
