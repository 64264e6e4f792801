// load_gltf on broken files: each must fail with a one-line Status that names the file (and
// must not crash, hang or read out of bounds: these tests also run under ASan and UBSan).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gltf_writer.h"
#include "scene/scene_io.h"

namespace tessera::scene {
namespace {

using namespace gltf_test;

// A valid textured triangle: external .bin and .png, one material, one node.
const char* kBaseJson = R"({"asset": {"version": "2.0"},
  "buffers": [{"uri": "base.bin", "byteLength": 68}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 60},
                  {"buffer": 0, "byteOffset": 60, "byteLength": 6}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3, "type": "VEC2"},
    {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
  "images": [{"uri": "tex.png"}],
  "textures": [{"source": 0}],
  "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2,
                              "material": 0}]}],
  "nodes": [{"mesh": 0}],
  "scenes": [{"nodes": [0]}]})";

Bin base_bin(float position_4 = 0.0f, float uv_3 = 0.0f, uint16_t index_2 = 2) {
    Bin bin;
    bin.floats({0, 0, 0, 1, position_4, 0, 0, 1, 0});
    bin.floats({0, 0, 1, uv_3, 0, 1});
    bin.u16s({0, 1, index_2});
    bin.align4();
    return bin;
}

// Writes the base files into `dir` once per test.
void write_base_files(const fs::path& dir) {
    write_bytes(dir / "base.bin", base_bin().bytes);
    write_bytes(dir / "tex.png", test_png(2, 2));
    write_text(dir / "notimage.png", "plain text, not an image\n");
    write_text(dir / "empty.png", "");
    write_text(dir / "base.gltf", kBaseJson);
}

