// glTF resource URIs (buffers[].uri, images[].uri) kept inside the scene's folder
// (resource_paths.h), checked twice: on the JSON, before tinygltf reads anything, for a message
// that names the URI; and in the file callbacks tinygltf opens files through, which also stop
// its fallback of looking for a file in the current directory when it is not next to the scene.
#pragma once

#include <tiny_gltf.h>

#include "scene/gltf_json.h"
#include "scene/resource_paths.h"
#include "tessera/status.h"

namespace tessera::scene::gltf {

// Every buffer and image URI of `root` (a glTF JSON whose types check_gltf_json has checked)
// that is not a data: URI tinygltf decodes must be a path inside `folder`. Messages do not
// name the file.
Status check_resource_uris(const JsonValue& root, const ResourceFolder& folder);

// tinygltf's file callbacks, refusing any file outside `folder` (which must outlive the
// loader they are installed in). When the folder allows outside paths, tinygltf's own.
tinygltf::FsCallbacks folder_file_callbacks(const ResourceFolder& folder);

}  // namespace tessera::scene::gltf
