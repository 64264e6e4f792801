// Inputs that fuzz_image (fuzz/) found mishandled, their relatives built by hand, and the
// property they broke: a decoded image is the file's own picture, the same on every decode,
// whatever the heap held before.
//
// With stb_image, a JPEG whose scans use a quantization or Huffman table it never defines, or
// that leaves a component out of every scan, decoded to pixels of uninitialised memory; so did
// a broken JPEG after 88 fill bytes (fuzz/regressions/fuzz_image/jpeg-fill-bytes-*), which
// made load_image and load_image_from_memory disagree and failed CI at random. A 172-byte PNG
// claiming a 1.2 GB IDAT chunk made stb allocate 1.2 GB. The decoders are now libjpeg-turbo and
// libspng; these tests hold them to the same properties (and the memcheck tests replay every
// file of fuzz/regressions/ under valgrind).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "io/jpeg_writer.h"
#include "io/scratch.h"
#include "tessera/io/image_io.h"

namespace tessera {
namespace {

// fuzz/regressions/fuzz_image/jpeg-undefined-quant-table: a 16x3 baseline JPEG whose only DQT
// defines table 1 while component 1 uses table 0 (and whose APP0 segment is damaged).
const std::vector<uint8_t> kUndefinedQuantTable = {
    0xff, 0xd8, 0xff, 0xe0, 0x00, 0x10, 0x4a, 0x12, 0x13, 0x12, 0x10, 0x13, 0x0f, 0x10, 0x10, 0x10,
    0xff, 0xdb, 0x00, 0x43, 0x01, 0x03, 0x03, 0x03, 0x04, 0x03, 0x04, 0x08, 0x04, 0x04, 0x08, 0x10,
    0x0b, 0x09, 0x0b, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10,
    0x10, 0x10, 0x01, 0x0a, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10,
    0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10,
    0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0xff, 0xc0, 0x00, 0x11, 0x08, 0x00, 0x03, 0x00, 0x10,
    0x03, 0x01, 0x22, 0x00, 0x02, 0x11, 0x01, 0x03, 0x11, 0x01, 0xff, 0xc4, 0x00, 0x16, 0x00, 0x01,
    0x01, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x04, 0x09, 0xff, 0xc4, 0x00, 0x1d, 0x10, 0x00, 0x02, 0x02, 0x03, 0x01, 0x01, 0x01, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x03, 0x02, 0x04, 0x00, 0x05, 0x11, 0x12, 0x21,
    0x61, 0xff, 0xc4, 0x00, 0x15, 0x01, 0x01, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02, 0x05, 0xff, 0xc4, 0x00, 0x1d, 0x11, 0x00, 0x02, 0x02,
    0x01, 0x05, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x02, 0x00,
    0x03, 0x12, 0x11, 0x21, 0x32, 0x41, 0xe1, 0xff, 0xda, 0x00, 0x0c, 0x03, 0x01, 0x00, 0x02, 0x11,
    0x03, 0x11, 0x00, 0x3f, 0x00, 0xcd, 0x37, 0x6d, 0xb6, 0x76, 0x35, 0x66, 0xc3, 0xef, 0x39, 0xad,
    0x81, 0x32, 0x8c, 0xe7, 0x2f, 0x52, 0x04, 0x73, 0x9f, 0x4e, 0x46, 0x8d, 0xb6, 0xca, 0x80, 0x45,
    0x00, 0x0f, 0xff, 0xd9,
};

// fuzz/regressions/fuzz_image/png-idat-claims-1gib: a 9x9 RGBA interlaced PNG whose IDAT
// length field reads 0x4c06006e (1275461742) where 131 bytes follow.
const std::vector<uint8_t> kHugeIdatClaim = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52,
    0x00, 0x00, 0x00, 0x09, 0x00, 0x00, 0x00, 0x09, 0x08, 0x06, 0x00, 0x00, 0x01, 0x97, 0x96, 0x09,
    0x08, 0x4c, 0x06, 0x00, 0x6e, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x15, 0xca, 0x41, 0x01, 0x03,
    0x31, 0x08, 0x00, 0xb0, 0xca, 0x40, 0xc2, 0xc9, 0xa8, 0x04, 0xe4, 0x20, 0x07, 0x39, 0xc8, 0xc1,
    0xc1, 0x96, 0x3e, 0xf2, 0xcb, 0x39, 0x67, 0x7e, 0x1f, 0x49, 0xd1, 0x0c, 0x4b, 0x70, 0x39, 0xe7,
    0x93, 0x48, 0x8a, 0x66, 0x58, 0x82, 0xfb, 0xbd, 0x94, 0x12, 0x49, 0xd1, 0x0c, 0x4b, 0x70, 0xf3,
    0xa5, 0x92, 0x48, 0x8a, 0x66, 0x58, 0x82, 0x5b, 0x2f, 0xb5, 0x44, 0x52, 0x34, 0xc3, 0x12, 0xdc,
    0x7e, 0x69, 0x24, 0x82, 0xcb, 0x1f, 0x57, 0x84, 0x92, 0xa2, 0x19, 0x96, 0xe0, 0xce, 0x4b, 0x2b,
    0x91, 0x14, 0xcd, 0xb0, 0x04, 0x77, 0x5f, 0x0a, 0x89, 0xa4, 0x68, 0x86, 0x25, 0xb8, 0xf1, 0xd2,
    0x95, 0x48, 0x8a, 0x66, 0x58, 0x82, 0xcb, 0x1f, 0x57, 0x84, 0xd1, 0x38, 0xb2, 0xd5, 0x6f, 0x2d,
    0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82,
};

namespace fs = std::filesystem;

// A w x h colour JPEG from libjpeg-turbo's encoder (SOI, APP0, DQT, SOF0, DHT, SOS, data, EOI).
std::vector<uint8_t> real_jpeg(int w, int h) {
    std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 7);
    return testing::encode_jpeg(rgb, w, h, 3);
}

