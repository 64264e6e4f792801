// A glTF scene that names eight images of 8192x8192 (2 GB of pixels) from a few files: eight
// triangles, each with its own material and texture, every texture's file holding `png`. For
// the memory budget tests: `png` a header alone (refused from the header), or a real flat image.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace tessera::scene_test {

inline std::filesystem::path write_eight_images_scene(const std::filesystem::path& dir,
                                                      const std::vector<uint8_t>& png) {
    const auto write = [](const std::filesystem::path& path, const void* data, size_t size) {
        std::ofstream(path, std::ios::binary)
            .write(static_cast<const char*>(data), std::streamsize(size));
    };
    const float data[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1};  // positions, uvs
    write(dir / "b.bin", data, sizeof data);
    std::string images, textures, materials, primitives;
    for (int i = 0; i < 8; ++i) {
        const std::string name = "big" + std::to_string(i) + ".png";
        write(dir / name, png.data(), png.size());
        const std::string sep = i ? ", " : "";
        images += sep + R"({"uri": ")" + name + "\"}";
        textures += sep + R"({"source": )" + std::to_string(i) + "}";
        materials += sep + R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": )" +
                     std::to_string(i) + "}}}";
        primitives += sep + R"({"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": )" +
                      std::to_string(i) + "}";
    }
    const std::string json = R"({"asset": {"version": "2.0"},
      "buffers": [{"uri": "b.bin", "byteLength": 60}],
      "bufferViews": [{"buffer": 0, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                     "min": [0, 0, 0], "max": [1, 1, 0]},
                    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}],
      "images": [)" + images +
                             R"(], "textures": [)" + textures + R"(],
      "materials": [)" + materials +
                             R"(],
      "meshes": [{"primitives": [)" +
                             primitives + R"(]}],
      "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
    write(dir / "big.gltf", json.data(), json.size());
    return dir / "big.gltf";
}

}  // namespace tessera::scene_test
