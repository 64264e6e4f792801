// load_gltf on files written by the tests (every accessor layout, primitive mode, node and
// material feature of the contract) and on the glTF sample models shipped by Debian.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gltf_writer.h"
#include "io/jpeg_writer.h"
#include "scene/scene_io.h"

namespace tessera::scene {
namespace {

using namespace gltf_test;

Scene load_ok(const fs::path& path) {
    Result<Scene> scene = load_gltf(path.string());
    EXPECT_TRUE(scene.ok()) << scene.status().message();
    return scene.ok() ? std::move(scene).value() : Scene{};
}

void expect_vec3s(const std::vector<vec3>& got, const std::vector<vec3>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].x, want[i].x) << i;
        EXPECT_EQ(got[i].y, want[i].y) << i;
        EXPECT_EQ(got[i].z, want[i].z) << i;
    }
}

void expect_vec2s(const std::vector<vec2>& got, const std::vector<vec2>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].x, want[i].x) << i;
        EXPECT_EQ(got[i].y, want[i].y) << i;
    }
}

void expect_vec4s(const std::vector<vec4>& got, const std::vector<vec4>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); ++i)
        for (int c = 0; c < 4; ++c) EXPECT_EQ(got[i][c], want[i][c]) << i << " " << c;
}

void expect_matrix_near(const mat4& got, const float (&want)[16], float tolerance) {
    for (int i = 0; i < 16; ++i) EXPECT_NEAR(got.col[i / 4][i % 4], want[i], tolerance) << i;
}

bool any_warning_contains(const Scene& scene, const std::string& text) {
    for (const std::string& w : scene.warnings)
        if (w.find(text) != std::string::npos) return true;
    return false;
}

// The triangle of several tests: three positions, normals, uvs, RGBA colours, u16 indices.
Bin triangle_bin() {
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0});                  // 0: positions
    bin.floats({0, 0, 1, 0, 0, 1, 0, 0, 1});                  // 36: normals
    bin.floats({0, 0, 1, 0, 0, 1});                           // 72: uvs
    bin.floats({1, 0, 0, 1, 0, 1, 0, 0.5f, 0, 0, 1, 0.25f});  // 96: colours
    bin.u16s({0, 1, 2});                                      // 144: indices
    bin.align4();
    return bin;
}

const char* kTriangleJson = R"({
  "asset": {"version": "2.0"},
  "buffers": [{"uri": "@URI@", "byteLength": @LEN@}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 144},
                  {"buffer": 0, "byteOffset": 144, "byteLength": 6}],
  "accessors": [
    {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 0, "byteOffset": 72, "componentType": 5126, "count": 3, "type": "VEC2"},
    {"bufferView": 0, "byteOffset": 96, "componentType": 5126, "count": 3, "type": "VEC4"},
    {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
  "meshes": [{"name": "tri", "primitives": [{"attributes":
      {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "COLOR_0": 3}, "indices": 4}]}],
  "nodes": [{"mesh": 0, "name": "n0"}],
  "scenes": [{"nodes": [0]}]
})";

