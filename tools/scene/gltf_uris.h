// glTF resource URIs (buffers[].uri, images[].uri) kept inside the scene's folder
// (resource_paths.h), checked twice: on the JSON, before tinygltf reads anything, for a message
// that names the URI; and in the file callbacks tinygltf opens files through, which also stop
// its fallback of looking for a file in the current directory when it is not next to the scene.
#pragma once

#include <tiny_gltf.h>

#include <string>
#include <vector>

#include "scene/gltf_json.h"
#include "scene/memory_budget.h"
#include "scene/resource_paths.h"
#include "tessera/status.h"

namespace tessera::scene::gltf {

// Every buffer and image URI of `root` (a glTF JSON whose types check_gltf_json has checked)
// that is not a data: URI tinygltf decodes must be a path inside `folder`. Messages do not
// name the file.
Status check_resource_uris(const JsonValue& root, const ResourceFolder& folder);

// What the file callbacks work with: the folder files must stay inside (unless it allows
// outside paths), and the files they read, for Scene::source_files.
struct FileAccess {
    const ResourceFolder& folder;
    std::vector<std::string> files_read;
    MemoryBudget* budget = nullptr;  // charged with each file's size before it is read
    Status refused;                  // the budget's refusal, which tinygltf reports as text
};

// tinygltf's file callbacks, for `access` (which must outlive the loader they are installed
// in): files outside the folder are refused, and files are read through io::read_file, so only
// regular files are opened (a FIFO or a device as a buffer or image URI is an error, never a
// wait or an endless read) and a directory is "a directory". Existence is a stat, never an open.
tinygltf::FsCallbacks folder_file_callbacks(FileAccess& access);

}  // namespace tessera::scene::gltf
