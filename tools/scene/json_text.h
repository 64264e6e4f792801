// JSON strings out, for every JSON the tools write (GLB, --stats, the image comparison): one
// escaper, so that each of them is valid JSON whatever bytes a name or path holds.
#pragma once

#include <string>
#include <string_view>

namespace tessera::scene {

// Appends `s` as a quoted JSON string: quote and backslash escaped, control characters as
// u00XX escapes.
// Invalid UTF-8 (an OBJ material name or a file name in Latin-1, say) becomes U+FFFD: a JSON
// parser (tinygltf's, Python's) rejects the whole text otherwise.
void append_json_string(std::string& out, std::string_view s);

// `s` as a quoted JSON string, as append_json_string writes it.
std::string json_string(std::string_view s);

}  // namespace tessera::scene