void expect_triangle(const Scene& scene) {
    ASSERT_EQ(scene.meshes.size(), 1u);
    ASSERT_EQ(scene.meshes[0].primitives.size(), 1u);
    EXPECT_EQ(scene.meshes[0].name, "tri");
    const Primitive& p = scene.meshes[0].primitives[0];
    expect_vec3s(p.positions, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    expect_vec3s(p.normals, {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
    expect_vec2s(p.uvs, {{0, 0}, {1, 0}, {0, 1}});
    expect_vec4s(p.colors, {{1, 0, 0, 1}, {0, 1, 0, 0.5f}, {0, 0, 1, 0.25f}});
    EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(p.material, -1);
    ASSERT_EQ(scene.instances.size(), 1u);
    EXPECT_EQ(scene.instances[0].mesh, 0);
    EXPECT_EQ(scene.instances[0].name, "n0");
    EXPECT_FALSE(scene.camera.has_value());
}

TEST(GltfLoad, FloatAttributesFromAnExternalBin) {
    const fs::path dir = scratch_dir();
    const Bin bin = triangle_bin();
    write_bytes(dir / "tri.bin", bin.bytes);
    write_text(dir / "tri.gltf",
               substitute(substitute(kTriangleJson, "URI", "tri.bin"), "LEN", bin.size()));
    expect_triangle(load_ok(dir / "tri.gltf"));
}

TEST(GltfLoad, Base64DataUriBuffer) {
    const fs::path dir = scratch_dir();
    const Bin bin = triangle_bin();
    write_text(dir / "tri.gltf", substitute(substitute(kTriangleJson, "URI", data_uri(bin.bytes)),
                                            "LEN", bin.size()));
    expect_triangle(load_ok(dir / "tri.gltf"));
}

TEST(GltfLoad, GlbIsDetectedByItsMagicNotItsExtension) {
    const fs::path dir = scratch_dir();
    const Bin bin = triangle_bin();
    std::string json = substitute(kTriangleJson, "LEN", bin.size());
    const std::string marker = "\"uri\": \"@URI@\", ";  // the GLB buffer has no uri
    json.erase(json.find(marker), marker.size());
    const std::vector<uint8_t> glb = make_glb(json, bin.bytes);
    write_bytes(dir / "tri.glb", glb);
    write_bytes(dir / "actually-binary.gltf", glb);
    expect_triangle(load_ok(dir / "tri.glb"));
    expect_triangle(load_ok(dir / "actually-binary.gltf"));
}

TEST(GltfLoad, NormalizedIntegerTexcoordsAndColours) {
    const fs::path dir = scratch_dir();
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0});  // 0: positions
    // 36: u8 uvs and u8 RGB colours, one vertex per 4 bytes (the spec's vertex alignment).
    bin.u8s({0, 255, 0, 0, 51, 102, 0, 0, 255, 0, 0, 0});
    bin.u8s({255, 0, 0, 0, 0, 255, 0, 0, 0, 0, 255, 0});                 // 48
    bin.u16s({0, 65535, 13107, 26214, 65535, 0});                        // 60: u16 uvs
    bin.u16s({65535, 0, 0, 65535, 0, 65535, 0, 32768, 0, 0, 65535, 0});  // 72: u16 RGBA
    write_bytes(dir / "n.bin", bin.bytes);
    write_text(dir / "n.gltf", substitute(R"({
      "asset": {"version": "2.0"},
      "buffers": [{"uri": "n.bin", "byteLength": @LEN@}],
      "bufferViews": [{"buffer": 0, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 36, "byteLength": 24, "byteStride": 4},
                      {"buffer": 0, "byteOffset": 60, "byteLength": 36}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5121, "normalized": true, "count": 3, "type": "VEC2"},
        {"bufferView": 1, "byteOffset": 12, "componentType": 5121, "normalized": true,
         "count": 3, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5123, "normalized": true, "count": 3, "type": "VEC2"},
        {"bufferView": 2, "byteOffset": 12, "componentType": 5123, "normalized": true,
         "count": 3, "type": "VEC4"}],
      "meshes": [{"primitives": [
        {"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "COLOR_0": 2}},
        {"attributes": {"POSITION": 0, "TEXCOORD_0": 3, "COLOR_0": 4}}]}],
      "nodes": [{"mesh": 0}]
    })",
                                          "LEN", bin.size()));
    const Scene scene = load_ok(dir / "n.gltf");
    ASSERT_EQ(scene.meshes.size(), 1u);
    ASSERT_EQ(scene.meshes[0].primitives.size(), 2u);
    const Primitive& a = scene.meshes[0].primitives[0];
    expect_vec2s(a.uvs, {{0, 1}, {51 / 255.0f, 102 / 255.0f}, {1, 0}});
    expect_vec4s(a.colors, {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}});  // VEC3: alpha 1
    EXPECT_TRUE(a.normals.empty());  // no NORMAL: flat normals later
    const Primitive& b = scene.meshes[0].primitives[1];
    expect_vec2s(b.uvs, {{0, 1}, {13107 / 65535.0f, 26214 / 65535.0f}, {1, 0}});
    expect_vec4s(b.colors, {{1, 0, 0, 1}, {0, 1, 0, 32768 / 65535.0f}, {0, 0, 1, 0}});
    EXPECT_EQ(b.indices, (std::vector<uint32_t>{0, 1, 2}));  // no indices: 0..count-1
}

TEST(GltfLoad, IndexComponentTypes) {
    const fs::path dir = scratch_dir();
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});  // 0: four corners
    bin.u8s({0, 1, 2, 0, 2, 3});                       // 48
    bin.align4();
    bin.u16s({3, 2, 0, 2, 1, 0});  // 56
    bin.u32s({1, 3, 2, 0, 3, 1});  // 68
    write_bytes(dir / "i.bin", bin.bytes);
    write_text(dir / "i.gltf", substitute(R"({
      "asset": {"version": "2.0"},
      "buffers": [{"uri": "i.bin", "byteLength": @LEN@}],
      "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48,
                       "byteLength": 44}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5121, "count": 6, "type": "SCALAR"},
        {"bufferView": 1, "byteOffset": 8, "componentType": 5123, "count": 6, "type": "SCALAR"},
        {"bufferView": 1, "byteOffset": 20, "componentType": 5125, "count": 6, "type": "SCALAR"},
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
      "meshes": [{"primitives": [
        {"attributes": {"POSITION": 0}, "indices": 1},
        {"attributes": {"POSITION": 0}, "indices": 2},
        {"attributes": {"POSITION": 0}, "indices": 3},
        {"attributes": {"POSITION": 4}}]}],
      "nodes": [{"mesh": 0}]
    })",
                                          "LEN", bin.size()));
    const Scene scene = load_ok(dir / "i.gltf");
    ASSERT_EQ(scene.meshes.at(0).primitives.size(), 4u);
    const auto& prims = scene.meshes[0].primitives;
    EXPECT_EQ(prims[0].indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    EXPECT_EQ(prims[1].indices, (std::vector<uint32_t>{3, 2, 0, 2, 1, 0}));
    EXPECT_EQ(prims[2].indices, (std::vector<uint32_t>{1, 3, 2, 0, 3, 1}));
    EXPECT_EQ(prims[3].indices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(prims[3].positions.size(), 3u);
}

TEST(GltfLoad, InterleavedAttributesWithStrideAndOffsets) {
    const fs::path dir = scratch_dir();
    Bin bin;
    bin.pad(8);  // the view starts 8 bytes in
    // position, normal, uv: 32 bytes per vertex
    bin.floats({1, 2, 3, 0, 0, 1, 0.25f, 0.5f});
    bin.floats({4, 5, 6, 0, 1, 0, 0.75f, 1.0f});
    bin.floats({7, 8, 9, 1, 0, 0, 0.125f, 0.0f});
    bin.pad(4);
    bin.u16s({0xBEEF, 2, 1, 0});  // indices from byte 2 of their view
    write_bytes(dir / "s.bin", bin.bytes);
    write_text(dir / "s.gltf", substitute(R"({
      "asset": {"version": "2.0"},
      "buffers": [{"uri": "s.bin", "byteLength": @LEN@}],
      "bufferViews": [{"buffer": 0, "byteOffset": 8, "byteLength": 96, "byteStride": 32},
                      {"buffer": 0, "byteOffset": 108, "byteLength": 8}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 0, "byteOffset": 24, "componentType": 5126, "count": 3, "type": "VEC2"},
        {"bufferView": 1, "byteOffset": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                  "indices": 3}]}],
      "nodes": [{"mesh": 0}]
    })",
                                          "LEN", bin.size()));
    const Scene scene = load_ok(dir / "s.gltf");
    const Primitive& p = scene.meshes.at(0).primitives.at(0);
    expect_vec3s(p.positions, {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}});
    expect_vec3s(p.normals, {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}});
    expect_vec2s(p.uvs, {{0.25f, 0.5f}, {0.75f, 1.0f}, {0.125f, 0.0f}});
    EXPECT_EQ(p.indices, (std::vector<uint32_t>{2, 1, 0}));
}

