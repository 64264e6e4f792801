// Scene files: glTF 2.0 (.gltf, .glb) through tinygltf and Wavefront OBJ/MTL through
// tinyobjloader, in, and binary glTF with embedded buffers and textures, out.
// Every failure is a Status whose message names the file and the problem.
#pragma once

#include <string>

#include "scene/scene.h"
#include "tessera/status.h"

namespace tessera::scene {

// By extension (case-insensitive): .gltf / .glb -> load_gltf, .obj -> load_obj.
Result<Scene> load_scene(const std::string& path);

Result<Scene> load_gltf(const std::string& path);
Result<Scene> load_obj(const std::string& path);

// Writes a .glb (written whole or not at all: temporary file, then rename).
Status save_glb(const Scene& scene, const std::string& path);

}  // namespace tessera::scene
