// Checks that load_gltf makes before handing a file to tinygltf 2.7.0, for inputs that it
// would otherwise misread or mishandle:
// - a GLB whose BIN chunk claims up to 8 bytes more than the file holds (tinygltf's bound
//   leaves out the chunk header and copies past the end of the data);
// - properties of the wrong JSON type, which tinygltf skips without a word (an accessor's
//   "bufferView": "a" reads as zeros, "accessors": 5 as no accessors);
// - "extras" nested deep enough to overflow the stack in tinygltf's recursive copy;
// - an image bufferView past the end of its buffer (tinygltf hands out a pointer into the
//   buffer without checking);
// - required extensions, which tinygltf does not look at;
// - a byteStride of 0, which tinygltf reads as "tightly packed" although the spec's range is
//   4..252 (multiples of 4).
// Messages do not name the file; load_gltf puts the path in front.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "scene/gltf_json.h"
#include "tessera/status.h"

namespace tessera::scene::gltf {

// Arrays and objects in a glTF JSON may nest this deep; real files need fewer than 10.
inline constexpr int kMaxJsonDepth = 64;

bool has_glb_magic(std::span<const uint8_t> file);

struct GlbChunks {
    std::string_view json;
    std::span<const uint8_t> bin;  // empty when the file has no BIN chunk
};

// The JSON and BIN chunks of a binary glTF, every length checked against the file size.
Result<GlbChunks> split_glb(std::span<const uint8_t> file);

// The JSON types of every property the loader or tinygltf reads, fixed array lengths
// (matrix 16, rotation 4, ...), required extensions (none are supported), byteStride ranges and
// the byte ranges of images stored in bufferViews.
Status check_gltf_json(const JsonValue& root);

}  // namespace tessera::scene::gltf