TEST(GltfLoad, StripsAndFansExpandAsOpenGLDrawsThem) {
    const fs::path dir = scratch_dir();
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0, 1, 2, 0});  // 0: six vertices
    bin.u8s({5, 3, 1, 0, 2});                                            // 72
    bin.u8s({0, 0, 1, 2});                                               // 77
    bin.u8s({0, 1, 2, 3, 4, 5, 0});                                      // 81
    bin.align4();
    write_bytes(dir / "m.bin", bin.bytes);
    write_text(dir / "m.gltf", substitute(R"({
      "asset": {"version": "2.0"},
      "buffers": [{"uri": "m.bin", "byteLength": @LEN@}],
      "bufferViews": [{"buffer": 0, "byteLength": 72}, {"buffer": 0, "byteOffset": 72,
                       "byteLength": 16}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 6, "type": "VEC3"},
        {"bufferView": 0, "componentType": 5126, "count": 5, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5121, "count": 5, "type": "SCALAR"},
        {"bufferView": 1, "byteOffset": 5, "componentType": 5121, "count": 4, "type": "SCALAR"},
        {"bufferView": 1, "byteOffset": 9, "componentType": 5121, "count": 7, "type": "SCALAR"}],
      "meshes": [{"primitives": [
        {"attributes": {"POSITION": 0}, "mode": 5},
        {"attributes": {"POSITION": 1}, "mode": 6},
        {"attributes": {"POSITION": 0}, "mode": 5, "indices": 2},
        {"attributes": {"POSITION": 0}, "mode": 5, "indices": 3},
        {"attributes": {"POSITION": 0}, "mode": 6, "indices": 2},
        {"attributes": {"POSITION": 0}, "mode": 4, "indices": 4}]}],
      "nodes": [{"mesh": 0}]
    })",
                                          "LEN", bin.size()));
    const Scene scene = load_ok(dir / "m.gltf");
    const auto& prims = scene.meshes.at(0).primitives;
    ASSERT_EQ(prims.size(), 6u);
    // Strip triangle i: (i, i+1, i+2) for even i, (i+1, i, i+2) for odd i.
    EXPECT_EQ(prims[0].indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 5}));
    // Fan triangle i: (0, i+1, i+2).
    EXPECT_EQ(prims[1].indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
    EXPECT_EQ(prims[2].indices, (std::vector<uint32_t>{5, 3, 1, 1, 3, 0, 1, 0, 2}));
    // Degenerate triangles are kept: they are counted.
    EXPECT_EQ(prims[3].indices, (std::vector<uint32_t>{0, 0, 1, 1, 0, 2}));
    EXPECT_EQ(prims[4].indices, (std::vector<uint32_t>{5, 3, 1, 5, 1, 0, 5, 0, 2}));
    // TRIANGLES with 7 indices: two triangles, the last index ignored with a warning.
    EXPECT_EQ(prims[5].indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
    EXPECT_TRUE(any_warning_contains(scene, "multiple of 3"));
    for (const Primitive& p : prims) EXPECT_TRUE(p.normals.empty());
}

// Points and lines (render contract v2): LINE_STRIP and LINE_LOOP become line lists, the loop
// closed back to its first vertex; fewer than 2 vertices draw nothing; an odd LINES count loses
// its last index with a warning.
TEST(GltfLoad, PointsAndLinesBecomeLists) {
    const fs::path dir = scratch_dir();
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
    bin.u8s({3, 1, 0, 2});
    write_text(dir / "modes.gltf", substitute(R"({
      "asset": {"version": "2.0"},
      "buffers": [{"uri": "@URI@", "byteLength": 52}],
      "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48,
                       "byteLength": 4}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5121, "count": 4, "type": "SCALAR"},
        {"bufferView": 1, "componentType": 5121, "count": 3, "type": "SCALAR"},
        {"bufferView": 1, "componentType": 5121, "count": 1, "type": "SCALAR"}],
      "meshes": [{"primitives": [
        {"attributes": {"POSITION": 0}, "mode": 0},
        {"attributes": {"POSITION": 0}, "mode": 1},
        {"attributes": {"POSITION": 0}, "mode": 1, "indices": 2},
        {"attributes": {"POSITION": 0}, "mode": 2, "indices": 1},
        {"attributes": {"POSITION": 0}, "mode": 3, "indices": 1},
        {"attributes": {"POSITION": 0}, "mode": 2, "indices": 3},
        {"attributes": {"POSITION": 0}, "mode": 3, "indices": 3},
        {"attributes": {"POSITION": 0}, "indices": 2}]}],
      "nodes": [{"mesh": 0}]
    })",
                                              "URI", data_uri(bin.bytes)));
    const Scene scene = load_ok(dir / "modes.gltf");
    const auto& prims = scene.meshes.at(0).primitives;
    ASSERT_EQ(prims.size(), 8u);
    using V = std::vector<uint32_t>;
    const Topology expected[8] = {Topology::points, Topology::lines,    Topology::lines,
                                  Topology::lines,  Topology::lines,    Topology::lines,
                                  Topology::lines,  Topology::triangles};
    for (size_t i = 0; i < 8; ++i) EXPECT_EQ(prims[i].topology, expected[i]) << i;
    EXPECT_EQ(prims[0].indices, (V{0, 1, 2, 3}));
    EXPECT_EQ(prims[1].indices, (V{0, 1, 2, 3}));
    EXPECT_EQ(prims[2].indices, (V{3, 1}));  // the odd last index dropped
    EXPECT_EQ(prims[3].indices, (V{3, 1, 1, 0, 0, 2, 2, 3}));
    EXPECT_EQ(prims[4].indices, (V{3, 1, 1, 0, 0, 2}));
    EXPECT_EQ(prims[5].indices, V{});  // a loop of one vertex draws nothing
    EXPECT_EQ(prims[6].indices, V{});  // a strip of one vertex too
    EXPECT_EQ(prims[7].indices, (V{3, 1, 0}));
    ASSERT_EQ(scene.warnings.size(), 1u);
    EXPECT_NE(scene.warnings[0].find("multiple of 2"), std::string::npos) << scene.warnings[0];
    EXPECT_EQ(scene.warnings[0].rfind((dir / "modes.gltf").string(), 0), 0u) << scene.warnings[0];
    EXPECT_TRUE(validate(scene).ok());
}

