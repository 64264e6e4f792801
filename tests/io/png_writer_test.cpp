// The parallel PNG writer (src/io/png_writer.cpp): every level and size, with strips enough to
// be deflated on several threads, decodes back to the frame with libspng and with a second,
// independent decoder written here on zlib's inflate (chunk CRCs, the zlib stream with its
// Adler-32, the five row filters); the bytes do not depend on the thread count.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "tessera/io/image_io.h"

namespace tessera {
namespace {

// Noise in one half and smooth gradients in the other: both the filters and the matcher work.
ColorImage test_frame(int w, int h, uint32_t seed) {
    ColorImage image = ColorImage::create(w, h).value();
    std::mt19937 rng(seed);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Rgba8& p = image.at(x, y);
            if ((x / 16 + y / 16) % 2) {
                const uint32_t r = rng();
                p = {uint8_t(r), uint8_t(r >> 8), uint8_t(r >> 16), uint8_t(r >> 24)};
            } else {
                p = {uint8_t(x * 3), uint8_t(y * 5), uint8_t((x + y) / 2), 255};
            }
        }
    return image;
}

uint32_t be32(const uint8_t* p) {
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3];
}

// The second decoder: RGBA8, non-interlaced, as the writer promises; fails the test otherwise.
ColorImage decode_independently(const std::vector<uint8_t>& png) {
    static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    EXPECT_GE(png.size(), 8u);
    EXPECT_EQ(0, std::memcmp(png.data(), kSignature, 8));
    uint32_t w = 0, h = 0;
    std::vector<uint8_t> idat;
    bool ended = false;
    for (size_t at = 8; at + 12 <= png.size() && !ended;) {
        const uint32_t length = be32(&png[at]);
        const std::string type(reinterpret_cast<const char*>(&png[at + 4]), 4);
        EXPECT_LE(at + 12 + length, png.size());
        if (at + 12 + length > png.size()) return {};
        const uint32_t crc = uint32_t(crc32(0, &png[at + 4], 4 + length));
        EXPECT_EQ(crc, be32(&png[at + 8 + length])) << type;
        const uint8_t* data = &png[at + 8];
        if (type == "IHDR") {
            w = be32(data);
            h = be32(data + 4);
            EXPECT_EQ(data[8], 8);
            EXPECT_EQ(data[9], 6);
            EXPECT_EQ(data[12], 0);
        } else if (type == "IDAT") {
            idat.insert(idat.end(), data, data + length);
        } else if (type == "IEND") {
            ended = true;
            EXPECT_EQ(at + 12, png.size()) << "bytes after IEND";
        }
        at += 12 + length;
    }
    EXPECT_TRUE(ended);
    const size_t line = size_t(w) * 4 + 1;
    std::vector<uint8_t> raw(line * h);
    uLongf raw_size = uLongf(raw.size());
    // uncompress checks the zlib header and the Adler-32.
    EXPECT_EQ(uncompress(raw.data(), &raw_size, idat.data(), uLong(idat.size())), Z_OK);
    EXPECT_EQ(raw_size, raw.size());
    ColorImage out = ColorImage::create(int(w), int(h)).value();
    std::vector<uint8_t> prev(w * 4, 0), cur(w * 4);
    for (uint32_t y = 0; y < h; ++y) {
        const uint8_t filter = raw[y * line];
        const uint8_t* f = &raw[y * line + 1];
        for (size_t i = 0; i < cur.size(); ++i) {
            const int a = i >= 4 ? cur[i - 4] : 0, b = prev[i], c = i >= 4 ? prev[i - 4] : 0;
            int pred = 0;
            switch (filter) {
                case 0:
                    pred = 0;
                    break;
                case 1:
                    pred = a;
                    break;
                case 2:
                    pred = b;
                    break;
                case 3:
                    pred = (a + b) / 2;
                    break;
                case 4: {
                    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b),
                              pc = std::abs(p - c);
                    pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
                    break;
                }
                default:
                    ADD_FAILURE() << "filter type " << int(filter);
                    return {};
            }
            cur[i] = uint8_t(f[i] + pred);
        }
        std::memcpy(&out.at(0, int(y)), cur.data(), cur.size());
        std::swap(prev, cur);
    }
    return out;
}