using io_test::read_bytes;

// Leaves the heap full of freed blocks of `pattern`, so that a decoder reading memory it never
// wrote sees other bytes than before.
void churn_heap(uint8_t pattern) {
    for (size_t size : {size_t(64), size_t(300), size_t(4096), size_t(70000), size_t(1) << 20}) {
        for (int i = 0; i < 8; ++i) {
            void* p = std::malloc(size);
            ASSERT_NE(p, nullptr);
            std::memset(p, pattern, size);
            std::free(p);
        }
    }
}

// The verdict on `bytes`, and the pixels when they decode, are the same through memory and
// through a file, and the same again after the heap was filled with other bytes.
void expect_same_verdict_every_time(const std::vector<uint8_t>& bytes, const fs::path& file,
                                    const std::string& what) {
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    std::vector<Result<ColorImage>> results;
    for (uint8_t pattern : {0x00, 0xff, 0x5a, 0xa5}) {
        churn_heap(pattern);
        results.push_back(io::load_image_from_memory(bytes.data(), bytes.size(), what));
        churn_heap(uint8_t(~pattern));
        results.push_back(io::load_image(file.string()));
    }
    const Result<ColorImage>& first = results[0];
    for (const Result<ColorImage>& r : results) {
        ASSERT_EQ(r.ok(), first.ok()) << what;
        if (!r.ok()) {
            EXPECT_EQ(r.status().code(), first.status().code()) << what;
            EXPECT_FALSE(r.status().message().empty()) << what;
            continue;
        }
        ASSERT_EQ(r->width(), first->width()) << what;
        ASSERT_EQ(r->height(), first->height()) << what;
        EXPECT_TRUE(std::equal(r->pixels().begin(), r->pixels().end(), first->pixels().begin()))
            << what << ": other pixels on another decode";
    }
}