// A one-triangle mesh in a data URI, for the node and scene tests; `rest` holds the nodes,
// scenes and cameras.
std::string one_mesh_file(const std::string& rest) {
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
    return R"({"asset": {"version": "2.0"},
      "buffers": [{"uri": ")" +
           data_uri(bin.bytes) + R"(", "byteLength": 36}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      )" + rest +
           "}";
}

TEST(GltfLoad, NodeMatrixAndTrsGiveTheSameWorldMatrix) {
    const fs::path dir = scratch_dir();
    // Node 0 translates (1, 2, 3); its child node 1 turns 90 degrees about +Z (an unnormalised
    // quaternion) and scales by 2. Node 2 holds T * R * S as a matrix.
    write_text(dir / "h.gltf", one_mesh_file(R"(
      "nodes": [{"translation": [1, 2, 3], "children": [1]},
                {"rotation": [0, 0, 3, 3], "scale": [2, 2, 2], "mesh": 0},
                {"matrix": [0, 2, 0, 0, -2, 0, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1], "mesh": 0}],
      "scenes": [{"nodes": [0, 2]}])"));
    const Scene scene = load_ok(dir / "h.gltf");
    ASSERT_EQ(scene.instances.size(), 2u);
    const float expected[16] = {0, 2, 0, 0, -2, 0, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1};
    expect_matrix_near(scene.instances[0].world, expected, 1e-6f);
    for (int i = 0; i < 16; ++i)  // a root's matrix is kept exactly
        EXPECT_EQ(scene.instances[1].world.col[i / 4][i % 4], expected[i]) << i;
    EXPECT_EQ(scene.meshes.size(), 1u);  // one mesh, converted once
    EXPECT_EQ(scene.instances[0].mesh, 0);
    EXPECT_EQ(scene.instances[1].mesh, 0);
}

TEST(GltfLoad, NegativeScaleKeepsItsMatrixAndWinding) {
    const fs::path dir = scratch_dir();
    write_text(dir / "neg.gltf", one_mesh_file(R"(
      "nodes": [{"scale": [-1, 1, 1], "mesh": 0}], "scenes": [{"nodes": [0]}])"));
    const Scene scene = load_ok(dir / "neg.gltf");
    ASSERT_EQ(scene.instances.size(), 1u);
    const float expected[16] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    expect_matrix_near(scene.instances[0].world, expected, 0.0f);
    EXPECT_EQ(scene.meshes.at(0).primitives.at(0).indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(GltfLoad, FirstPerspectiveCameraInDepthFirstOrder) {
    const fs::path dir = scratch_dir();
    write_text(dir / "cam.gltf", one_mesh_file(R"(
      "cameras": [{"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1,
                   "znear": 0.1, "zfar": 10}},
                  {"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.25,
                   "zfar": 50, "aspectRatio": 2}},
                  {"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.1}}],
      "nodes": [{"camera": 0}, {"translation": [0, 0, 5], "children": [2]},
                {"camera": 1, "translation": [1, 0, 0]}, {"camera": 2}, {"mesh": 0}],
      "scenes": [{"nodes": [0, 1, 3, 4]}])"));
    const Scene scene = load_ok(dir / "cam.gltf");
    ASSERT_TRUE(scene.camera.has_value());
    EXPECT_EQ(scene.camera->yfov_radians, 0.5f);
    EXPECT_EQ(scene.camera->znear, 0.25f);
    ASSERT_TRUE(scene.camera->zfar.has_value());
    EXPECT_EQ(*scene.camera->zfar, 50.0f);
    const float expected[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 5, 1};
    expect_matrix_near(scene.camera->world, expected, 0.0f);

    write_text(dir / "nofar.gltf", one_mesh_file(R"(
      "cameras": [{"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.1}}],
      "nodes": [{"camera": 0}], "scenes": [{"nodes": [0]}])"));
    const Scene no_far = load_ok(dir / "nofar.gltf");
    ASSERT_TRUE(no_far.camera.has_value());
    EXPECT_FALSE(no_far.camera->zfar.has_value());
    EXPECT_EQ(no_far.camera->yfov_radians, 0.9f);
}

TEST(GltfLoad, DefaultSceneThenSceneZeroThenRootNodes) {
    const fs::path dir = scratch_dir();
    const std::string nodes = R"("nodes": [{"name": "n0", "mesh": 0, "children": [2]},
                                           {"name": "n1", "mesh": 0}, {"name": "n2", "mesh": 0}])";
    const auto names = [](const Scene& scene) {
        std::vector<std::string> out;
        for (const Instance& i : scene.instances) out.push_back(i.name);
        return out;
    };
    write_text(
        dir / "default.gltf",
        one_mesh_file(nodes + R"(, "scene": 1, "scenes": [{"nodes": [0]}, {"nodes": [1]}])"));
    EXPECT_EQ(names(load_ok(dir / "default.gltf")), (std::vector<std::string>{"n1"}));
    write_text(dir / "first.gltf",
               one_mesh_file(nodes + R"(, "scenes": [{"nodes": [0]}, {"nodes": [1]}])"));
    EXPECT_EQ(names(load_ok(dir / "first.gltf")), (std::vector<std::string>{"n0", "n2"}));
    // No scenes: every node that is nobody's child, depth first.
    write_text(dir / "roots.gltf", one_mesh_file(nodes));
    EXPECT_EQ(names(load_ok(dir / "roots.gltf")), (std::vector<std::string>{"n0", "n2", "n1"}));
}

TEST(GltfLoad, MeshesAreConvertedOnceInFileOrder) {
    const fs::path dir = scratch_dir();
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
    write_text(dir / "order.gltf", substitute(R"({"asset": {"version": "2.0"},
      "buffers": [{"uri": "@URI@", "byteLength": 36}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
      "meshes": [{"name": "a", "primitives": [{"attributes": {"POSITION": 0}}]},
                 {"name": "unused", "primitives": [{"attributes": {"POSITION": 0}}]},
                 {"name": "c", "primitives": [{"attributes": {"POSITION": 0}}]}],
      "nodes": [{"mesh": 2}, {"mesh": 0}, {"mesh": 2}]})",
                                              "URI", data_uri(bin.bytes)));
    const Scene scene = load_ok(dir / "order.gltf");
    ASSERT_EQ(scene.meshes.size(), 2u);
    EXPECT_EQ(scene.meshes[0].name, "a");
    EXPECT_EQ(scene.meshes[1].name, "c");
    ASSERT_EQ(scene.instances.size(), 3u);
    EXPECT_EQ(scene.instances[0].mesh, 1);
    EXPECT_EQ(scene.instances[1].mesh, 0);
    EXPECT_EQ(scene.instances[2].mesh, 1);
}

// A mesh with one primitive per material (and one without), materials and textures as given.
std::string material_file(const std::string& images_and_more, int primitives) {
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0});  // positions, then uvs at 36
    std::string prims;
    for (int i = 0; i < primitives; ++i)
        prims += R"({"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": )" +
                 std::to_string(i) + "},";
    prims += R"({"attributes": {"POSITION": 0}})";
    return R"({"asset": {"version": "2.0"},
      "buffers": [{"uri": ")" +
           data_uri(bin.bytes) + R"(", "byteLength": 64}],
      "bufferViews": [{"buffer": 0, "byteLength": 64}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3,
                     "type": "VEC2"}],
      "meshes": [{"primitives": [)" +
           prims + R"(]}],
      "nodes": [{"mesh": 0}],
      )" + images_and_more +
           "}";
}

TEST(GltfLoad, MaterialsSamplersAndDoubleSided) {
    const fs::path dir = scratch_dir();
    const std::vector<uint8_t> png = test_png(2, 2);
    write_text(dir / "mat.gltf", material_file(R"(
      "images": [{"uri": ")" + data_uri(png, "image/png") +
                                                   R"("}],
      "samplers": [{"wrapS": 33071, "wrapT": 33648}, {"wrapS": 33648, "wrapT": 10497}],
      "textures": [{"source": 0, "sampler": 0}, {"source": 0}, {"source": 0, "sampler": 1}],
      "materials": [
        {"name": "m0", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1, 0.75],
         "baseColorTexture": {"index": 0}}, "doubleSided": true},
        {"pbrMetallicRoughness": {"baseColorTexture": {"index": 1, "texCoord": 1}}},
        {},
        {"pbrMetallicRoughness": {"baseColorTexture": {"index": 2}}}])",
                                               4));
    const Scene scene = load_ok(dir / "mat.gltf");
    ASSERT_EQ(scene.materials.size(), 4u);
    const Material& m0 = scene.materials[0];
    EXPECT_EQ(m0.name, "m0");
    expect_vec4s({m0.base_color_factor}, {{0.5f, 0.25f, 1, 0.75f}});
    EXPECT_EQ(m0.base_color_image, 0);
    EXPECT_EQ(m0.wrap_u, Wrap::clamp_to_edge);
    EXPECT_EQ(m0.wrap_v, Wrap::mirrored_repeat);
    EXPECT_TRUE(m0.double_sided);
    const Material& m1 = scene.materials[1];  // no sampler: REPEAT
    EXPECT_EQ(m1.base_color_image, 0);
    EXPECT_EQ(m1.wrap_u, Wrap::repeat);
    EXPECT_EQ(m1.wrap_v, Wrap::repeat);
    EXPECT_FALSE(m1.double_sided);
    EXPECT_TRUE(any_warning_contains(scene, "TEXCOORD_1"));
    const Material& m2 = scene.materials[2];
    expect_vec4s({m2.base_color_factor}, {{1, 1, 1, 1}});
    EXPECT_EQ(m2.base_color_image, -1);
    EXPECT_EQ(scene.materials[3].wrap_u, Wrap::mirrored_repeat);
    EXPECT_EQ(scene.materials[3].wrap_v, Wrap::repeat);
    const auto& prims = scene.meshes.at(0).primitives;
    ASSERT_EQ(prims.size(), 5u);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(prims[size_t(i)].material, i);
    EXPECT_EQ(prims[4].material, -1);
    ASSERT_EQ(scene.images.size(), 1u);  // shared by the textures, decoded once
    EXPECT_EQ(scene.images[0].mime_type, "image/png");
    EXPECT_EQ(scene.images[0].encoded, png);
    const ColorImage want = test_pixels(2, 2);
    ASSERT_EQ(scene.images[0].pixels.width(), 2);
    ASSERT_EQ(scene.images[0].pixels.height(), 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) EXPECT_EQ(scene.images[0].pixels.at(x, y), want.at(x, y));
}

