// Reading glTF accessors from a tinygltf::Model with every byte range checked first: buffer
// views against their buffers, accessors (including sparse ones) against their views, in
// 64-bit arithmetic that cannot overflow. Messages name the accessor and what it is for:
// "accessor 3 (POSITION of mesh 0 primitive 1) reads past the end of bufferView 2".
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tessera/status.h"

namespace tinygltf {
class Model;
}

namespace tessera::scene::gltf {

// An accessor without a bufferView reads as zeros; this caps how many elements such an
// accessor may claim, so that a small file cannot ask for gigabytes of zeros.
inline constexpr size_t kMaxZeroFilledElements = size_t(1) << 24;

// What a vertex attribute may be stored as: VEC<min_components> .. VEC<max_components> of
// FLOAT, and, when integers_allowed, of normalized UNSIGNED_BYTE or UNSIGNED_SHORT (read as
// v / 255 or v / 65535).
struct AttributeFormat {
    int min_components = 3;
    int max_components = 3;
    bool integers_allowed = false;
};

struct FloatAttribute {
    int components = 0;         // per element
    std::vector<float> values;  // count * components, element by element
    size_t count() const { return components ? values.size() / size_t(components) : 0; }
};

// Reads a vertex attribute; NaN or infinity anywhere is an error. `what` says what it is for
// ("POSITION of mesh 0 primitive 1").
Result<FloatAttribute> read_float_accessor(const tinygltf::Model& model, int accessor,
                                           const AttributeFormat& format, const std::string& what);

// Reads SCALAR UNSIGNED_BYTE / UNSIGNED_SHORT / UNSIGNED_INT indices.
Result<std::vector<uint32_t>> read_index_accessor(const tinygltf::Model& model, int accessor,
                                                  const std::string& what);

// The bytes of bufferView `view`, checked against its buffer. `what` names the user
// ("image 2").
Result<std::span<const uint8_t>> buffer_view_bytes(const tinygltf::Model& model, int view,
                                                   const std::string& what);

}  // namespace tessera::scene::gltf