// The offset of the first segment with this marker (its 0xFF byte), walking the segments
// before the entropy-coded data; npos when there is none.
size_t find_segment(const std::vector<uint8_t>& jpeg, uint8_t marker) {
    size_t i = 2;
    while (i + 4 <= jpeg.size() && jpeg[i] == 0xff) {
        if (jpeg[i + 1] == marker) return i;
        if (jpeg[i + 1] == 0xda) break;
        i += 2 + (size_t(jpeg[i + 2]) << 8 | jpeg[i + 3]);
    }
    return std::string::npos;
}

size_t segment_length(const std::vector<uint8_t>& jpeg, size_t at) {
    return 2 + (size_t(jpeg[at + 2]) << 8 | jpeg[at + 3]);
}

void remove_segments(std::vector<uint8_t>& jpeg, uint8_t marker) {
    for (size_t at; (at = find_segment(jpeg, marker)) != std::string::npos;)
        jpeg.erase(jpeg.begin() + std::ptrdiff_t(at),
                   jpeg.begin() + std::ptrdiff_t(at + segment_length(jpeg, at)));
}

Status load(const std::vector<uint8_t>& bytes) {
    return io::load_image_from_memory(bytes.data(), bytes.size(), "test.jpg").status();
}

using io_test::scratch_dir;

const fs::path kRegressions = fs::path(TESSERA_SOURCE_DIR) / "fuzz" / "regressions" / "fuzz_image";
const fs::path kCorpus = fs::path(TESSERA_SOURCE_DIR) / "fuzz" / "corpus" / "fuzz_image";

// The two inputs of the failed CI run, from ../shared/repro: refused, through both paths, with
// a message that says why, however often and after whatever else.
TEST(ImageFuzzRegressions, FillBytesBeforeABrokenJpegAreRefused) {
    const std::vector<uint8_t> bytes =
        read_bytes(kRegressions / "jpeg-fill-bytes-decodes-differently");
    ASSERT_EQ(bytes.size(), 360u);
    expect_same_verdict_every_time(bytes, scratch_dir() / "fill.bin", "fill.bin");
    const Status s = io::load_image_from_memory(bytes.data(), bytes.size(), "fill.bin").status();
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_EQ(s.message(), "'fill.bin' is not a PNG or JPEG file (it starts with ff ff ff ff)");
}

TEST(ImageFuzzRegressions, JpegThatStbDecodedToUninitialisedPixelsIsRefused) {
    const std::vector<uint8_t> bytes = read_bytes(kRegressions / "jpeg-uninitialised-pixels");
    ASSERT_EQ(bytes.size(), 272u);
    expect_same_verdict_every_time(bytes, scratch_dir() / "u.jpg", "u.jpg");
    const Status s = io::load_image_from_memory(bytes.data(), bytes.size(), "u.jpg").status();
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_EQ(s.message().rfind("'u.jpg' is a corrupt JPEG: ", 0), 0u) << s.message();
}

// Every committed input of the image fuzz target, regressions and seeds alike.
TEST(ImageFuzzRegressions, EveryFuzzInputGetsOneVerdict) {
    const fs::path dir = scratch_dir();
    int files = 0;
    for (const fs::path& folder : {kRegressions, kCorpus}) {
        for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
            expect_same_verdict_every_time(read_bytes(e.path()), dir / "input",
                                           e.path().filename().string());
            ++files;
        }
    }
    EXPECT_GE(files, 15);
}

// The JPEG with the same bytes after 1 to 200 fill bytes (0xFF), and after other leading
// bytes: never a picture (the format is the signature at byte 0), one verdict every time.
TEST(ImageFuzzRegressions, LeadingBytesBeforeAJpegNeverDecode) {
    const fs::path dir = scratch_dir();
    const std::vector<uint8_t> jpeg = real_jpeg(8, 8);
    for (size_t fill : {size_t(1), size_t(2), size_t(88), size_t(200)}) {
        for (uint8_t byte : {uint8_t(0xff), uint8_t(0x00), uint8_t(0xd8)}) {
            std::vector<uint8_t> bytes(fill, byte);
            bytes.insert(bytes.end(), jpeg.begin(), jpeg.end());
            const std::string what = std::to_string(fill) + " bytes of " + std::to_string(byte);
            expect_same_verdict_every_time(bytes, dir / "lead.jpg", what);
            EXPECT_FALSE(io::load_image_from_memory(bytes.data(), bytes.size(), what).ok()) << what;
        }
    }
}