// alphaMode and alphaCutoff as glTF defines them; KHR_texture_transform's offset, rotation and
// scale, each with its default when missing; an unknown mode or a texCoord override warns.
TEST(GltfLoad, AlphaModesAndTextureTransforms) {
    const fs::path dir = scratch_dir();
    const std::vector<uint8_t> png = test_png(2, 2);
    write_text(dir / "alpha.gltf", material_file(R"(
      "extensionsUsed": ["KHR_texture_transform"],
      "images": [{"uri": ")" + data_uri(png, "image/png") +
                                                     R"("}],
      "textures": [{"source": 0}],
      "materials": [
        {"alphaMode": "MASK", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0,
         "extensions": {"KHR_texture_transform": {"offset": [0.5, -0.25], "rotation": 1.5,
                                                  "scale": [2, 3]}}}}},
        {"alphaMode": "MASK", "alphaCutoff": 0.125, "pbrMetallicRoughness": {"baseColorTexture":
         {"index": 0, "extensions": {"KHR_texture_transform": {"rotation": 0.25}}}}},
        {"alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0,
         "extensions": {"KHR_texture_transform": {"scale": [4, 5], "texCoord": 1}}}}},
        {"alphaMode": "OPAQUE"},
        {"alphaMode": "SOMETIMES"}])",
                                                 5));
    const Scene scene = load_ok(dir / "alpha.gltf");
    ASSERT_EQ(scene.materials.size(), 5u);
    const Material &m0 = scene.materials[0], &m1 = scene.materials[1], &m2 = scene.materials[2];
    EXPECT_EQ(m0.alpha_mode, AlphaMode::mask);
    EXPECT_EQ(m0.alpha_cutoff, 0.5f);
    ASSERT_TRUE(m0.uv_transform);
    expect_vec2s({m0.uv_transform->offset, m0.uv_transform->scale}, {{0.5f, -0.25f}, {2, 3}});
    EXPECT_EQ(m0.uv_transform->rotation, 1.5f);
    EXPECT_EQ(m1.alpha_cutoff, 0.125f);
    ASSERT_TRUE(m1.uv_transform);
    expect_vec2s({m1.uv_transform->offset, m1.uv_transform->scale}, {{0, 0}, {1, 1}});
    EXPECT_EQ(m1.uv_transform->rotation, 0.25f);
    EXPECT_EQ(m2.alpha_mode, AlphaMode::blend);
    ASSERT_TRUE(m2.uv_transform);
    expect_vec2s({m2.uv_transform->scale}, {{4, 5}});
    EXPECT_TRUE(any_warning_contains(scene, "texCoord other than 0"));
    EXPECT_EQ(scene.materials[3].alpha_mode, AlphaMode::opaque);
    EXPECT_FALSE(scene.materials[3].uv_transform);
    EXPECT_EQ(scene.materials[4].alpha_mode, AlphaMode::opaque);
    EXPECT_TRUE(any_warning_contains(scene, "SOMETIMES"));
    EXPECT_FALSE(any_warning_contains(scene, "extension KHR_texture_transform"));
}

