// The scene memory budget (issue 16): sizes, messages, and loads refused from the images'
// headers before anything is decoded.
#include "scene/memory_budget.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "eight_images_scene.h"
#include "scene/scene_io.h"

namespace tessera::scene {
namespace {

namespace fs = std::filesystem;

TEST(MemoryBudget, SizesParseAndPrint) {
    EXPECT_EQ(parse_byte_size("1000000"), 1000000u);
    EXPECT_EQ(parse_byte_size("64K"), 65536u);
    EXPECT_EQ(parse_byte_size("512M"), 512ull << 20);
    EXPECT_EQ(parse_byte_size("2G"), 2ull << 30);
    EXPECT_EQ(parse_byte_size("2GiB"), 2ull << 30);
    EXPECT_EQ(parse_byte_size("1.5g"), 3ull << 29);
    for (const char* bad : {"", "0", "-1G", "2X", "G", "1e30", "nan", "2GB extra"})
        EXPECT_FALSE(parse_byte_size(bad).has_value()) << bad;
    EXPECT_EQ(byte_size_text(100), "100 bytes");
    EXPECT_EQ(byte_size_text(3ull << 29), "1.5 GB");
    EXPECT_EQ(byte_size_text(300ull << 20), "300 MB");
}

TEST(MemoryBudget, ChargesAddUpAndTheMessageHasBothNumbers) {
    MemoryBudget budget(100ull << 20);
    EXPECT_TRUE(budget.charge(60ull << 20, "first").ok());
    const Status s = budget.charge(60ull << 20, "'a.gltf': image 1");
    ASSERT_EQ(s.code(), ErrorCode::out_of_memory);
    EXPECT_EQ(s.message(),
              "'a.gltf': image 1 needs about 60 MB (120 MB in all), more than the memory budget "
              "of 100 MB (--memory-limit)");
    EXPECT_EQ(budget.used(), 60ull << 20);  // the refused charge is not counted
    EXPECT_TRUE(MemoryBudget(UINT64_MAX).charge(UINT64_MAX / 2, "x").ok());
}

TEST(MemoryBudget, TheDefaultIsBelowWhatIsAvailable) {
    const uint64_t available = available_memory_bytes();
    ASSERT_GT(available, 0u) << "neither /proc/meminfo nor a cgroup limit could be read";
    EXPECT_LE(default_memory_budget(), available);
    EXPECT_GT(default_memory_budget(), available / 2);
}

// A PNG signature and an IHDR chunk claiming w x h, with its CRC, and nothing after: what the
// budget check reads, without a decodable image behind it.
std::vector<uint8_t> png_header(uint32_t w, uint32_t h) {
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13};
    const size_t type_at = png.size();
    for (char c : std::string("IHDR")) png.push_back(uint8_t(c));
    for (uint32_t v : {w, h})
        for (int s = 24; s >= 0; s -= 8) png.push_back(uint8_t(v >> s));
    for (uint8_t b : {8, 6, 0, 0, 0}) png.push_back(b);
    const uint32_t crc = uint32_t(crc32(0, &png[type_at], 17));
    for (int s = 24; s >= 0; s -= 8) png.push_back(uint8_t(crc >> s));
    return png;
}

fs::path write_eight_big_images(const std::string& name) {
    const fs::path dir = fs::path(TESSERA_TEST_TMPDIR) / "budget" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return scene_test::write_eight_images_scene(dir, png_header(8192, 8192));
}

// 2 GB of pixels named by a 2 KB scene: refused from the headers, before any decoder runs
// (these files have no pixel data, so decoding would fail with another message).
TEST(MemoryBudget, ImagesOverTheBudgetAreRefusedBeforeDecoding) {
    const fs::path gltf = write_eight_big_images("refused");
    LoadOptions options;
    options.memory_budget_bytes = 1ull << 30;
    const Result<Scene> scene = load_gltf(gltf.string(), options);
    ASSERT_FALSE(scene.ok());
    EXPECT_EQ(scene.status().code(), ErrorCode::out_of_memory);
    const std::string& m = scene.status().message();
    EXPECT_NE(m.find(gltf.string() + ": image 3 (big3.png), 8192x8192,"), std::string::npos) << m;
    EXPECT_NE(m.find("more than the memory budget of 1.0 GB (--memory-limit)"), std::string::npos)
        << m;
    // With room for them, the load gets as far as decoding, which then refuses the first.
    options.memory_budget_bytes = UINT64_MAX;
    const Result<Scene> decoded = load_gltf(gltf.string(), options);
    ASSERT_FALSE(decoded.ok());
    EXPECT_EQ(decoded.status().code(), ErrorCode::bad_format) << decoded.status().message();
}

// A buffer file is charged from its size before it is read: 64 MiB named by a 200-byte scene,
// against a 16 MiB budget (the file is sparse, so it takes no disk).
TEST(MemoryBudget, BufferFilesOverTheBudgetAreRefusedBeforeReading) {
    const fs::path dir = fs::path(TESSERA_TEST_TMPDIR) / "budget" / "buffer";
    fs::remove_all(dir);
    fs::create_directories(dir);
    constexpr uint64_t kBytes = 64ull << 20;
    { std::ofstream bin(dir / "big.bin", std::ios::binary); }
    fs::resize_file(dir / "big.bin", kBytes);
    const fs::path gltf = dir / "scene.gltf";
    std::ofstream(gltf) << R"({"asset": {"version": "2.0"},
  "buffers": [{"uri": "big.bin", "byteLength": )"
                        << kBytes << R"(}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
  "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
    LoadOptions options;
    options.memory_budget_bytes = 16ull << 20;
    const Result<Scene> refused = load_gltf(gltf.string(), options);
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.status().code(), ErrorCode::out_of_memory);
    const std::string& m = refused.status().message();
    EXPECT_EQ(m.rfind(gltf.string() + ": '", 0), 0u) << m;
    EXPECT_NE(m.find("big.bin' needs about 64 MB, more than the memory budget of 16 MB"),
              std::string::npos)
        << m;
    options.memory_budget_bytes = 128ull << 20;
    const Result<Scene> loaded = load_gltf(gltf.string(), options);
    EXPECT_TRUE(loaded.ok()) << loaded.status().message();
}

}  // namespace
}  // namespace tessera::scene
