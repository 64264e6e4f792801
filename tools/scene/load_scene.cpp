#include <algorithm>
#include <cctype>

#include "scene/scene_io.h"

namespace tessera::scene {

Result<Scene> load_scene(const std::string& path) { return load_scene(path, LoadOptions{}); }

Result<Scene> load_scene(const std::string& path, const LoadOptions& options) {
    std::string ext = path.substr(std::min(path.size(), path.find_last_of('.')));
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".gltf" || ext == ".glb") return load_gltf(path, options);
    if (ext == ".obj") return load_obj(path, options);
    return {ErrorCode::invalid_argument,
            path + ": unknown scene type (expected .gltf, .glb or .obj)"};
}

}  // namespace tessera::scene