// u' = cos(r) s.x u + sin(r) s.y v + o.x, v' = -sin(r) s.x u + cos(r) s.y v + o.y, in double.
TEST(GltfLoad, TextureTransformFollowsTheExtensionsFormula) {
    const TextureTransform t{{0.25f, -0.5f}, 0.7f, {2.0f, 0.5f}};
    for (const vec2 uv : {vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0.3f, -2.5f)}) {
        const double c = std::cos(0.7), s = std::sin(0.7);
        const vec2 got = t.apply(uv);
        EXPECT_NEAR(got.x, c * 2.0 * uv.x + s * 0.5 * uv.y + 0.25, 1e-6) << uv.x << "," << uv.y;
        EXPECT_NEAR(got.y, -s * 2.0 * uv.x + c * 0.5 * uv.y - 0.5, 1e-6) << uv.x << "," << uv.y;
    }
}

// Malformed transforms are errors naming the material.
TEST(GltfLoad, MalformedTextureTransformsAreErrors) {
    const fs::path dir = scratch_dir();
    const std::vector<uint8_t> png = test_png(2, 2);
    for (const std::string ext : {R"("offset": [1])", R"("scale": "big")", R"("rotation": [1, 2])",
                                  R"("offset": [1, "x"])"}) {
        write_text(dir / "bad.gltf", material_file(R"(
          "images": [{"uri": ")" + data_uri(png, "image/png") +
                                                       R"("}],
          "textures": [{"source": 0}],
          "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0,
             "extensions": {"KHR_texture_transform": {)" +
                                                       ext + "}}}}}]",
                                                   1));
        const Result<Scene> scene = load_gltf((dir / "bad.gltf").string());
        ASSERT_FALSE(scene.ok()) << ext;
        EXPECT_NE(scene.status().message().find("material 0 KHR_texture_transform"),
                  std::string::npos)
            << scene.status().message();
    }
}

TEST(GltfLoad, ExternalJpegTextureAndUnusedBrokenImages) {
    const fs::path dir = scratch_dir();
    std::vector<uint8_t> rgb(4 * 4 * 3, 0);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 17);
    const std::vector<uint8_t> jpeg = testing::encode_jpeg(rgb, 4, 4, 3);
    ASSERT_FALSE(jpeg.empty());
    write_bytes(dir / "tex.jpg", jpeg);
    write_text(dir / "broken.png", "this is not an image");
    write_text(dir / "jpg.gltf", material_file(R"(
      "images": [{"uri": "broken.png"}, {"uri": "missing.png"}, {"uri": "tex.jpg"}],
      "textures": [{"source": 2}, {"source": 0}],
      "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}])",
                                               1));
    const Scene scene = load_ok(dir / "jpg.gltf");
    ASSERT_EQ(scene.images.size(), 1u);
    EXPECT_EQ(scene.images[0].mime_type, "image/jpeg");
    EXPECT_EQ(scene.images[0].encoded, jpeg);
    EXPECT_EQ(scene.images[0].name, "tex.jpg");
    const ColorImage want = io::load_image_from_memory(jpeg.data(), jpeg.size(), "jpeg").value();
    ASSERT_EQ(scene.images[0].pixels.width(), 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) EXPECT_EQ(scene.images[0].pixels.at(x, y), want.at(x, y));
    EXPECT_EQ(scene.materials.at(0).base_color_image, 0);
}

