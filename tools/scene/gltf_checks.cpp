#include "scene/gltf_checks.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

namespace tessera::scene::gltf {
namespace {

Status bad(const std::string& what) { return {ErrorCode::bad_format, what}; }

// ---- GLB container ----------------------------------------------------------------------

constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

uint32_t read_u32_le(std::span<const uint8_t> bytes, size_t offset) {
    return uint32_t(bytes[offset]) | uint32_t(bytes[offset + 1]) << 8 |
           uint32_t(bytes[offset + 2]) << 16 | uint32_t(bytes[offset + 3]) << 24;
}

// ---- JSON property types ----------------------------------------------------------------

enum class Type {
    integer,  // 0 .. 2^31-1, written as an integer (tinygltf ignores 1.0 where it wants 1)
    number,   // finite
    boolean,
    string,
    object,       // checked against `shape` when given
    integers,     // array of integers
    numbers,      // array of finite numbers, `length` of them when non-zero
    strings,      // array of strings
    objects,      // array of objects, each checked against `shape` when given
    integer_map,  // object whose members are all integers (primitive attributes)
    label,        // a "name": anything; tinygltf keeps a string and ignores the rest, and nothing
                  // drawn depends on it, so a number there is no reason to refuse the file
};

struct Shape;

struct Property {
    std::string_view name;
    Type type;
    bool required = false;
    const Shape* shape = nullptr;
    int length = 0;
};

struct Shape {
    std::span<const Property> properties;
};

constexpr Property kAssetProperties[] = {{"version", Type::string, true}};
constexpr Shape kAsset{kAssetProperties};

constexpr Property kTextureInfoProperties[] = {{"index", Type::integer, true},
                                               {"texCoord", Type::integer}};
constexpr Shape kTextureInfo{kTextureInfoProperties};

constexpr Property kSparseIndicesProperties[] = {{"bufferView", Type::integer, true},
                                                 {"byteOffset", Type::integer},
                                                 {"componentType", Type::integer, true}};
constexpr Shape kSparseIndices{kSparseIndicesProperties};

constexpr Property kSparseValuesProperties[] = {{"bufferView", Type::integer, true},
                                                {"byteOffset", Type::integer}};
constexpr Shape kSparseValues{kSparseValuesProperties};

constexpr Property kSparseProperties[] = {{"count", Type::integer, true},
                                          {"indices", Type::object, true, &kSparseIndices},
                                          {"values", Type::object, true, &kSparseValues}};
constexpr Shape kSparse{kSparseProperties};

constexpr Property kAccessorProperties[] = {{"bufferView", Type::integer},
                                            {"byteOffset", Type::integer},
                                            {"componentType", Type::integer, true},
                                            {"normalized", Type::boolean},
                                            {"count", Type::integer, true},
                                            {"type", Type::string, true},
                                            {"min", Type::numbers},
                                            {"max", Type::numbers},
                                            {"sparse", Type::object, false, &kSparse},
                                            {"name", Type::label}};
constexpr Shape kAccessor{kAccessorProperties};

constexpr Property kBufferViewProperties[] = {
    {"buffer", Type::integer, true},     {"byteOffset", Type::integer},
    {"byteLength", Type::integer, true}, {"byteStride", Type::integer},
    {"target", Type::integer},           {"name", Type::label}};
constexpr Shape kBufferView{kBufferViewProperties};

constexpr Property kBufferProperties[] = {
    {"byteLength", Type::integer, true}, {"uri", Type::string}, {"name", Type::label}};
constexpr Shape kBuffer{kBufferProperties};

constexpr Property kPrimitiveProperties[] = {{"attributes", Type::integer_map, true},
                                             {"indices", Type::integer},
                                             {"material", Type::integer},
                                             {"mode", Type::integer},
                                             {"targets", Type::objects}};
constexpr Shape kPrimitive{kPrimitiveProperties};

constexpr Property kMeshProperties[] = {{"primitives", Type::objects, true, &kPrimitive},
                                        {"weights", Type::numbers},
                                        {"name", Type::label}};
constexpr Shape kMesh{kMeshProperties};

constexpr Property kNodeProperties[] = {{"camera", Type::integer},
                                        {"children", Type::integers},
                                        {"mesh", Type::integer},
                                        {"skin", Type::integer},
                                        {"matrix", Type::numbers, false, nullptr, 16},
                                        {"rotation", Type::numbers, false, nullptr, 4},
                                        {"scale", Type::numbers, false, nullptr, 3},
                                        {"translation", Type::numbers, false, nullptr, 3},
                                        {"weights", Type::numbers},
                                        {"name", Type::label}};
constexpr Shape kNode{kNodeProperties};

constexpr Property kSceneProperties[] = {{"nodes", Type::integers}, {"name", Type::label}};
constexpr Shape kScene{kSceneProperties};

constexpr Property kPbrProperties[] = {
    {"baseColorFactor", Type::numbers, false, nullptr, 4},
    {"baseColorTexture", Type::object, false, &kTextureInfo},
    {"metallicFactor", Type::number},
    {"roughnessFactor", Type::number},
    {"metallicRoughnessTexture", Type::object, false, &kTextureInfo}};
constexpr Shape kPbr{kPbrProperties};

constexpr Property kMaterialProperties[] = {
    {"name", Type::label},
    {"pbrMetallicRoughness", Type::object, false, &kPbr},
    {"doubleSided", Type::boolean},
    {"alphaMode", Type::string},
    {"alphaCutoff", Type::number},
    {"emissiveFactor", Type::numbers, false, nullptr, 3},
    {"normalTexture", Type::object, false, &kTextureInfo},
    {"occlusionTexture", Type::object, false, &kTextureInfo},
    {"emissiveTexture", Type::object, false, &kTextureInfo}};
constexpr Shape kMaterial{kMaterialProperties};

constexpr Property kTextureProperties[] = {
    {"sampler", Type::integer}, {"source", Type::integer}, {"name", Type::label}};
constexpr Shape kTexture{kTextureProperties};

constexpr Property kImageProperties[] = {{"uri", Type::string},
                                         {"mimeType", Type::string},
                                         {"bufferView", Type::integer},
                                         {"name", Type::label}};
constexpr Shape kImage{kImageProperties};

constexpr Property kSamplerProperties[] = {{"magFilter", Type::integer},
                                           {"minFilter", Type::integer},
                                           {"wrapS", Type::integer},
                                           {"wrapT", Type::integer},
                                           {"name", Type::label}};
constexpr Shape kSampler{kSamplerProperties};

constexpr Property kPerspectiveProperties[] = {{"yfov", Type::number, true},
                                               {"znear", Type::number, true},
                                               {"zfar", Type::number},
                                               {"aspectRatio", Type::number}};
constexpr Shape kPerspective{kPerspectiveProperties};

constexpr Property kCameraProperties[] = {{"type", Type::string, true},
                                          {"perspective", Type::object, false, &kPerspective},
                                          {"orthographic", Type::object},
                                          {"name", Type::label}};
constexpr Shape kCamera{kCameraProperties};

constexpr Property kRootProperties[] = {{"asset", Type::object, true, &kAsset},
                                        {"scene", Type::integer},
                                        {"scenes", Type::objects, false, &kScene},
                                        {"nodes", Type::objects, false, &kNode},
                                        {"meshes", Type::objects, false, &kMesh},
                                        {"accessors", Type::objects, false, &kAccessor},
                                        {"bufferViews", Type::objects, false, &kBufferView},
                                        {"buffers", Type::objects, false, &kBuffer},
                                        {"materials", Type::objects, false, &kMaterial},
                                        {"textures", Type::objects, false, &kTexture},
                                        {"images", Type::objects, false, &kImage},
                                        {"samplers", Type::objects, false, &kSampler},
                                        {"cameras", Type::objects, false, &kCamera},
                                        {"animations", Type::objects},
                                        {"skins", Type::objects},
                                        {"extensionsUsed", Type::strings},
                                        {"extensionsRequired", Type::strings}};
constexpr Shape kRoot{kRootProperties};

bool is_integer(const JsonValue& v) {
    return v.kind == JsonValue::Kind::number && v.integer && v.number >= 0.0 &&
           v.number <= double(std::numeric_limits<int32_t>::max());
}

bool is_finite_number(const JsonValue& v) {
    return v.kind == JsonValue::Kind::number && std::isfinite(v.number);
}

constexpr const char* kIntegerText = "an integer from 0 to 2147483647";

// What a value is, in the terms of what was expected instead.
std::string describe(const JsonValue& v, const char* wanted) {
    if (v.kind != JsonValue::Kind::number) return json_kind_name(v.kind);
    if (!std::isfinite(v.number)) return "a number out of range";
    if (wanted != kIntegerText) return "a number";
    if (!v.integer) return "a number with a fraction or exponent";
    return "an integer out of range";
}

Status expected(const std::string& path, const char* what, const JsonValue& got) {
    return bad(path + " must be " + what + ", not " + describe(got, what));
}

Status check_object(const JsonValue& object, const Shape& shape, const std::string& path);

Status check_array_items(const JsonValue& v, const Property& p, const std::string& path) {
    if (p.length != 0 && v.array.size() != size_t(p.length))
        return bad(path + " must hold " + std::to_string(p.length) + " numbers, not " +
                   std::to_string(v.array.size()));
    for (size_t i = 0; i < v.array.size(); ++i) {
        const JsonValue& item = v.array[i];
        const std::string item_path = path + "[" + std::to_string(i) + "]";
        switch (p.type) {
            case Type::integers:
                if (!is_integer(item)) return expected(item_path, kIntegerText, item);
                break;
            case Type::numbers:
                if (!is_finite_number(item)) return expected(item_path, "a finite number", item);
                break;
            case Type::strings:
                if (item.kind != JsonValue::Kind::string)
                    return expected(item_path, "a string", item);
                break;
            case Type::objects:
                if (item.kind != JsonValue::Kind::object)
                    return expected(item_path, "an object", item);
                if (p.shape)
                    if (Status s = check_object(item, *p.shape, item_path); !s.ok()) return s;
                break;
            default:
                break;
        }
    }
    return Status::success();
}

Status check_property(const JsonValue& v, const Property& p, const std::string& path) {
    switch (p.type) {
        case Type::integer:
            return is_integer(v) ? Status::success() : expected(path, kIntegerText, v);
        case Type::number:
            return is_finite_number(v) ? Status::success() : expected(path, "a finite number", v);
        case Type::boolean:
            return v.kind == JsonValue::Kind::boolean ? Status::success()
                                                      : expected(path, "true or false", v);
        case Type::string:
            return v.kind == JsonValue::Kind::string ? Status::success()
                                                     : expected(path, "a string", v);
        case Type::label:
            return Status::success();
        case Type::object:
            if (v.kind != JsonValue::Kind::object) return expected(path, "an object", v);
            return p.shape ? check_object(v, *p.shape, path) : Status::success();
        case Type::integer_map:
            if (v.kind != JsonValue::Kind::object) return expected(path, "an object", v);
            for (const auto& [name, member] : v.object)
                if (!is_integer(member)) return expected(path + "." + name, kIntegerText, member);
            return Status::success();
        case Type::integers:
        case Type::numbers:
        case Type::strings:
        case Type::objects:
            if (v.kind != JsonValue::Kind::array) return expected(path, "an array", v);
            return check_array_items(v, p, path);
    }
    return Status::success();
}

Status check_object(const JsonValue& object, const Shape& shape, const std::string& path) {
    for (const Property& p : shape.properties) {
        const std::string property_path =
            path.empty() ? std::string(p.name) : path + "." + std::string(p.name);
        const JsonValue* v = object.find(p.name);
        if (!v) {
            if (p.required) return bad(property_path + " is required but missing");
            continue;
        }
        if (Status s = check_property(*v, p, property_path); !s.ok()) return s;
    }
    return Status::success();
}

// ---- Checks across objects --------------------------------------------------------------

Status check_required_extensions(const JsonValue& root) {
    const JsonValue* required = root.find("extensionsRequired");
    if (!required || required->array.empty()) return Status::success();
    return bad("the file requires the glTF extension " + required->array.front().string +
               ", which is not supported");
}

size_t integer_member(const JsonValue& object, std::string_view name, size_t fallback) {
    const JsonValue* v = object.find(name);
    return v ? size_t(v->number) : fallback;
}

const std::vector<JsonValue>* array_member(const JsonValue& object, std::string_view name) {
    const JsonValue* v = object.find(name);
    return v ? &v->array : nullptr;
}

Status check_image_view(const JsonValue& root, size_t image_index, size_t view_index) {
    const std::string where =
        "image " + std::to_string(image_index) + ": bufferView " + std::to_string(view_index);
    const auto* views = array_member(root, "bufferViews");
    if (!views || view_index >= views->size()) return bad(where + " does not exist");
    const JsonValue& view = (*views)[view_index];
    const size_t buffer_index = integer_member(view, "buffer", 0);
    const auto* buffers = array_member(root, "buffers");
    if (!buffers || buffer_index >= buffers->size())
        return bad(where + ": buffer " + std::to_string(buffer_index) + " does not exist");
    // All three values are below 2^31 (checked above), so the sum cannot overflow.
    const size_t end =
        integer_member(view, "byteOffset", 0) + integer_member(view, "byteLength", 0);
    const size_t buffer_length = integer_member((*buffers)[buffer_index], "byteLength", 0);
    if (end > buffer_length)
        return bad(where + " ends at byte " + std::to_string(end) + ", past the end of buffer " +
                   std::to_string(buffer_index) + " (" + std::to_string(buffer_length) + " bytes)");
    return Status::success();
}

// The spec's range (tinygltf takes 0 as "tightly packed", which the spec writes by leaving it out).
Status check_byte_strides(const JsonValue& root) {
    const auto* views = array_member(root, "bufferViews");
    if (!views) return Status::success();
    for (size_t i = 0; i < views->size(); ++i)
        if (const JsonValue* stride = (*views)[i].find("byteStride"))
            if (stride->number < 4 || stride->number > 252 || size_t(stride->number) % 4 != 0)
                return bad("bufferViews[" + std::to_string(i) +
                           "].byteStride must be a multiple of 4 from 4 to 252, not " +
                           std::to_string(size_t(stride->number)));
    return Status::success();
}

Status check_image_views(const JsonValue& root) {
    const auto* images = array_member(root, "images");
    if (!images) return Status::success();
    for (size_t i = 0; i < images->size(); ++i)
        if (const JsonValue* view = (*images)[i].find("bufferView"))
            if (Status s = check_image_view(root, i, size_t(view->number)); !s.ok()) return s;
    return Status::success();
}

}  // namespace

bool has_glb_magic(std::span<const uint8_t> file) {
    return file.size() >= 4 && std::memcmp(file.data(), "glTF", 4) == 0;
}

Result<GlbChunks> split_glb(std::span<const uint8_t> file) {
    if (file.size() < 12)
        return bad("truncated binary glTF: " + std::to_string(file.size()) +
                   " bytes, the header alone has 12");
    const uint32_t version = read_u32_le(file, 4);
    if (version != 2)
        return bad("binary glTF version " + std::to_string(version) + " (expected 2)");
    const uint64_t length = read_u32_le(file, 8);
    if (length > file.size())
        return bad("truncated binary glTF: the header says " + std::to_string(length) +
                   " bytes, the file has " + std::to_string(file.size()));
    if (length < 20) return bad("binary glTF without a JSON chunk");

    const uint64_t json_length = read_u32_le(file, 12);
    if (read_u32_le(file, 16) != kChunkJson) return bad("the first GLB chunk is not JSON");
    if (json_length == 0 || 20 + json_length > length)
        return bad("the GLB JSON chunk (" + std::to_string(json_length) +
                   " bytes) does not fit in the file");
    GlbChunks chunks;
    chunks.json = std::string_view(reinterpret_cast<const char*>(file.data()) + 20, json_length);

    // tinygltf reads the BIN chunk header right after the JSON bytes and insists on these
    // rules, so the same ones are checked here, with the chunk header counted in the bound.
    const uint64_t bin_header = 20 + json_length;
    if (bin_header == length) return chunks;
    if (bin_header + 12 > length) return bad("truncated GLB BIN chunk");
    const uint64_t bin_length = read_u32_le(file, size_t(bin_header));
    if (read_u32_le(file, size_t(bin_header) + 4) != kChunkBin)
        return bad("the second GLB chunk is not BIN");
    if (bin_length < 4 || bin_length % 4 != 0)
        return bad("the GLB BIN chunk length " + std::to_string(bin_length) +
                   " is not a positive multiple of 4");
    if (bin_header + 8 + bin_length > length)
        return bad("the GLB BIN chunk (" + std::to_string(bin_length) +
                   " bytes) reaches past the end of the file");
    chunks.bin = file.subspan(size_t(bin_header) + 8, size_t(bin_length));
    return chunks;
}

// Before the schema: a glTF 1.0 file fails it everywhere, and should hear why.
Status check_version(const JsonValue& root) {
    const JsonValue* asset = root.find("asset");
    const JsonValue* version = asset ? asset->find("version") : nullptr;
    if (!version || version->kind != JsonValue::Kind::string) return Status::success();
    const std::string& v = version->string;
    if (v.rfind("2.", 0) == 0 && v.size() > 2) return Status::success();
    return bad("glTF " + v.substr(0, 32) +
               " is not supported (asset.version); only glTF 2.0 is read");
}

Status check_gltf_json(const JsonValue& root) {
    if (root.kind != JsonValue::Kind::object) return bad("the JSON root is not an object");
    if (Status s = check_version(root); !s.ok()) return s;
    if (Status s = check_object(root, kRoot, ""); !s.ok()) return s;
    if (Status s = check_required_extensions(root); !s.ok()) return s;
    if (Status s = check_byte_strides(root); !s.ok()) return s;
    return check_image_views(root);
}

}  // namespace tessera::scene::gltf
