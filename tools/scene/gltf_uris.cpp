#include "scene/gltf_uris.h"

#include <sys/stat.h>

#include <string>
#include <vector>

#include "tessera/io/files.h"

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

FileAccess& access_of(void* user) { return *static_cast<FileAccess*>(user); }

bool allowed(const FileAccess& access, const std::string& path) {
    return access.folder.allows_outside() || access.folder.holds(path);
}

// tinygltf's own opens the file with fopen, which blocks on a FIFO.
bool file_exists(const std::string& path, void* user) {
    struct stat st;
    return allowed(access_of(user), path) && ::stat(path.c_str(), &st) == 0;
}

bool read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
               void* user) {
    FileAccess& access = access_of(user);
    if (!allowed(access, path)) {
        if (err) *err += path + " is outside the scene's folder\n";
        return false;
    }
    // Buffers and images stay in memory for the whole load: they count against the budget.
    Result<std::vector<uint8_t>> bytes = io::read_file(path, [&](uint64_t size) {
        if (!access.budget) return Status::success();
        Status s = access.budget->charge(size, "'" + path + "'");
        if (!s.ok() && access.refused.ok()) access.refused = s;
        return s;
    });
    if (!bytes.ok()) {
        if (err) *err += bytes.status().message() + "\n";
        return false;
    }
    try {
        access.files_read.push_back(path);
    } catch (const std::bad_alloc&) {
        if (err) *err += "out of memory while reading " + path + "\n";
        return false;
    }
    *out = std::move(*bytes);
    return true;
}

}  // namespace

Status check_resource_uris(const JsonValue& root, const ResourceFolder& folder) {
    if (folder.allows_outside()) return Status::success();
    if (Status s = check_uris_of(root, "buffers", "buffer", folder); !s.ok()) return s;
    return check_uris_of(root, "images", "image", folder);
}

tinygltf::FsCallbacks folder_file_callbacks(FileAccess& access) {
    return {&file_exists, &tinygltf::ExpandFilePath, &read_file, &tinygltf::WriteWholeFile,
            &access};
}

}  // namespace tessera::scene::gltf