TEST(GltfLoad, GlbWithTextureInABufferView) {
    const fs::path dir = scratch_dir();
    const std::vector<uint8_t> png = test_png(3, 2);
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1});  // positions, uvs at 36
    bin.bytes.insert(bin.bytes.end(), png.begin(), png.end());  // at 60
    const std::string json = substitute(substitute(R"({"asset": {"version": "2.0"},
      "buffers": [{"byteLength": @LEN@}],
      "bufferViews": [{"buffer": 0, "byteLength": 60}, {"buffer": 0, "byteOffset": 60,
                       "byteLength": @PNG@}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3,
                     "type": "VEC2"}],
      "images": [{"bufferView": 1, "mimeType": "image/png", "name": "logo"}],
      "textures": [{"source": 0}],
      "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1},
                                  "material": 0}]}],
      "nodes": [{"mesh": 0}], "scene": 0, "scenes": [{"nodes": [0]}]})",
                                                   "LEN", bin.size()),
                                        "PNG", png.size());
    write_bytes(dir / "tex.glb", make_glb(json, bin.bytes));
    const Scene scene = load_ok(dir / "tex.glb");
    ASSERT_EQ(scene.images.size(), 1u);
    EXPECT_EQ(scene.images[0].name, "logo");
    EXPECT_EQ(scene.images[0].encoded, png);
    const ColorImage want = test_pixels(3, 2);
    ASSERT_EQ(scene.images[0].pixels.width(), 3);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) EXPECT_EQ(scene.images[0].pixels.at(x, y), want.at(x, y));
    expect_vec2s(scene.meshes.at(0).primitives.at(0).uvs, {{0, 0}, {1, 0}, {0, 1}});
}

