// Scene files: glTF 2.0 (.gltf, .glb) through tinygltf and Wavefront OBJ/MTL through
// tinyobjloader, in, and binary glTF with embedded buffers and textures, out.
// Every failure is a Status whose message names the file and the problem.
#pragma once

#include <string>

#include "scene/scene.h"
#include "tessera/status.h"

namespace tessera::scene {

struct LoadOptions {
    // The files a scene refers to (glTF buffer and image URIs, OBJ mtllib, MTL map_Kd) may lie
    // outside the scene file's folder; when false they must be relative paths that stay in it
    // (resource_paths.h says exactly what is refused), and a reference that does not is an error
    // naming it.
    bool allow_outside_paths = false;
    // What the decoded images (and their files' bytes, kept for saving) may take, checked from
    // the images' headers before any is decoded (memory_budget.h); 0: default_memory_budget(),
    // UINT64_MAX: no limit. Over it, loading is out_of_memory naming the file and both sizes.
    uint64_t memory_budget_bytes = 0;
    // Threads that decode a glTF's images, one image each at a time; 0: the machine's hardware
    // threads. The scene is the same for every count.
    int threads = 0;
    // Whether each image keeps its file's bytes (SceneImage::encoded) beside its pixels, so that
    // saving the scene writes the image as it came; without them saving encodes the pixels
    // again. Off for a run that draws and does not save (tessera-render without --save-scene):
    // a 24 MB PNG texture is 24 MB less to copy and to touch.
    bool keep_encoded_images = true;
};

// What a loaded image costs: its RGBA8 pixels and the file's bytes.
inline uint64_t loaded_image_bytes(int width, int height, size_t file_bytes) {
    return uint64_t(width) * uint64_t(height) * 4 + file_bytes;
}

// By extension (case-insensitive): .gltf / .glb -> load_gltf, .obj -> load_obj.
// Without options: LoadOptions{} (resources inside the scene's folder only).
Result<Scene> load_scene(const std::string& path);
Result<Scene> load_scene(const std::string& path, const LoadOptions& options);

Result<Scene> load_gltf(const std::string& path);
Result<Scene> load_gltf(const std::string& path, const LoadOptions& options);
Result<Scene> load_obj(const std::string& path);
Result<Scene> load_obj(const std::string& path, const LoadOptions& options);

// Writes a .glb (written whole or not at all: io::write_file).
Status save_glb(const Scene& scene, const std::string& path);

// The bytes of that .glb; `path` is for messages only.
Result<std::vector<uint8_t>> encode_glb(const Scene& scene, const std::string& path);

}  // namespace tessera::scene
