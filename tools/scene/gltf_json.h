// The glTF JSON as a tree for checking the file before tinygltf sees it, read by nlohmann::json
// (the parser tinygltf reads it with, so both agree on what the text says).
//
// tinygltf silently ignores a property of the wrong type (an accessor whose "bufferView" is a
// string reads as zeros) and recurses without limit into "extras", so load_gltf first parses
// the JSON here, with a nesting limit, and checks the types of what it uses (gltf_checks.h).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tessera/status.h"

namespace tessera::scene::gltf {

struct JsonMember;

struct JsonValue {
    enum class Kind { null, boolean, number, string, array, object };

    Kind kind = Kind::null;
    bool boolean = false;
    double number = 0.0;   // a literal beyond double is a syntax error; one below reads as 0
    bool integer = false;  // read as an integer: no fraction or exponent, within 64 bits
    std::string string;
    std::vector<JsonValue> array;
    std::vector<JsonMember> object;  // in file order

    // The member `key` of an object, or nullptr (parse_json refuses repeated keys).
    const JsonValue* find(std::string_view key) const;
};

// A named member of an object. Not a std::pair: a pair of a type still being defined is
// ill-formed, and clang's libFuzzer build rejects it.
struct JsonMember {
    std::string key;
    JsonValue value;
};

// A name for the kind in messages: "a string", "an object", ...
const char* json_kind_name(JsonValue::Kind kind);

// Parses RFC 8259 JSON (a leading UTF-8 byte order mark is skipped; strings must be UTF-8).
// Arrays and objects may nest at most `max_depth` deep; a key repeated in one object is an
// error. Errors: bad_format, "JSON syntax error: ..." with nlohmann's line and column.
Result<JsonValue> parse_json(std::string_view text, int max_depth);

}  // namespace tessera::scene::gltf
