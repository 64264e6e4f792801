// Helpers for the glTF tests: a scratch directory per test, binary buffers built value by
// value, base64 data URIs, GLB containers and small PNG files, all written by hand so that
// the expectations do not come from the code under test.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "tessera/image.h"
#include "tessera/io/image_io.h"

namespace tessera::scene::gltf_test {

namespace fs = std::filesystem;

// A fresh directory per test, so tests can run in parallel.
inline fs::path scratch_dir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path dir = fs::path(TESSERA_TEST_TMPDIR) / "gltf" /
                         (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

inline void write_bytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    ASSERT_TRUE(out.good()) << path;
}

inline void write_text(const fs::path& path, const std::string& text) {
    write_bytes(path, std::vector<uint8_t>(text.begin(), text.end()));
}

inline std::vector<uint8_t> read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// A binary buffer assembled value by value; each add returns the byte offset it starts at.
class Bin {
  public:
    size_t floats(std::initializer_list<float> values) { return add(values); }
    size_t u8s(std::initializer_list<uint8_t> values) { return add(values); }
    size_t u16s(std::initializer_list<uint16_t> values) { return add(values); }
    size_t u32s(std::initializer_list<uint32_t> values) { return add(values); }
    void align4() { bytes.resize((bytes.size() + 3) / 4 * 4, 0); }
    void pad(size_t n) { bytes.resize(bytes.size() + n, 0xEE); }
    size_t size() const { return bytes.size(); }

    std::vector<uint8_t> bytes;

  private:
    template <class T>
    size_t add(std::initializer_list<T> values) {
        const size_t offset = bytes.size();
        for (T v : values) {
            uint8_t raw[sizeof(T)];
            std::memcpy(raw, &v, sizeof(T));
            bytes.insert(bytes.end(), raw, raw + sizeof(T));
        }
        return offset;
    }
};

inline std::string base64(const std::vector<uint8_t>& bytes) {
    static constexpr char kDigits[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const uint32_t b0 = bytes[i];
        const uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
        const uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
        const uint32_t triple = b0 << 16 | b1 << 8 | b2;
        out += kDigits[(triple >> 18) & 63];
        out += kDigits[(triple >> 12) & 63];
        out += i + 1 < bytes.size() ? kDigits[(triple >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? kDigits[triple & 63] : '=';
    }
    return out;
}

inline std::string data_uri(const std::vector<uint8_t>& bytes,
                            const char* mime = "application/octet-stream") {
    return std::string("data:") + mime + ";base64," + base64(bytes);
}

inline void append_u32(std::vector<uint8_t>& out, uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
}

// A GLB container as the spec lays it out: JSON padded with spaces, BIN padded with zeros.
inline std::vector<uint8_t> make_glb(std::string json, std::vector<uint8_t> bin) {
    while (json.size() % 4) json += ' ';
    while (bin.size() % 4) bin.push_back(0);
    std::vector<uint8_t> out;
    const size_t total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
    append_u32(out, 0x46546C67);
    append_u32(out, 2);
    append_u32(out, uint32_t(total));
    append_u32(out, uint32_t(json.size()));
    append_u32(out, 0x4E4F534A);
    out.insert(out.end(), json.begin(), json.end());
    if (!bin.empty()) {
        append_u32(out, uint32_t(bin.size()));
        append_u32(out, 0x004E4942);
        out.insert(out.end(), bin.begin(), bin.end());
    }
    return out;
}

// A w x h image whose pixel (x, y) is (x * 40, y * 40, 200, 255), and its PNG bytes.
inline ColorImage test_pixels(int w, int h) {
    ColorImage image = ColorImage::create(w, h).value();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) image.at(x, y) = {uint8_t(x * 40), uint8_t(y * 40), 200, 255};
    return image;
}

inline std::vector<uint8_t> test_png(int w, int h) {
    return io::encode_png(test_pixels(w, h)).value();
}

// Replaces every "@KEY@" in `text` with `value`.
inline std::string substitute(std::string text, const std::string& key, const std::string& value) {
    const std::string marker = "@" + key + "@";
    for (size_t pos; (pos = text.find(marker)) != std::string::npos;)
        text.replace(pos, marker.size(), value);
    return text;
}

inline std::string substitute(std::string text, const std::string& key, size_t value) {
    return substitute(std::move(text), key, std::to_string(value));
}

}  // namespace tessera::scene::gltf_test
