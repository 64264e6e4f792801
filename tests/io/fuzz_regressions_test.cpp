// Inputs that fuzz_image (fuzz/) found mishandled, and their relatives built by hand.
//
// stb_image sizes its buffer for a PNG's compressed data from the length an IDAT chunk claims,
// before reading it: a 172-byte file claiming a 1.2 GB chunk made it allocate 1.2 GB (twice,
// file and memory, over the fuzzer's time limit under ASan). A chunk longer than the rest of
// the file must be refused as truncated before stb runs.
//
// stb_image decodes a JPEG whose scans use a quantization or Huffman table the file never
// defines, or that leaves a component out of every scan, into pixels of uninitialised memory
// (its decoder state and planes come from malloc): a different picture on each load. Such
// files must be refused as corrupt, and real JPEGs must still load.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#if __has_include(<stb_image_write.h>)
#include <stb_image_write.h>
#else
#include <stb/stb_image_write.h>
#endif

#include "tessera/io/image_io.h"

namespace tessera {
namespace {

// fuzz/corpus/fuzz_image/regression-jpeg-undefined-quant-table: a 16x3 baseline JPEG whose
// only DQT defines table 1 while component 1 uses table 0. Before the fix it "decoded", and
// load_image and load_image_from_memory of the same bytes gave different pixels.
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

// fuzz/corpus/fuzz_image/regression-png-idat-claims-1gib: a 9x9 RGBA interlaced PNG whose
// IDAT length field reads 0x4c06006e (1275461742) where 131 bytes follow.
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

void append(void* context, void* data, int size) {
    auto* out = static_cast<std::vector<uint8_t>*>(context);
    const auto* p = static_cast<const uint8_t*>(data);
    out->insert(out->end(), p, p + size);
}

// A w x h colour JPEG written by stb_image_write (SOI, DQT, SOF0, DHT, SOS, data, EOI).
std::vector<uint8_t> real_jpeg(int w, int h) {
    std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 7);
    std::vector<uint8_t> jpeg;
    EXPECT_NE(stbi_write_jpg_to_func(append, &jpeg, w, h, 3, rgb.data(), 90), 0);
    return jpeg;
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

TEST(JpegFuzzRegressions, UndefinedQuantizationTableIsRefused) {
    const Status s = load(kUndefinedQuantTable);
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_EQ(s.message(),
              "'test.jpg' is a corrupt JPEG: its scan uses quantization table 0, which it never "
              "defines");
}

TEST(JpegFuzzRegressions, RealJpegStillLoadsAndDecodesTheSameTwice) {
    const std::vector<uint8_t> jpeg = real_jpeg(13, 7);
    Result<ColorImage> a = io::load_image_from_memory(jpeg.data(), jpeg.size(), "a");
    Result<ColorImage> b = io::load_image_from_memory(jpeg.data(), jpeg.size(), "b");
    ASSERT_TRUE(a.ok()) << a.status().message();
    ASSERT_TRUE(b.ok());
    EXPECT_EQ(a->width(), 13);
    EXPECT_EQ(a->height(), 7);
    EXPECT_TRUE(std::equal(a->pixels().begin(), a->pixels().end(), b->pixels().begin()));
}

TEST(JpegFuzzRegressions, MissingQuantizationTablesAreRefused) {
    std::vector<uint8_t> jpeg = real_jpeg(8, 8);
    ASSERT_NE(find_segment(jpeg, 0xdb), std::string::npos);
    remove_segments(jpeg, 0xdb);
    const Status s = load(jpeg);
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_NE(s.message().find("quantization table 0, which it never defines"), std::string::npos)
        << s.message();
}

TEST(JpegFuzzRegressions, MissingHuffmanTablesAreRefused) {
    std::vector<uint8_t> jpeg = real_jpeg(8, 8);
    ASSERT_NE(find_segment(jpeg, 0xc4), std::string::npos);
    remove_segments(jpeg, 0xc4);
    const Status s = load(jpeg);
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_NE(s.message().find("DC Huffman table 0, which it never defines"), std::string::npos)
        << s.message();
}

// The scan header rewritten to name only component 1 (Y): Cb and Cr are never decoded.
TEST(JpegFuzzRegressions, ComponentInNoScanIsRefused) {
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
    const Status s = load(jpeg);
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_NE(s.message().find("component 2 is in no scan"), std::string::npos) << s.message();
}

TEST(PngFuzzRegressions, ChunkClaimingMoreThanTheFileHoldsIsRefused) {
    const Status s =
        io::load_image_from_memory(kHugeIdatClaim.data(), kHugeIdatClaim.size(), "t.png").status();
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_EQ(s.message(),
              "'t.png' is truncated: its IDAT chunk claims 1275461742 bytes, but only 131 follow");
}

// The boundaries of the rule, on a PNG that encode_png writes: every chunk exactly filling the
// file loads; an IDAT length one more than its data is refused; a file cut inside IEND's CRC
// still loads (stb never reads the CRC, and the check must not be stricter than the decoder).
TEST(PngFuzzRegressions, ChunkLengthsAreCheckedExactly) {
    ColorImage image = ColorImage::create(5, 3).value();
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) image.at(x, y) = {uint8_t(x * 50), uint8_t(y * 80), 7, 255};
    const std::vector<uint8_t> png = io::encode_png(image).value();
    Result<ColorImage> whole = io::load_image_from_memory(png.data(), png.size(), "whole");
    ASSERT_TRUE(whole.ok()) << whole.status().message();
    EXPECT_TRUE(std::equal(whole->pixels().begin(), whole->pixels().end(), image.pixels().begin()));

    // Chunks by hand: 8-byte signature, then length (big-endian), type, data, CRC.
    size_t idat = 8;
    while (std::string(png.begin() + std::ptrdiff_t(idat + 4),
                       png.begin() + std::ptrdiff_t(idat + 8)) != "IDAT")
        idat += 12 + (size_t(png[idat]) << 24 | size_t(png[idat + 1]) << 16 |
                      size_t(png[idat + 2]) << 8 | size_t(png[idat + 3]));
    std::vector<uint8_t> longer = png;
    const size_t rest = png.size() - (idat + 8);  // the IDAT data and everything after it
    const size_t claimed = rest + 1;
    for (int b = 0; b < 4; ++b) longer[idat + size_t(b)] = uint8_t(claimed >> (24 - 8 * b));
    const Status s = io::load_image_from_memory(longer.data(), longer.size(), "l.png").status();
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_EQ(s.message(), "'l.png' is truncated: its IDAT chunk claims " +
                               std::to_string(rest + 1) + " bytes, but only " +
                               std::to_string(rest) + " follow");

    const std::vector<uint8_t> no_crc(png.begin(), png.end() - 4);
    EXPECT_TRUE(io::load_image_from_memory(no_crc.data(), no_crc.size(), "n.png").ok());
}

}  // namespace
}  // namespace tessera