void expect_failure(const fs::path& path, std::optional<ErrorCode> code = std::nullopt,
                    const std::string& phrase = "") {
    const Result<Scene> scene = load_gltf(path.string());
    ASSERT_FALSE(scene.ok()) << path << " loaded";
    const std::string& message = scene.status().message();
    EXPECT_NE(message.find(path.filename().string()), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    if (code) {
        EXPECT_EQ(scene.status().code(), *code) << message;
    }
    if (!phrase.empty()) {
        EXPECT_NE(message.find(phrase), std::string::npos) << message;
    }
    std::printf("  %s\n", message.c_str());
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
    return text;
}

struct Mutation {
    const char* name;
    std::vector<std::pair<std::string, std::string>> edits;  // first occurrence of each
    std::optional<ErrorCode> code;
    const char* phrase;
};

const ErrorCode kBad = ErrorCode::bad_format;
const ErrorCode kIo = ErrorCode::io_error;

const std::vector<Mutation>& mutations() {
    static const std::vector<Mutation> all = {
        {"accessors_not_array",
         {{"\"accessors\": [", "\"accessors\": 5, \"x\": ["}},
         kBad,
         "accessors must be an array"},
        {"count_string", {{"\"count\": 3", "\"count\": \"x\""}}, kBad, "count"},
        {"bufferview_string",
         {{"{\"bufferView\": 0,", "{\"bufferView\": \"a\","}},
         kBad,
         "bufferView"},
        {"scene_string", {{"\"asset\"", "\"scene\": \"hello\", \"asset\""}}, kBad, "scene"},
        {"matrix_short",
         {{"{\"mesh\": 0}", "{\"mesh\": 0, \"matrix\": [1, 0, 0]}"}},
         kBad,
         "matrix"},
        {"children_string",
         {{"{\"mesh\": 0}", "{\"mesh\": 0, \"children\": \"x\"}"}},
         kBad,
         "children"},
        {"attributes_array",
         {{"\"attributes\": {\"POSITION\": 0, \"TEXCOORD_0\": 1}", "\"attributes\": [0, 1]"}},
         kBad,
         "attributes"},
        {"attributes_missing",
         {{"\"attributes\": {\"POSITION\": 0, \"TEXCOORD_0\": 1},", ""}},
         kBad,
         "attributes"},
        {"negative_offset", {{"\"byteOffset\": 36", "\"byteOffset\": -36"}}, kBad, "byteOffset"},
        {"fractional_index", {{"\"indices\": 2", "\"indices\": 2.5"}}, kBad, "indices"},
        {"translation_overflow",
         {{"{\"mesh\": 0}", "{\"mesh\": 0, \"translation\": [1e999, 0, 0]}"}},
         kBad,
         "translation"},
        {"translation_beyond_float",
         {{"{\"mesh\": 0}", "{\"mesh\": 0, \"translation\": [1e300, 0, 0]}"}},
         kBad,
         "translation"},
        {"factor_beyond_float",
         {{"{\"baseColorTexture\"", "{\"baseColorFactor\": [1, 1, 1e60, 1], \"baseColorTexture\""}},
         kBad,
         "baseColorFactor"},
        {"accessor_past_view",
         {{"\"count\": 3, \"type\": \"VEC2\"", "\"count\": 4, \"type\": \"VEC2\""}},
         kBad,
         "reads past the end of bufferView 0"},
        {"view_past_buffer",
         {{"\"byteOffset\": 60, \"byteLength\": 6", "\"byteOffset\": 64, \"byteLength\": 6"}},
         kBad,
         "past the end of buffer 0"},
        {"missing_bin", {{"base.bin", "nothere.bin"}}, kIo, "nothere.bin"},
        {"missing_image", {{"tex.png", "nothere.png"}}, kIo, "nothere.png"},
        {"text_as_image", {{"tex.png", "notimage.png"}}, kBad, "notimage.png"},
        {"empty_image_file", {{"tex.png", "empty.png"}}, kBad, "empty"},
        {"empty_data_uri_image", {{"tex.png", "data:image/png;base64,"}}, kBad, nullptr},
        {"bad_data_uri_buffer",
         {{"base.bin", "data:application/octet-stream;base64,AAAA"}},
         kBad,
         nullptr},
        {"cycle",
         {{"[{\"mesh\": 0}]", "[{\"mesh\": 0, \"children\": [1]}, {\"children\": [0]}]"}},
         kBad,
         "cycle"},
        {"own_child", {{"[{\"mesh\": 0}]", "[{\"mesh\": 0, \"children\": [0]}]"}}, kBad, "cycle"},
        {"two_parents",
         {{"[{\"mesh\": 0}]", "[{\"mesh\": 0, \"children\": [2]}, {\"children\": [2]}, {}]"}},
         kBad,
         "two parents"},
        {"bad_mesh_index", {{"{\"mesh\": 0}", "{\"mesh\": 7}"}}, kBad, "mesh 7"},
        {"bad_camera_index", {{"{\"mesh\": 0}", "{\"mesh\": 0, \"camera\": 3}"}}, kBad, "camera 3"},
        {"bad_child_index",
         {{"{\"mesh\": 0}", "{\"mesh\": 0, \"children\": [9]}"}},
         kBad,
         "child 9"},
        {"bad_scene_node", {{"[{\"nodes\": [0]}]", "[{\"nodes\": [4]}]"}}, kBad, "node 4"},
        {"scene_lists_child",
         {{"[{\"mesh\": 0}]", "[{\"children\": [1]}, {\"mesh\": 0}]"},
          {"[{\"nodes\": [0]}]", "[{\"nodes\": [0, 1]}]"}},
         kBad,
         "child of node 0"},
        {"bad_default_scene", {{"\"asset\"", "\"scene\": 3, \"asset\""}}, kBad, "scene 3"},
        {"count_2_pow_31",
         {{"\"count\": 3, \"type\": \"VEC2\"", "\"count\": 2147483648, \"type\": \"VEC2\""}},
         kBad,
         "count"},
        {"count_2_pow_31_minus_1",
         {{"\"count\": 3, \"type\": \"VEC2\"", "\"count\": 2147483647, \"type\": \"VEC2\""}},
         kBad,
         "reads past the end"},
        {"huge_count_without_view",
         {{"{\"bufferView\": 0, \"byteOffset\": 36, \"componentType\": 5126, \"count\": 3",
           "{\"componentType\": 5126, \"count\": 2147483647"}},
         kBad,
         "no bufferView"},
        {"required_extension",
         {{"\"asset\"", "\"extensionsRequired\": [\"KHR_draco_mesh_compression\"], \"asset\""}},
         kBad,
         "KHR_draco_mesh_compression"},
        {"zero_quaternion",
         {{"{\"mesh\": 0}", "{\"mesh\": 0, \"rotation\": [0, 0, 0, 0]}"}},
         kBad,
         "quaternion"},
        {"stride_below_element",
         {{"\"byteLength\": 60}", "\"byteLength\": 60, \"byteStride\": 4}"}},
         kBad,
         "byteStride"},
        {"position_vec2",
         {{"\"count\": 3, \"type\": \"VEC3\"", "\"count\": 3, \"type\": \"VEC2\""}},
         kBad,
         "VEC3"},
        {"position_ushort",
         {{"\"componentType\": 5126", "\"componentType\": 5123"}},
         kBad,
         "FLOAT"},
        {"texcoord_not_normalized",
         {{"\"byteOffset\": 36, \"componentType\": 5126",
           "\"byteOffset\": 36, \"componentType\": 5121"}},
         kBad,
         "normalized"},
        {"indices_vec2", {{"\"type\": \"SCALAR\"", "\"type\": \"VEC2\""}}, kBad, "SCALAR"},
        {"indices_float",
         {{"\"componentType\": 5123", "\"componentType\": 5126"}},
         kBad,
         "UNSIGNED"},
        {"bad_material_index", {{"\"material\": 0", "\"material\": 5"}}, kBad, "material 5"},
        {"bad_texture_index", {{"{\"index\": 0}", "{\"index\": 4}"}}, kBad, "texture 4"},
        {"bad_image_index", {{"{\"source\": 0}", "{\"source\": 3}"}}, kBad, "image 3"},
        {"bad_sampler_index",
         {{"{\"source\": 0}", "{\"source\": 0, \"sampler\": 2}"}},
         kBad,
         "sampler 2"},
        {"bad_wrap_mode",
         {{"{\"source\": 0}", "{\"source\": 0, \"sampler\": 0}"},
          {"\"textures\"", "\"samplers\": [{\"wrapS\": 1234}], \"textures\""}},
         kBad,
         "1234"},
        {"image_view_past_buffer",
         {{"{\"uri\": \"tex.png\"}", "{\"bufferView\": 1, \"mimeType\": \"image/png\"}"},
          {"\"byteOffset\": 60, \"byteLength\": 6", "\"byteOffset\": 60, \"byteLength\": 600"}},
         kBad,
         "image 0"},
        {"image_view_not_png",
         {{"{\"uri\": \"tex.png\"}", "{\"bufferView\": 1, \"mimeType\": \"image/png\"}"}},
         kBad,
         "not a PNG or JPEG"},
        {"trailing_comma", {{"[{\"mesh\": 0}]", "[{\"mesh\": 0},]"}}, kBad, "JSON"},
        {"gltf_1_0",
         {{"\"asset\": {\"version\": \"2.0\"},", "\"asset\": {\"version\": \"1.0\"},"},
          {"\"meshes\": [", "\"meshes\": {\"m\": 1}, \"unused\": ["}},
         kBad,
         "glTF 1.0 is not supported (asset.version); only glTF 2.0 is read"},
        // Repeated keys: the checks would read the first, tinygltf the last; refused.
        {"repeated_mesh_key",
         {{"{\"mesh\": 0}", "{\"mesh\": 0, \"mesh\": 7}"}},
         kBad,
         "the key \"mesh\" appears twice in one object"},
        {"repeated_required_extension",
         {{"\"asset\": {\"version\": \"2.0\"},",
           "\"asset\": {\"version\": \"2.0\"}, \"extensionsRequired\": [],"
           " \"extensionsRequired\": [\"KHR_draco_mesh_compression\"],"}},
         kBad,
         "appears twice"},
        {"invalid_utf8", {{"{\"mesh\": 0}", "{\"mesh\": 0, \"name\": \"\xff\"}"}}, kBad, nullptr},
        {"missing_asset", {{"\"asset\": {\"version\": \"2.0\"},", ""}}, kBad, "asset"},
        {"missing_position",
         {{"\"attributes\": {\"POSITION\": 0, \"TEXCOORD_0\": 1}",
           "\"attributes\": {\"POSITION\": 9, \"TEXCOORD_0\": 1}"}},
         kBad,
         "accessor 9"},
    };
    return all;
}

TEST(GltfMalformed, TheBaseFileLoads) {
    const fs::path dir = scratch_dir();
    write_base_files(dir);
    const Result<Scene> scene = load_gltf((dir / "base.gltf").string());
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    EXPECT_EQ(scene->images.size(), 1u);
}

// What nothing drawn depends on is no reason to refuse a file (issue 16): an unused bufferView
// past the end of its buffer is a warning, and a name that is not a string is ignored, as
// tinygltf ignores it.
TEST(GltfMalformed, FlawsNothingDrawnDependsOnAreTolerated) {
    const fs::path dir = scratch_dir();
    write_base_files(dir);
    std::string json = replaced(kBaseJson, R"({"buffer": 0, "byteOffset": 60, "byteLength": 6}])",
                                R"({"buffer": 0, "byteOffset": 60, "byteLength": 6},
                  {"buffer": 0, "byteOffset": 50, "byteLength": 600}])");
    json =
        replaced(json, R"("scenes": [{"nodes": [0]}])", R"("scenes": [{"nodes": [0], "name": 7}])");
    json = replaced(json, R"("nodes": [{"mesh": 0}])", R"("nodes": [{"mesh": 0, "name": [1, 2]}])");
    write_text(dir / "tolerated.gltf", json);
    const Result<Scene> scene = load_gltf((dir / "tolerated.gltf").string());
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    std::string warnings;
    for (const std::string& w : scene->warnings) warnings += w + "\n";
    EXPECT_NE(warnings.find("bufferView 2 (bytes 50 + 600) reaches past the end of buffer 0"),
              std::string::npos)
        << warnings;
    // The same view read by the drawn primitive is still an error.
    json = replaced(json, R"("indices": 2)", R"("indices": 3)");
    json =
        replaced(json, R"({"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}])",
                 R"({"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
    {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}])");
    write_text(dir / "used.gltf", json);
    expect_failure(dir / "used.gltf", ErrorCode::bad_format, "bufferView 2");
}

