// OBJ/MTL loader fuzzing. The bytes are split at the first "\n#MTL\n": what comes before is
// model.obj, what comes after is m.mtl (without the marker there is no m.mtl, so a mtllib line
// takes the missing-file path). Both lie in a scratch directory with a 4x4 PNG, tex.png, for
// map_Kd to name. scene::load_obj reads them; a loaded scene must validate and render (a tiny
// frame, fast and reference pipelines); a refused one must say why.
#include <cstdint>
#include <cstdio>
#include <string_view>
#include <vector>

#include "fuzz_support.h"
#include "render_loaded_scene.h"
#include "scene/scene_io.h"

using namespace tessera;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = [] {
        const std::string d = fuzz::scratch_dir();
        fuzz::write_scene_texture(d);
        return d;
    }();
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    constexpr std::string_view kMarker = "\n#MTL\n";
    const size_t split = bytes.find(kMarker);
    const std::string_view obj = bytes.substr(0, split);
    const std::string obj_path = dir + "/model.obj", mtl_path = dir + "/m.mtl";
    fuzz::write_file_or_die(obj_path, obj.data(), obj.size());
    if (split == std::string_view::npos) {
        std::remove(mtl_path.c_str());
    } else {
        const std::string_view mtl = bytes.substr(split + kMarker.size());
        fuzz::write_file_or_die(mtl_path, mtl.data(), mtl.size());
    }
    Result<scene::Scene> scene = scene::load_obj(obj_path);
    if (!scene.ok()) {
        fuzz::require_explained(scene.status(), "load_obj");
        return 0;
    }
    fuzz::render_loaded_scene(*scene);
    return 0;
}
