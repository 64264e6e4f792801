// Warnings from loading fit a terminal whatever the file holds (issue 16: a 10 MB material name
// became a 10 MB warning line), and what a loader ignores is said.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gltf_writer.h"
#include "scene/scene.h"
#include "scene/scene_io.h"

namespace tessera::scene {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::path(TESSERA_TEST_TMPDIR) / "warnings" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(LoadWarnings, AHugeNameMakesAShortLine) {
    const fs::path dir = scratch("huge_name");
    const std::string name(10 << 20, 'm');
    write_text(dir / "m.mtl", "newmtl known\nKd 1 1 1\n");
    write_text(dir / "a.obj", "mtllib m.mtl\n" + kTriangle + "usemtl " + name + "\nf 1 2 3\n");
    Result<Scene> scene = load_obj((dir / "a.obj").string());
    ASSERT_TRUE(scene.ok()) << scene.status().message().substr(0, 300);
    ASSERT_FALSE(scene->warnings.empty());
    for (const std::string& w : scene->warnings) {
        EXPECT_LE(w.size(), 512u) << w.substr(0, 100);
        EXPECT_EQ(w.find('\n'), std::string::npos);
    }
    bool said_length = false;
    for (const std::string& w : scene->warnings)
        said_length = said_length || w.find(" bytes in all)") != std::string::npos;
    EXPECT_TRUE(said_length);
}

TEST(LoadWarnings, AMillionWarningsAreAHundredLines) {
    const fs::path dir = scratch("many");
    std::string obj = "mtllib m.mtl\n" + kTriangle;
    for (int i = 0; i < 3000; ++i) obj += "usemtl unknown" + std::to_string(i) + "\nf 1 2 3\n";
    write_text(dir / "m.mtl", "newmtl known\nKd 1 1 1\n");
    write_text(dir / "a.obj", obj);
    Result<Scene> scene = load_obj((dir / "a.obj").string());
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    ASSERT_EQ(scene->warnings.size(), 100u);
    EXPECT_NE(scene->warnings.back().find("more warnings"), std::string::npos)
        << scene->warnings.back();
}

TEST(LoadWarnings, CutsKeepCharactersWhole) {
    std::vector<std::string> w = {std::string(470, 'a') + std::string(200, '\xc3')};
    for (size_t i = 470; i < w[0].size(); i += 2) w[0][i + 1] = '\xa9';  // "é" repeated
    tidy_warnings(w);
    ASSERT_EQ(w.size(), 1u);
    const std::string kept = w[0].substr(0, w[0].find("..."));
    EXPECT_EQ(kept.size() % 2, 0u);  // 470 'a' and whole two-byte characters
}

// Skins and morph targets are not drawn; the loader says so instead of ignoring them silently.
TEST(LoadWarnings, SkinsAndMorphTargetsAreNamed) {
    const fs::path dir = scratch("skins");
    gltf_test::Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});  // positions, one target
    gltf_test::write_bytes(dir / "b.bin", bin.bytes);
    write_text(dir / "s.gltf", R"({"asset": {"version": "2.0"},
      "buffers": [{"uri": "b.bin", "byteLength": 72}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                     "min": [0, 0, 0], "max": [1, 1, 0]},
                    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3",
                     "min": [0, 0, 0], "max": [0, 0, 0]}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 1}]}]}],
      "nodes": [{"mesh": 0, "skin": 0}, {}],
      "skins": [{"joints": [1]}],
      "scenes": [{"nodes": [0, 1]}], "scene": 0})");
    Result<Scene> scene = load_gltf((dir / "s.gltf").string());
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    std::string all;
    for (const std::string& w : scene->warnings) all += w + "\n";
    EXPECT_NE(all.find("1 skin(s) ignored: skinned meshes are drawn in their bind pose"),
              std::string::npos)
        << all;
    EXPECT_NE(all.find("morph targets ignored on 1 primitive(s)"), std::string::npos) << all;
}

}  // namespace
}  // namespace tessera::scene