bool same_pixels(const ColorImage& a, const ColorImage& b) {
    if (a.width() != b.width() || a.height() != b.height()) return false;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            if (!(a.at(x, y) == b.at(x, y))) return false;
    return true;
}

TEST(PngWriter, EveryLevelAndSizeDecodesBackWithTwoDecoders) {
    // 512 x 1100: 2.25 MB of filtered rows, three strips (the last a short one). The suite also
    // runs under valgrind: every level on the small images, a few on the large one.
    for (auto [w, h] : {std::pair{1, 1}, {5, 3}, {37, 23}, {1, 300}, {512, 1100}}) {
        const ColorImage frame = test_frame(w, h, uint32_t(w * 31 + h));
        for (int level = 0; level <= 9; ++level) {
            if (w * h > 100000 && level != 0 && level != 1 && level != 6) continue;
            SCOPED_TRACE(testing::Message() << w << "x" << h << " level " << level);
            io::PngOptions options;
            options.level = level;
            options.threads = 3;
            const Result<std::vector<uint8_t>> png = io::encode_png(frame, options);
            ASSERT_TRUE(png.ok()) << png.status().message();
            const Result<ColorImage> spng =
                io::load_image_from_memory(png->data(), png->size(), "png");
            ASSERT_TRUE(spng.ok()) << spng.status().message();
            EXPECT_TRUE(same_pixels(*spng, frame));
            EXPECT_TRUE(same_pixels(decode_independently(*png), frame));
        }
    }
}

TEST(PngWriter, TheBytesDoNotDependOnTheThreadCount) {
    const ColorImage frame = test_frame(640, 1000, 9);  // three strips
    io::PngOptions options;
    options.threads = 1;
    const std::vector<uint8_t> one = io::encode_png(frame, options).value();
    for (int threads : {2, 3, 8, 0}) {
        options.threads = threads;
        EXPECT_EQ(io::encode_png(frame, options).value(), one) << threads << " threads";
    }
}

// (Levels 6 to 9 can differ either way by a few bytes on noise: zlib's matcher is a heuristic.)
TEST(PngWriter, HigherLevelsAreNotLarger) {
    const ColorImage frame = test_frame(640, 480, 4);
    size_t previous = SIZE_MAX;
    for (int level : {0, 1, 6}) {
        io::PngOptions options;
        options.level = level;
        const size_t size = io::encode_png(frame, options).value().size();
        EXPECT_LE(size, previous) << "level " << level;
        previous = size;
    }
}

TEST(PngWriter, PiecesAreTheFileInOrder) {
    const ColorImage frame = test_frame(700, 900, 5);  // several strips at every level
    for (int level : {0, 1, 6}) {
        io::PngOptions options;
        options.level = level;
        const std::vector<uint8_t> joined = io::encode_png(frame, options).value();
        const io::EncodedPng png = io::encode_png_pieces(frame, options).value();
        std::vector<uint8_t> concatenated;
        for (const std::span<const uint8_t> piece : png.pieces())
            concatenated.insert(concatenated.end(), piece.begin(), piece.end());
        EXPECT_EQ(png.size(), joined.size());
        EXPECT_TRUE(concatenated == joined) << "level " << level;
        // Signature and IHDR, then each strip's data between framing pieces, then IEND.
        EXPECT_GT(png.pieces().size(), 4u) << "level " << level;
        EXPECT_TRUE(same_pixels(decode_independently(concatenated), frame));
    }
}

TEST(PngWriter, LevelsOutsideZeroToNineAreRefused) {
    const ColorImage frame = test_frame(4, 4, 1);
    for (int level : {-1, 10, 100}) {
        io::PngOptions options;
        options.level = level;
        const Result<std::vector<uint8_t>> png = io::encode_png(frame, options);
        ASSERT_FALSE(png.ok());
        EXPECT_EQ(png.status().code(), ErrorCode::invalid_argument);
        EXPECT_NE(png.status().message().find("0 to 9"), std::string::npos);
    }
}

}  // namespace
}  // namespace tessera