TEST(JpegFuzzRegressions, UndefinedQuantizationTableIsRefused) {
    const Status s = load(kUndefinedQuantTable);
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_EQ(s.message().rfind("'test.jpg' is a corrupt JPEG: ", 0), 0u) << s.message();
}

// A real JPEG whose frame header points every component at quantization table 2, which the
// file never defines.
TEST(JpegFuzzRegressions, ComponentUsingAnUndefinedTableIsRefused) {
    std::vector<uint8_t> jpeg = real_jpeg(8, 8);
    const size_t sof = find_segment(jpeg, 0xc0);
    ASSERT_NE(sof, std::string::npos);
    const int components = jpeg[sof + 9];
    ASSERT_EQ(components, 3);
    for (int c = 0; c < components; ++c) jpeg[sof + 10 + size_t(c) * 3 + 2] = 2;
    const Status s = load(jpeg);
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_EQ(s.message(), "'test.jpg' is a corrupt JPEG: Quantization table 0x02 was not defined");
}

TEST(JpegFuzzRegressions, RealJpegStillLoadsAndDecodesTheSameTwice) {
    const std::vector<uint8_t> jpeg = real_jpeg(13, 7);
    Result<ColorImage> a = io::load_image_from_memory(jpeg.data(), jpeg.size(), "a");
    ASSERT_TRUE(a.ok()) << a.status().message();
    EXPECT_EQ(a->width(), 13);
    EXPECT_EQ(a->height(), 7);
    expect_same_verdict_every_time(jpeg, scratch_dir() / "real.jpg", "real.jpg");
}

TEST(JpegFuzzRegressions, MissingQuantizationTablesAreRefused) {
    std::vector<uint8_t> jpeg = real_jpeg(8, 8);
    ASSERT_NE(find_segment(jpeg, 0xdb), std::string::npos);
    remove_segments(jpeg, 0xdb);
    const Status s = load(jpeg);
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_NE(s.message().find("Quantization table 0x00 was not defined"), std::string::npos)
        << s.message();
}

// Without its Huffman tables a baseline JPEG is decoded with the standard tables (Annex K),
// as libjpeg-turbo does for Motion-JPEG frames: a defined picture, the same every time.
TEST(JpegFuzzRegressions, MissingHuffmanTablesDecodeWithTheStandardTables) {
    std::vector<uint8_t> jpeg = real_jpeg(8, 8);
    ASSERT_NE(find_segment(jpeg, 0xc4), std::string::npos);
    remove_segments(jpeg, 0xc4);
    expect_same_verdict_every_time(jpeg, scratch_dir() / "nohuff.jpg", "nohuff.jpg");
}

// The scan header rewritten to name only component 1 (Y): Cb and Cr are never decoded.
TEST(JpegFuzzRegressions, ComponentInNoScanGetsOneVerdict) {
    std::vector<uint8_t> jpeg = real_jpeg(8, 8);
    const size_t sos = find_segment(jpeg, 0xda);
    ASSERT_NE(sos, std::string::npos);
    ASSERT_EQ(jpeg[sos + 4], 3);  // three components in the scan
    const uint8_t first_id = jpeg[sos + 5], first_tables = jpeg[sos + 6];
    const std::vector<uint8_t> one_component = {0xff,     0xda,         0x00, 0x08, 0x01,
                                                first_id, first_tables, 0x00, 0x3f, 0x00};
    jpeg.erase(jpeg.begin() + std::ptrdiff_t(sos),
               jpeg.begin() + std::ptrdiff_t(sos + segment_length(jpeg, sos)));
    jpeg.insert(jpeg.begin() + std::ptrdiff_t(sos), one_component.begin(), one_component.end());
    expect_same_verdict_every_time(jpeg, scratch_dir() / "onescan.jpg", "onescan.jpg");
    EXPECT_FALSE(load(jpeg).ok()) << "the other components' data is read as damage";
}