TEST(GltfMalformed, EachMutationOfTheJsonFails) {
    const fs::path dir = scratch_dir();
    write_base_files(dir);
    for (const Mutation& m : mutations()) {
        SCOPED_TRACE(m.name);
        std::string json = kBaseJson;
        for (const auto& [from, to] : m.edits) json = replaced(json, from, to);
        const fs::path path = dir / (std::string(m.name) + ".gltf");
        write_text(path, json);
        expect_failure(path, m.code, m.phrase ? m.phrase : "");
    }
}

TEST(GltfMalformed, BadValuesInTheBinaryBuffer) {
    const fs::path dir = scratch_dir();
    write_base_files(dir);
    const auto with_bin = [&](const char* name, const Bin& bin) {
        const std::string bin_name = std::string(name) + ".bin";
        write_bytes(dir / bin_name, bin.bytes);
        const fs::path path = dir / (std::string(name) + ".gltf");
        write_text(path, replaced(kBaseJson, "base.bin", bin_name));
        return path;
    };
    expect_failure(with_bin("nan_position", base_bin(std::nanf(""))), kBad, "NaN");
    expect_failure(with_bin("inf_texcoord", base_bin(0, std::numeric_limits<float>::infinity())),
                   kBad, "infinity");
    expect_failure(with_bin("index_out_of_range", base_bin(0, 0, 3)), kBad, "index 3");
    Bin short_bin = base_bin();
    short_bin.bytes.resize(40);
    expect_failure(with_bin("short_bin", short_bin));
}