TEST(GltfLoad, SparseAccessorsAndAccessorsWithoutBufferView) {
    const fs::path dir = scratch_dir();
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});  // 0: base positions
    bin.u16s({1, 3});                                  // 48: sparse indices
    bin.floats({9, 9, 9, 7, 7, 7});                    // 52: sparse values
    bin.u8s({2});                                      // 76
    bin.align4();
    bin.floats({1, 2, 3});  // 80
    write_bytes(dir / "sp.bin", bin.bytes);
    write_text(dir / "sp.gltf", substitute(R"({"asset": {"version": "2.0"},
      "buffers": [{"uri": "sp.bin", "byteLength": @LEN@}],
      "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48,
                       "byteLength": 4}, {"buffer": 0, "byteOffset": 52, "byteLength": 24},
                      {"buffer": 0, "byteOffset": 76, "byteLength": 1},
                      {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
         "sparse": {"count": 2, "indices": {"bufferView": 1, "componentType": 5123},
                    "values": {"bufferView": 2}}},
        {"componentType": 5126, "count": 3, "type": "VEC3",
         "sparse": {"count": 1, "indices": {"bufferView": 3, "componentType": 5121},
                    "values": {"bufferView": 4}}},
        {"componentType": 5126, "count": 3, "type": "VEC3"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 6},
                                 {"attributes": {"POSITION": 1, "NORMAL": 2}}]}],
      "nodes": [{"mesh": 0}]})",
                                           "LEN", bin.size()));
    const Scene scene = load_ok(dir / "sp.gltf");
    const auto& prims = scene.meshes.at(0).primitives;
    ASSERT_EQ(prims.size(), 2u);
    expect_vec3s(prims[0].positions, {{0, 0, 0}, {9, 9, 9}, {0, 1, 0}, {7, 7, 7}});
    expect_vec3s(prims[1].positions, {{0, 0, 0}, {0, 0, 0}, {1, 2, 3}});
    expect_vec3s(prims[1].normals, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}});  // no bufferView: zeros
}

// ---- The sample models of Debian's assimp-testmodels ------------------------------------

const fs::path kSamples = "/usr/share/assimp/models/glTF2";

size_t triangles_drawn(const Scene& scene) {
    size_t n = 0;
    for (const Instance& instance : scene.instances)
        for (const Primitive& p : scene.meshes[size_t(instance.mesh)].primitives)
            n += p.indices.size() / 3;
    return n;
}

#define REQUIRE_SAMPLE(path) \
    if (!fs::exists(path)) GTEST_SKIP() << path << " is missing (package assimp-testmodels)"

TEST(GltfRealFiles, TwoCylinderEngineGlb) {
    const fs::path path = kSamples / "2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
    REQUIRE_SAMPLE(path);
    const Scene scene = load_ok(path);
    const size_t triangles = triangles_drawn(scene);
    std::printf("2CylinderEngine.glb: %zu meshes, %zu instances, %zu triangles\n",
                scene.meshes.size(), scene.instances.size(), triangles);
    // Counted independently (a Python walk of the file's JSON): 75,730 triangles in its 29
    // meshes, each once; 121,496 drawn, as 67 instances use them.
    EXPECT_EQ(scene.meshes.size(), 29u);
    EXPECT_EQ(scene.instances.size(), 67u);
    size_t per_mesh = 0;
    for (const Mesh& mesh : scene.meshes)
        for (const Primitive& p : mesh.primitives) per_mesh += p.indices.size() / 3;
    EXPECT_EQ(per_mesh, 75730u);
    EXPECT_EQ(triangles, 121496u);
}

void expect_textured_box(const Scene& scene) {
    EXPECT_EQ(triangles_drawn(scene), 12u);
    ASSERT_EQ(scene.meshes.size(), 1u);
    const Primitive& p = scene.meshes[0].primitives.at(0);
    EXPECT_EQ(p.positions.size(), 24u);
    EXPECT_EQ(p.normals.size(), 24u);
    EXPECT_EQ(p.uvs.size(), 24u);
    ASSERT_EQ(scene.materials.size(), 1u);
    ASSERT_EQ(scene.images.size(), 1u);
    EXPECT_EQ(scene.images[0].mime_type, "image/png");
    EXPECT_EQ(scene.images[0].pixels.width(), 211);
    EXPECT_EQ(scene.images[0].pixels.height(), 211);
    EXPECT_EQ(scene.materials[0].base_color_image, 0);
}

TEST(GltfRealFiles, BoxTexturedInAllThreeForms) {
    const fs::path gltf = kSamples / "BoxTextured-glTF/BoxTextured.gltf";
    REQUIRE_SAMPLE(gltf);
    expect_textured_box(load_ok(gltf));
    expect_textured_box(load_ok(kSamples / "BoxTextured-glTF-Embedded/BoxTextured.gltf"));
    expect_textured_box(load_ok(kSamples / "BoxTextured-glTF-Binary/BoxTextured.glb"));
}

TEST(GltfRealFiles, SpecValidOddities) {
    REQUIRE_SAMPLE(kSamples / "TestNoRootNode/NoScene.gltf");
    // An asset with no scene, or a scene without nodes, is valid and empty.
    EXPECT_TRUE(load_ok(kSamples / "TestNoRootNode/NoScene.gltf").instances.empty());
    EXPECT_TRUE(load_ok(kSamples / "TestNoRootNode/SceneWithoutNodes.gltf").instances.empty());
    // Zero-length normals are finite: loaded as they are.
    EXPECT_EQ(triangles_drawn(load_ok(kSamples / "BoxBadNormals-glTF-Binary/BoxBadNormals.glb")),
              12u);
    // Cameras.gltf: the perspective camera, not the orthographic one.
    const Scene cameras = load_ok(kSamples / "cameras/Cameras.gltf");
    ASSERT_TRUE(cameras.camera.has_value());
    EXPECT_EQ(cameras.camera->yfov_radians, 0.7f);
    EXPECT_EQ(cameras.camera->zfar.value_or(0.0f), 100.0f);
}

}  // namespace
}  // namespace tessera::scene
