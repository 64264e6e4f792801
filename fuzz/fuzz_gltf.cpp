// glTF 2.0 loader fuzzing: the bytes are a .glb when they start with the "glTF" magic, else a
// .gltf (JSON), loaded by scene::load_gltf from a scratch directory that also holds a small
// external buffer (buf.bin: a triangle's three vec3 positions, then u16 indices 0 1 2) and a
// 4x4 PNG (tex.png) for URIs to refer to. A loaded scene must validate and render (a tiny
// frame, fast and reference pipelines); a refused one must say why.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "render_loaded_scene.h"
#include "scene/scene_io.h"

namespace {

using namespace tessera;

void write_resources(const std::string& dir) {
    const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint16_t indices[4] = {0, 1, 2, 0};  // the last one pads to 4 bytes
    std::vector<uint8_t> bin(sizeof positions + sizeof indices);
    std::memcpy(bin.data(), positions, sizeof positions);
    std::memcpy(bin.data() + sizeof positions, indices, sizeof indices);
    fuzz::write_file_or_die(dir + "/buf.bin", bin.data(), bin.size());
    fuzz::write_scene_texture(dir);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = [] {
        const std::string d = fuzz::scratch_dir();
        write_resources(d);
        return d;
    }();
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::string path = dir + (glb ? "/scene.glb" : "/scene.gltf");
    // Only this exec's file may be there: a URI naming the other one would read an old input.
    std::remove((dir + (glb ? "/scene.gltf" : "/scene.glb")).c_str());
    fuzz::write_file_or_die(path, data, size);
    Result<scene::Scene> scene = scene::load_gltf(path);
    if (!scene.ok()) {
        fuzz::require_explained(scene.status(), "load_gltf");
        return 0;
    }
    fuzz::render_loaded_scene(*scene);
    return 0;
}