// A JPEG cut anywhere: refused (libjpeg would pad it with grey), never a half-invented picture.
TEST(JpegFuzzRegressions, TruncatedJpegIsRefused) {
    const std::vector<uint8_t> jpeg = real_jpeg(32, 16);
    for (size_t keep = 3; keep + 2 < jpeg.size(); keep += 7) {
        const std::vector<uint8_t> cut(jpeg.begin(), jpeg.begin() + std::ptrdiff_t(keep));
        const Status s = load(cut);
        EXPECT_EQ(s.code(), ErrorCode::bad_format) << keep << " bytes: " << s.message();
    }
}

TEST(PngFuzzRegressions, ChunkClaimingMoreThanTheFileHoldsIsRefused) {
    const Status s =
        io::load_image_from_memory(kHugeIdatClaim.data(), kHugeIdatClaim.size(), "t.png").status();
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_EQ(s.message().rfind("'t.png' is a corrupt PNG: ", 0), 0u) << s.message();
}

// On a PNG that encode_png writes, the IDAT length changed: a claim past the end of the file is
// refused; one byte more or less either is refused or (where the decoder has every row before
// it reaches the damage) gives exactly the original pixels. A file cut inside IEND too.
TEST(PngFuzzRegressions, DamagedChunkLengthsNeverChangeThePicture) {
    ColorImage image = ColorImage::create(5, 3).value();
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) image.at(x, y) = {uint8_t(x * 50), uint8_t(y * 80), 7, 255};
    const std::vector<uint8_t> png = io::encode_png(image).value();
    const fs::path dir = scratch_dir();

    // Chunks by hand: 8-byte signature, then length (big-endian), type, data, CRC.
    size_t idat = 8;
    while (std::string(png.begin() + std::ptrdiff_t(idat + 4),
                       png.begin() + std::ptrdiff_t(idat + 8)) != "IDAT")
        idat += 12 + (size_t(png[idat]) << 24 | size_t(png[idat + 1]) << 16 |
                      size_t(png[idat + 2]) << 8 | size_t(png[idat + 3]));
    const size_t length = size_t(png[idat]) << 24 | size_t(png[idat + 1]) << 16 |
                          size_t(png[idat + 2]) << 8 | size_t(png[idat + 3]);
    std::vector<std::vector<uint8_t>> damaged;
    for (size_t claimed : {length + 1, length - 1, png.size() * 1000}) {
        std::vector<uint8_t> changed = png;
        for (int b = 0; b < 4; ++b) changed[idat + size_t(b)] = uint8_t(claimed >> (24 - 8 * b));
        damaged.push_back(changed);
    }
    damaged.emplace_back(png.begin(), png.end() - 4);
    for (size_t i = 0; i < damaged.size(); ++i) {
        const std::vector<uint8_t>& bytes = damaged[i];
        expect_same_verdict_every_time(bytes, dir / "d.png", "case " + std::to_string(i));
        Result<ColorImage> r = io::load_image_from_memory(bytes.data(), bytes.size(), "l.png");
        if (i == 2) {
            ASSERT_FALSE(r.ok());
            EXPECT_EQ(r.status().code(), ErrorCode::bad_format);
            EXPECT_EQ(r.status().message().rfind("'l.png' is a corrupt PNG: ", 0), 0u)
                << r.status().message();
        }
        if (r.ok()) {
            EXPECT_TRUE(std::equal(r->pixels().begin(), r->pixels().end(), image.pixels().begin()))
                << "case " << i;
        }
    }
}

}  // namespace
}  // namespace tessera