TEST(GltfMalformed, EveryTruncationOfAGltfFails) {
    const fs::path dir = scratch_dir();
    write_base_files(dir);
    const std::string json = kBaseJson;
    for (size_t length = 0; length < json.size(); length += 7) {
        const fs::path path = dir / ("truncated_" + std::to_string(length) + ".gltf");
        write_text(path, json.substr(0, length));
        const Result<Scene> scene = load_gltf(path.string());
        ASSERT_FALSE(scene.ok()) << length;
        EXPECT_NE(scene.status().message().find(path.filename().string()), std::string::npos);
    }
}

// The base triangle as a GLB with its texture in a bufferView.
std::vector<uint8_t> base_glb() {
    Bin bin = base_bin();
    const std::vector<uint8_t> png = test_png(2, 2);
    bin.bytes.insert(bin.bytes.end(), png.begin(), png.end());  // at 68
    std::string json = replaced(kBaseJson, "\"uri\": \"base.bin\", ", "");
    json = replaced(json, "\"byteLength\": 68", "\"byteLength\": " + std::to_string(bin.size()));
    json = replaced(json, "{\"uri\": \"tex.png\"}",
                    "{\"bufferView\": 2, \"mimeType\": \"image/png\"}");
    json = replaced(json, "\"byteLength\": 6}]",
                    "\"byteLength\": 6}, {\"buffer\": 0, \"byteOffset\": 68, \"byteLength\": " +
                        std::to_string(png.size()) + "}]");
    return make_glb(json, bin.bytes);
}

