#include "scene/gltf_uris.h"

#include <string>
#include <vector>

namespace tessera::scene::gltf {
namespace {

Status check_uris_of(const JsonValue& root, const char* array, const char* kind,
                     const ResourceFolder& folder) {
    const JsonValue* items = root.find(array);
    if (!items) return Status::success();
    for (size_t i = 0; i < items->array.size(); ++i) {
        const JsonValue* uri = items->array[i].find("uri");
        if (!uri || tinygltf::IsDataURI(uri->string)) continue;
        const Status s = folder.check(decoded_gltf_uri(uri->string), folder.path());
        if (!s.ok())
            return {s.code(), std::string(kind) + " " + std::to_string(i) + ": the URI '" +
                                  uri->string + "' is refused: " + s.message()};
    }
    return Status::success();
}

const ResourceFolder& folder_of(void* user) { return *static_cast<const ResourceFolder*>(user); }

bool file_exists_inside(const std::string& path, void* user) {
    return folder_of(user).holds(path) && tinygltf::FileExists(path, nullptr);
}

bool read_file_inside(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                      void* user) {
    if (!folder_of(user).holds(path)) {
        if (err) *err += path + " is outside the scene's folder\n";
        return false;
    }
    return tinygltf::ReadWholeFile(out, err, path, nullptr);
}

}  // namespace

Status check_resource_uris(const JsonValue& root, const ResourceFolder& folder) {
    if (folder.allows_outside()) return Status::success();
    if (Status s = check_uris_of(root, "buffers", "buffer", folder); !s.ok()) return s;
    return check_uris_of(root, "images", "image", folder);
}

tinygltf::FsCallbacks folder_file_callbacks(const ResourceFolder& folder) {
    tinygltf::FsCallbacks fs{&tinygltf::FileExists, &tinygltf::ExpandFilePath,
                             &tinygltf::ReadWholeFile, &tinygltf::WriteWholeFile, nullptr};
    if (!folder.allows_outside()) {
        fs.FileExists = file_exists_inside;
        fs.ReadWholeFile = read_file_inside;
        fs.user_data = const_cast<ResourceFolder*>(&folder);
    }
    return fs;
}

}  // namespace tessera::scene::gltf