TEST(GltfMalformed, TheBaseGlbLoads) {
    const fs::path dir = scratch_dir();
    write_bytes(dir / "base.glb", base_glb());
    const Result<Scene> scene = load_gltf((dir / "base.glb").string());
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    EXPECT_EQ(scene->images.size(), 1u);
}

TEST(GltfMalformed, EveryTruncationOfAGlbFails) {
    const fs::path dir = scratch_dir();
    const std::vector<uint8_t> glb = base_glb();
    for (size_t length = 0; length < glb.size(); ++length) {
        const fs::path path = dir / ("truncated_" + std::to_string(length) + ".glb");
        write_bytes(path, std::vector<uint8_t>(glb.begin(), glb.begin() + std::ptrdiff_t(length)));
        const Result<Scene> scene = load_gltf(path.string());
        ASSERT_FALSE(scene.ok()) << length;
        EXPECT_NE(scene.status().message().find(path.filename().string()), std::string::npos);
    }
}

void put_u32(std::vector<uint8_t>& bytes, size_t offset, uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes[offset + size_t(i)] = uint8_t(v >> (8 * i));
}

uint32_t get_u32(const std::vector<uint8_t>& bytes, size_t offset) {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = v << 8 | bytes[offset + size_t(i)];
    return v;
}

TEST(GltfMalformed, BrokenGlbContainers) {
    const fs::path dir = scratch_dir();
    const std::vector<uint8_t> glb = base_glb();
    const size_t bin_header = 20 + get_u32(glb, 12);
    const auto variant = [&](const char* name, size_t offset, uint32_t value) {
        std::vector<uint8_t> bytes = glb;
        put_u32(bytes, offset, value);
        const fs::path path = dir / name;
        write_bytes(path, bytes);
        return path;
    };
    expect_failure(variant("version1.glb", 4, 1), kBad, "version");
    expect_failure(variant("length_too_big.glb", 8, uint32_t(glb.size() + 4)), kBad);
    expect_failure(variant("json_too_long.glb", 12, uint32_t(glb.size())), kBad, "JSON chunk");
    expect_failure(variant("not_json.glb", 16, 0x12345678), kBad, "JSON");
    expect_failure(variant("not_bin.glb", bin_header + 4, 0x12345678), kBad, "BIN");
    // A BIN chunk that claims the 8 bytes of its own header beyond the end of the file:
    // tinygltf 2.7.0 accepts it and copies past the end of its input.
    const uint32_t bin_length = get_u32(glb, bin_header);
    expect_failure(variant("bin_overclaims.glb", bin_header, bin_length + 8), kBad, "BIN");
    expect_failure(variant("bin_overclaims4.glb", bin_header, bin_length + 4), kBad, "BIN");
    // A .glb that is neither binary nor JSON.
    write_text(dir / "text.glb", "hello");
    expect_failure(dir / "text.glb", kBad, "glTF");
    write_text(dir / "empty.glb", "");
    expect_failure(dir / "empty.glb", kBad);
}

TEST(GltfMalformed, MissingFileIsAnIoError) {
    const fs::path dir = scratch_dir();
    expect_failure(dir / "does-not-exist.gltf", kIo);
    expect_failure(dir / "does-not-exist.glb", kIo);
}

TEST(GltfMalformed, DeeplyNestedExtrasDoNotOverflowTheStack) {
    const fs::path dir = scratch_dir();
    write_base_files(dir);
    const size_t depth = 200000;
    std::string json = kBaseJson;
    json.insert(1, "\"extras\": " + std::string(depth, '[') + std::string(depth, ']') + ", ");
    write_text(dir / "deep.gltf", json);
    expect_failure(dir / "deep.gltf", kBad, "nest");
    // Moderate nesting (a real file's extras) is fine.
    std::string moderate = kBaseJson;
    moderate.insert(1, "\"extras\": " + std::string(40, '[') + std::string(40, ']') + ", ");
    write_text(dir / "moderate.gltf", moderate);
    EXPECT_TRUE(load_gltf((dir / "moderate.gltf").string()).ok());
}

// JSON errors come from nlohmann's parser (the one tinygltf uses), with the line and column,
// and never quote more than a few bytes of the file, nor any byte that is not printable ASCII.
TEST(GltfMalformed, JsonErrorsAreShortAndPrintable) {
    const fs::path dir = scratch_dir();
    write_base_files(dir);
    std::string json = kBaseJson;
    json.insert(1, "\"extras\": \"" + std::string(100000, 'a') + "\x01\x1b[31m\xff\", ");
    write_text(dir / "long_bad_string.gltf", json);
    const Result<Scene> r = load_gltf((dir / "long_bad_string.gltf").string());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), kBad);
    const std::string& m = r.status().message();
    EXPECT_LT(m.size(), 400u) << m.substr(0, 400);
    EXPECT_NE(m.find("JSON syntax error at line 1, column "), std::string::npos) << m;
    for (char c : m) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << int(uint8_t(c));
    // A number beyond double is an error, not an infinity.
    std::string overflow = kBaseJson;
    overflow.insert(1, "\"extras\": [1e999], ");
    write_text(dir / "overflow.gltf", overflow);
    expect_failure(dir / "overflow.gltf", kBad, "number overflow");
}

TEST(GltfMalformed, RootIsNotAnObject) {
    const fs::path dir = scratch_dir();
    write_text(dir / "array.gltf", "[1, 2, 3]");
    expect_failure(dir / "array.gltf", kBad, "object");
    write_text(dir / "number.gltf", "42");
    expect_failure(dir / "number.gltf", kBad);
}

// ---- Broken sample files of Debian's assimp-testmodels ----------------------------------

const fs::path kSamples = "/usr/share/assimp/models/glTF2";

TEST(GltfMalformed, AssimpBrokenSamples) {
    if (!fs::exists(kSamples / "IndexOutOfRange"))
        GTEST_SKIP() << kSamples << " is missing (package assimp-testmodels)";
    expect_failure(kSamples / "IndexOutOfRange/IndexOutOfRange.gltf", kBad, "index");
    expect_failure(kSamples / "IndexOutOfRange/AllIndicesOutOfRange.gltf", kBad, "index");
    expect_failure(kSamples / "MissingBin/BoxTextured.gltf", kIo, "BoxTextured0.bin");
    expect_failure(kSamples / "RecursiveNodes/RecursiveNodes.gltf", kBad, "cycle");
    expect_failure(kSamples / "SchemaFailures/sceneWrongType.gltf", kBad, "scene");
    expect_failure(kSamples / "draco/2CylinderEngine.gltf", kBad, "KHR_draco_mesh_compression");
    expect_failure(kSamples / "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", kBad,
                   "infinity");
    expect_failure(kSamples / "wrongTypes/badArray.gltf", kBad, "primitives");
    expect_failure(kSamples / "wrongTypes/badNumber.gltf", kBad, "normalTexture");
    expect_failure(kSamples / "wrongTypes/badObject.gltf", kBad, "pbrMetallicRoughness");
    expect_failure(kSamples / "wrongTypes/badUint.gltf", kBad, "index");
    // Flaws in what nothing drawn uses: the broken bufferViews of IncorrectVertexArrays feed
    // accessors no primitive reads (warned about), badString's non-string is a name (ignored,
    // as tinygltf ignores it).
    const Result<Scene> cube = load_gltf((kSamples / "IncorrectVertexArrays/Cube.gltf").string());
    ASSERT_TRUE(cube.ok()) << cube.status().message();
    ASSERT_FALSE(cube->warnings.empty());
    EXPECT_NE(cube->warnings.front().find("bufferView 2 (bytes 504 + 432) reaches past the end"),
              std::string::npos)
        << cube->warnings.front();
    const Result<Scene> bad_name = load_gltf((kSamples / "wrongTypes/badString.gltf").string());
    EXPECT_TRUE(bad_name.ok()) << bad_name.status().message();
    // An extension object of the wrong type in an extension that is only used, not required:
    // ignored like the extension itself.
    const Result<Scene> bad_extension =
        load_gltf((kSamples / "wrongTypes/badExtension.gltf").string());
    ASSERT_TRUE(bad_extension.ok()) << bad_extension.status().message();
}

}  // namespace
}  // namespace tessera::scene
