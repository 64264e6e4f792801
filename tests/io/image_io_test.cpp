// Loading and saving image files: PNG through libspng, JPEG through libjpeg-turbo. Inputs are
// made by encoders independent of the decoder under test (png_writer.h, jpeg_writer.h).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "io/jpeg_writer.h"
#include "io/png_writer.h"
#include "io/scratch.h"
#include "tessera/io/image_io.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

using io_test::listing;
using io_test::read_bytes;
using io_test::scratch_dir;
using io_test::write_bytes;

// Every pixel different, alpha included, so that a flip, a transposition or a channel swap
// shows.
ColorImage distinct_image(int w, int h) {
    Result<ColorImage> image = ColorImage::create(w, h);
    EXPECT_TRUE(image.ok());
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            image->at(x, y) = {uint8_t(x * 7 + y), uint8_t(y * 11 + 3), uint8_t((x * 31) ^ y),
                               uint8_t(255 - x - 2 * y)};
        }
    }
    return std::move(*image);
}

void expect_same_pixels(const ColorImage& a, const ColorImage& b) {
    ASSERT_EQ(a.width(), b.width());
    ASSERT_EQ(a.height(), b.height());
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) ASSERT_EQ(a.at(x, y), b.at(x, y)) << x << "," << y;
}

void expect_message_has(const Status& s, const std::string& text) {
    EXPECT_NE(s.message().find(text), std::string::npos)
        << "'" << s.message() << "' does not mention '" << text << "'";
}

uint32_t crc32(const uint8_t* p, size_t n) {
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
}

void put32(std::vector<uint8_t>& out, uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(uint8_t(v >> s));
}

// A PNG signature and an IHDR chunk claiming `w` x `h` RGBA8, and nothing else.
std::vector<uint8_t> png_header(uint32_t w, uint32_t h, bool good_crc) {
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    put32(png, 13);
    const size_t type_at = png.size();
    for (char c : std::string("IHDR")) png.push_back(uint8_t(c));
    put32(png, w);
    put32(png, h);
    for (uint8_t b : {8, 6, 0, 0, 0}) png.push_back(b);
    put32(png, good_crc ? crc32(&png[type_at], 17) : 0xdeadbeefu);
    return png;
}

TEST(ImageIo, EncodeThenDecodeInMemory) {
    const ColorImage image = distinct_image(37, 23);
    Result<std::vector<uint8_t>> png = io::encode_png(image);
    ASSERT_TRUE(png.ok()) << png.status().message();
    ASSERT_GT(png->size(), 8u);
    EXPECT_EQ((*png)[0], 0x89);
    EXPECT_EQ((*png)[1], 'P');
    Result<ColorImage> back = io::load_image_from_memory(png->data(), png->size(), "memory");
    ASSERT_TRUE(back.ok()) << back.status().message();
    expect_same_pixels(image, *back);
}

TEST(ImageIo, SaveThenLoadRoundTrip) {
    const fs::path dir = scratch_dir();
    const std::string path = (dir / "round trip.png").string();
    const ColorImage image = distinct_image(64, 5);
    const Status saved = io::save_png(image, path);
    ASSERT_TRUE(saved.ok()) << saved.message();
    Result<ColorImage> back = io::load_image(path);
    ASSERT_TRUE(back.ok()) << back.status().message();
    expect_same_pixels(image, *back);
    EXPECT_EQ(listing(dir), std::vector<std::string>{"round trip.png"});
    // The file is what encode_png makes.
    EXPECT_EQ(read_bytes(path), *io::encode_png(image));
}

TEST(ImageIo, OnePixelImage) {
    const ColorImage image = distinct_image(1, 1);
    Result<std::vector<uint8_t>> png = io::encode_png(image);
    ASSERT_TRUE(png.ok());
    Result<ColorImage> back = io::load_image_from_memory(png->data(), png->size(), "one");
    ASSERT_TRUE(back.ok()) << back.status().message();
    expect_same_pixels(image, *back);
}

// The largest difference of any colour channel between `image` and the 8-bit samples it was
// encoded from (RGB, or grey for every channel); -1 when a pixel is not opaque.
int worst_channel_error(const ColorImage& image, const std::vector<uint8_t>& source, int channels) {
    int worst = 0;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            const Rgba8 p = image.at(x, y);
            if (p.a != 255) return -1;
            const uint8_t* q =
                &source[(size_t(y) * size_t(image.width()) + size_t(x)) * size_t(channels)];
            const int r = q[0], g = q[channels == 1 ? 0 : 1], b = q[channels == 1 ? 0 : 2];
            worst = std::max({worst, std::abs(p.r - r), std::abs(p.g - g), std::abs(p.b - b)});
        }
    }
    return worst;
}

TEST(ImageIo, LoadsJpeg) {
    const fs::path dir = scratch_dir();
    const int w = 48, h = 32;
    std::vector<uint8_t> rgb(size_t(w) * h * 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            uint8_t* p = &rgb[(size_t(y) * w + x) * 3];
            p[0] = uint8_t(x * 5);  // smooth gradients survive JPEG well
            p[1] = uint8_t(y * 7);
            p[2] = 128;
        }
    }
    const std::string path = (dir / "gradient.jpg").string();
    write_bytes(path, testing::encode_jpeg(rgb, w, h, 3, {.quality = 95}));
    Result<ColorImage> image = io::load_image(path);
    ASSERT_TRUE(image.ok()) << image.status().message();
    ASSERT_EQ(image->width(), w);
    ASSERT_EQ(image->height(), h);
    const int worst = worst_channel_error(*image, rgb, 3);
    EXPECT_GE(worst, 0) << "not opaque";
    EXPECT_LE(worst, 12);
    // Top row first: the green gradient grows downwards.
    EXPECT_LT(image->at(10, 2).g, image->at(10, h - 3).g);
}

// What the PNG specification says a sample of `bit_depth` bits is in 8 bits: low depths are
// scaled up exactly (a 1-bit 1 is 255), 16-bit samples keep their high byte.
uint8_t to_8_bits(uint16_t sample, int bit_depth) {
    if (bit_depth == 16) return uint8_t(sample >> 8);
    return uint8_t(sample * 255 / ((1 << bit_depth) - 1));
}

struct PngCase {
    int colour_type, bit_depth;
    bool interlaced, with_trns;
};

// Every colour type at every bit depth the PNG specification allows for it, plain and Adam7
// interlaced, with and without tRNS: decoded to the RGBA8 the specification gives.
TEST(ImageIo, EveryPngFormatDecodesAsTheSpecificationSays) {
    std::vector<PngCase> cases;
    const std::vector<std::pair<int, std::vector<int>>> depths = {
        {0, {1, 2, 4, 8, 16}}, {2, {8, 16}}, {3, {1, 2, 4, 8}}, {4, {8, 16}}, {6, {8, 16}}};
    for (const auto& [type, list] : depths)
        for (int depth : list)
            for (bool interlaced : {false, true})
                for (bool trns : {false, true})
                    if (!trns || type == 0 || type == 2 || type == 3)
                        cases.push_back({type, depth, interlaced, trns});
    for (const PngCase& c : cases) {
        const std::string what = "type " + std::to_string(c.colour_type) + " depth " +
                                 std::to_string(c.bit_depth) + (c.interlaced ? " interlaced" : "") +
                                 (c.with_trns ? " tRNS" : "");
        testing::PngSpec spec;
        spec.width = 11;  // odd sizes leave partial bytes and empty interlace passes
        spec.height = 7;
        spec.bit_depth = c.bit_depth;
        spec.colour_type = c.colour_type;
        spec.interlaced = c.interlaced;
        const int channels = testing::png_channels(c.colour_type);
        const uint32_t top = (1u << c.bit_depth) - 1;
        const uint32_t levels = c.colour_type == 3 ? std::min(top + 1, 6u) : top + 1;
        std::vector<uint16_t> samples;
        for (uint32_t i = 0; i < spec.width * spec.height * uint32_t(channels); ++i)
            samples.push_back(uint16_t((i * 2654435761u >> 7) % levels));
        if (c.colour_type == 3) {
            for (uint32_t i = 0; i < levels; ++i)
                spec.palette.push_back({uint8_t(40 * i), uint8_t(255 - 30 * i), uint8_t(7 * i)});
        }
        // The key: the first pixel's own colour, so some pixels match it.
        // Alpha for the first entries (at most one per entry); the rest stay opaque.
        if (c.with_trns && c.colour_type == 3) {
            spec.trns = {0, 128, 255};
            spec.trns.resize(std::min<size_t>(3, levels));
        }
        if (c.with_trns && c.colour_type != 3) {
            for (int ch = 0; ch < channels; ++ch) {
                spec.trns.push_back(uint8_t(samples[size_t(ch)] >> 8));
                spec.trns.push_back(uint8_t(samples[size_t(ch)]));
            }
        }
        const std::vector<uint8_t> png = testing::write_png(spec, samples);
        Result<ColorImage> image = io::load_image_from_memory(png.data(), png.size(), what);
        ASSERT_TRUE(image.ok()) << what << ": " << image.status().message();
        ASSERT_EQ(image->width(), 11) << what;
        ASSERT_EQ(image->height(), 7) << what;
        for (uint32_t i = 0; i < spec.width * spec.height; ++i) {
            const uint16_t* px = &samples[size_t(i) * size_t(channels)];
            Rgba8 want;
            switch (c.colour_type) {
                case 0:
                case 4: {
                    const uint8_t g = to_8_bits(px[0], c.bit_depth);
                    want = {g, g, g,
                            c.colour_type == 4 ? to_8_bits(px[1], c.bit_depth) : uint8_t(255)};
                    if (c.with_trns && px[0] == samples[0]) want.a = 0;
                    break;
                }
                case 2:
                case 6:
                    want = {to_8_bits(px[0], c.bit_depth), to_8_bits(px[1], c.bit_depth),
                            to_8_bits(px[2], c.bit_depth),
                            c.colour_type == 6 ? to_8_bits(px[3], c.bit_depth) : uint8_t(255)};
                    if (c.with_trns && px[0] == samples[0] && px[1] == samples[1] &&
                        px[2] == samples[2])
                        want.a = 0;
                    break;
                default: {
                    const auto& entry = spec.palette[px[0]];
                    want = {entry[0], entry[1], entry[2],
                            px[0] < spec.trns.size() ? spec.trns[px[0]] : uint8_t(255)};
                }
            }
            ASSERT_EQ(image->pixels()[i], want) << what << ", pixel " << i;
        }
    }
}

// JPEGs as encoders write them: colour at 4:4:4 and 4:2:0, greyscale, progressive. Within the
// error of a lossy code of a smooth image, opaque, top row first.
TEST(ImageIo, JpegVariantsDecodeCloseToTheirSource) {
    const int w = 37, h = 21;  // not a multiple of the 8x8 or 16x16 blocks
    std::vector<uint8_t> rgb, grey;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            rgb.insert(rgb.end(), {uint8_t(x * 6), uint8_t(y * 11), uint8_t(200 - x * 2)});
            grey.push_back(uint8_t(x * 3 + y * 5));
        }
    }
    struct Variant {
        const char* name;
        int channels;
        testing::JpegOptions options;
        int tolerance;
    };
    const Variant variants[] = {{"444", 3, {95, false, TJSAMP_444}, 10},
                                {"420", 3, {95, false, TJSAMP_420}, 16},
                                {"progressive", 3, {95, true, TJSAMP_444}, 10},
                                {"grey", 1, {95, false, TJSAMP_GRAY}, 6},
                                {"grey progressive", 1, {95, true, TJSAMP_GRAY}, 6}};
    for (const Variant& v : variants) {
        const std::vector<uint8_t>& source = v.channels == 1 ? grey : rgb;
        const std::vector<uint8_t> jpeg = testing::encode_jpeg(source, w, h, v.channels, v.options);
        Result<ColorImage> image = io::load_image_from_memory(jpeg.data(), jpeg.size(), v.name);
        ASSERT_TRUE(image.ok()) << v.name << ": " << image.status().message();
        ASSERT_EQ(image->width(), w);
        ASSERT_EQ(image->height(), h);
        const int worst = worst_channel_error(*image, source, v.channels);
        EXPECT_GE(worst, 0) << v.name << ": not opaque";
        EXPECT_LE(worst, v.tolerance) << v.name;
    }
}

TEST(ImageIo, MissingFile) {
    const fs::path dir = scratch_dir();
    const std::string path = (dir / "x.png").string();
    Result<ColorImage> image = io::load_image(path);
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::io_error);
    EXPECT_EQ(image.status().message(), "cannot open '" + path + "': No such file or directory");
}

TEST(ImageIo, DirectoryIsNotAnImage) {
    const fs::path dir = scratch_dir();
    Result<ColorImage> image = io::load_image(dir.string());
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::io_error);
    expect_message_has(image.status(), dir.string());
}

TEST(ImageIo, EmptyFile) {
    const fs::path dir = scratch_dir();
    const fs::path path = dir / "empty.png";
    write_bytes(path, {});
    Result<ColorImage> image = io::load_image(path.string());
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
    expect_message_has(image.status(), "'" + path.string() + "'");
    expect_message_has(image.status(), "empty");
}

TEST(ImageIo, GarbageFile) {
    const fs::path dir = scratch_dir();
    const fs::path path = dir / "garbage.png";
    std::vector<uint8_t> garbage(1000);
    for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = uint8_t(i * 37 + (i >> 3));
    write_bytes(path, garbage);
    Result<ColorImage> image = io::load_image(path.string());
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
    expect_message_has(
        image.status(),
        "'" + path.string() + "' is not a PNG or JPEG file (it starts with 00 25 4a 6f)");
}

TEST(ImageIo, TruncatedFiles) {
    const fs::path dir = scratch_dir();
    Result<std::vector<uint8_t>> png = io::encode_png(distinct_image(40, 30));
    ASSERT_TRUE(png.ok());
    // Cut inside the signature, inside the header, inside the pixel data, before IEND.
    for (size_t keep : {size_t(5), size_t(20), png->size() / 2, png->size() - 12}) {
        const fs::path path = dir / ("cut" + std::to_string(keep) + ".png");
        write_bytes(path, std::vector<uint8_t>(png->begin(), png->begin() + long(keep)));
        Result<ColorImage> image = io::load_image(path.string());
        // The image data is complete without IEND; a decoder may or may not insist on it.
        if (keep == png->size() - 12 && image.ok()) continue;
        ASSERT_FALSE(image.ok()) << keep << " bytes";
        EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
        expect_message_has(image.status(), "'" + path.string() + "'");
    }
}

TEST(ImageIo, HugeHeaderIsRefusedBeforeDecoding) {
    std::vector<uint8_t> png = png_header(100000, 100000, true);
    Result<ColorImage> image = io::load_image_from_memory(png.data(), png.size(), "x.png");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
    EXPECT_EQ(image.status().message(), "'x.png' is 100000x100000, larger than 8192x8192");
    png = png_header(100000, 100000, false);  // and with a CRC that does not match
    image = io::load_image_from_memory(png.data(), png.size(), "x.png");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
    png = png_header(9000, 9000, true);
    image = io::load_image_from_memory(png.data(), png.size(), "x.png");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().message(), "'x.png' is 9000x9000, larger than 8192x8192");
    // Wider than the limit only in one direction.
    const std::vector<uint8_t> wide = png_header(8193, 1, true);
    image = io::load_image_from_memory(wide.data(), wide.size(), "wide.png");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().message(), "'wide.png' is 8193x1, larger than 8192x8192");
}

// A real JPEG whose frame header is rewritten to claim 20000 x 30000: the size is refused from
// the header, before a decoder allocates for it.
TEST(ImageIo, HugeJpegHeaderIsRefusedBeforeDecoding) {
    std::vector<uint8_t> jpeg = testing::encode_jpeg(std::vector<uint8_t>(8 * 8 * 3, 100), 8, 8, 3);
    size_t sof = 2;
    while (sof + 9 < jpeg.size() && !(jpeg[sof] == 0xff && jpeg[sof + 1] == 0xc0))
        sof += 2 + (size_t(jpeg[sof + 2]) << 8 | jpeg[sof + 3]);
    ASSERT_LT(sof + 9, jpeg.size());
    const uint8_t size[4] = {0x75, 0x30, 0x4e, 0x20};  // height 30000, width 20000
    std::copy(size, size + 4, jpeg.begin() + std::ptrdiff_t(sof + 5));
    Result<ColorImage> image = io::load_image_from_memory(jpeg.data(), jpeg.size(), "big.jpg");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
    EXPECT_EQ(image.status().message(), "'big.jpg' is 20000x30000, larger than 8192x8192");
}

// A flipped bit in any chunk's data or CRC (the signature aside): refused as corrupt, or, where
// the decoder never needs the damaged part (after the last row, an ancillary chunk), exactly
// the picture that was written.
TEST(ImageIo, EveryDamagedByteOfAPngIsRefusedOrHarmless) {
    const ColorImage image = distinct_image(9, 6);
    const std::vector<uint8_t> png = io::encode_png(image).value();
    int refused = 0;
    for (size_t at = 8; at < png.size(); ++at) {
        std::vector<uint8_t> damaged = png;
        damaged[at] ^= 0x10;
        Result<ColorImage> back = io::load_image_from_memory(damaged.data(), damaged.size(), "d");
        if (!back.ok()) {
            EXPECT_EQ(back.status().code(), ErrorCode::bad_format) << at;
            ++refused;
            continue;
        }
        ASSERT_EQ(back->width(), 9) << at;
        ASSERT_EQ(back->height(), 6) << at;
        expect_same_pixels(image, *back);
    }
    // Every byte of IHDR and of the image data is covered by a CRC that is checked.
    EXPECT_GE(refused, int(png.size()) - 8 - 12) << refused << " of " << png.size() - 8;
}

TEST(ImageIo, CorruptPngHeaderSaysWhatItLooksLike) {
    std::vector<uint8_t> png = png_header(16, 16, true);
    png[24] = 7;  // bit depth 7 does not exist
    Result<ColorImage> image = io::load_image_from_memory(png.data(), png.size(), "odd.png");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
    expect_message_has(image.status(), "'odd.png' is a corrupt PNG: ");
}

// Deflate never expands more than 1032 times, so an image's pixels cannot come out of fewer
// than 1/1032 of their bytes: a 33-byte file claiming 8192x8192 is refused before 256 MB are
// allocated for it, and a file cut short of that share is refused whichever part is missing.
TEST(ImageIo, AFileTooSmallForItsPixelsIsRefusedBeforeTheyAreAllocated) {
    const std::vector<uint8_t> header = png_header(8192, 8192, true);
    Result<ColorImage> image = io::load_image_from_memory(header.data(), header.size(), "h.png");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
    EXPECT_EQ(image.status().message(),
              "'h.png' is a corrupt PNG: 33 bytes cannot hold a 8192x8192 image (its pixels take "
              "at least 260111 compressed bytes); the file is truncated");
}

// The most compressible images (every sample 0) of each colour type and depth still decode: zlib
// comes within a few per cent (and the chunks' 100 bytes) of deflate's limit on them, so this
// holds the bound to be one.
TEST(ImageIo, TheMostCompressibleImagesStillDecode) {
    struct Case {
        uint32_t width, height;
        int bit_depth, colour_type;
    };
    for (const Case c : {Case{8192, 1024, 1, 0}, Case{1024, 1024, 8, 6}, Case{4096, 64, 16, 6},
                         Case{2048, 512, 8, 2}, Case{8192, 256, 2, 3}}) {
        testing::PngSpec spec;
        spec.width = c.width, spec.height = c.height;
        spec.bit_depth = c.bit_depth, spec.colour_type = c.colour_type;
        if (c.colour_type == 3) spec.palette = {{10, 20, 30}};
        const size_t samples =
            size_t(c.width) * c.height * size_t(testing::png_channels(c.colour_type));
        const std::vector<uint8_t> png = testing::write_png(spec, std::vector<uint16_t>(samples));
        const uint64_t least = uint64_t(samples) * uint64_t(c.bit_depth) / 8 / 1032;
        EXPECT_LT(png.size(), least + least / 10 + 100) << c.width << "x" << c.height;
        Result<ColorImage> image = io::load_image_from_memory(png.data(), png.size(), "zero.png");
        ASSERT_TRUE(image.ok()) << image.status().message();
        EXPECT_EQ(image->width(), int(c.width));
        const Rgba8 first = image->pixels().front(), last = image->pixels().back();
        EXPECT_EQ(first, last);
        // Cut to just under the bound: refused from its size.
        Result<ColorImage> cut = io::load_image_from_memory(png.data(), size_t(least - 1), "c.png");
        ASSERT_FALSE(cut.ok());
        EXPECT_NE(cut.status().message().find("the file is truncated"), std::string::npos)
            << cut.status().message();
    }
}

TEST(ImageIo, HeaderWithoutPixelsFailsCleanly) {
    const std::vector<uint8_t> png = png_header(16, 16, true);
    Result<ColorImage> image = io::load_image_from_memory(png.data(), png.size(), "header.png");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
    expect_message_has(image.status(), "'header.png'");
}

TEST(ImageIo, MemoryArguments) {
    Result<ColorImage> a = io::load_image_from_memory(nullptr, 10, "null");
    ASSERT_FALSE(a.ok());
    EXPECT_EQ(a.status().code(), ErrorCode::invalid_argument);
    expect_message_has(a.status(), "'null'");
    const uint8_t byte = 0;
    Result<ColorImage> b = io::load_image_from_memory(&byte, 0, "nothing");
    ASSERT_FALSE(b.ok());
    EXPECT_EQ(b.status().code(), ErrorCode::bad_format);
    expect_message_has(b.status(), "'nothing' is empty");
}

TEST(ImageIo, EmptyImageCannotBeEncodedOrSaved) {
    const fs::path dir = scratch_dir();
    Result<std::vector<uint8_t>> png = io::encode_png(ColorImage());
    ASSERT_FALSE(png.ok());
    EXPECT_EQ(png.status().code(), ErrorCode::invalid_argument);
    const Status s = io::save_png(ColorImage(), (dir / "empty.png").string());
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
    EXPECT_TRUE(listing(dir).empty());
}

TEST(ImageIo, SaveIntoMissingDirectoryFails) {
    const fs::path dir = scratch_dir();
    const std::string path = (dir / "no such dir" / "x.png").string();
    const Status s = io::save_png(distinct_image(3, 3), path);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.code(), ErrorCode::io_error);
    expect_message_has(s, "'" + path + "'");
    expect_message_has(s, "No such file or directory");
    EXPECT_TRUE(listing(dir).empty());
}

TEST(ImageIo, SaveWithBadPathsFails) {
    const Status a = io::save_png(distinct_image(2, 2), "");
    EXPECT_EQ(a.code(), ErrorCode::invalid_argument);
    const fs::path dir = scratch_dir();
    const Status b = io::save_png(distinct_image(2, 2), dir.string() + "/");
    EXPECT_EQ(b.code(), ErrorCode::invalid_argument);
    EXPECT_TRUE(listing(dir).empty());
}

TEST(ImageIo, SaveReplacesAnExistingFileAndLeavesNoTemporaryFile) {
    const fs::path dir = scratch_dir();
    const std::string path = (dir / "out.png").string();
    write_bytes(path, std::vector<uint8_t>(5000, 'x'));
    chmod(path.c_str(), 0640);
    const ColorImage first = distinct_image(20, 10);
    ASSERT_TRUE(io::save_png(first, path).ok());
    Result<ColorImage> back = io::load_image(path);
    ASSERT_TRUE(back.ok()) << back.status().message();
    expect_same_pixels(first, *back);
    const ColorImage second = distinct_image(7, 9);
    ASSERT_TRUE(io::save_png(second, path).ok());
    back = io::load_image(path);
    ASSERT_TRUE(back.ok()) << back.status().message();
    expect_same_pixels(second, *back);
    EXPECT_EQ(listing(dir), std::vector<std::string>{"out.png"});
    struct stat st;
    ASSERT_EQ(stat(path.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0640u);  // a replaced file keeps its permissions
}

TEST(ImageIo, NewFileGetsTheUsualPermissions) {
    const fs::path dir = scratch_dir();
    const std::string path = (dir / "new.png").string();
    const mode_t old = umask(022);
    const Status s = io::save_png(distinct_image(2, 2), path);
    umask(old);
    ASSERT_TRUE(s.ok()) << s.message();
    struct stat st;
    ASSERT_EQ(stat(path.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST(ImageIo, FailedSaveKeepsTheOldFile) {
    // The target is a directory: refused before anything is written, and neither the directory
    // nor a temporary file may be left changed.
    const fs::path dir = scratch_dir();
    const fs::path target = dir / "taken.png";
    fs::create_directory(target);
    write_bytes(target / "inside", {1, 2, 3});
    const Status s = io::save_png(distinct_image(4, 4), target.string());
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.code(), ErrorCode::io_error);
    expect_message_has(s, "'" + target.string() + "'");
    EXPECT_EQ(listing(dir), std::vector<std::string>{"taken.png"});
    EXPECT_EQ(listing(target), std::vector<std::string>{"inside"});
}

TEST(ImageIo, RelativePathSavesInTheCurrentDirectory) {
    const fs::path dir = scratch_dir();
    const fs::path old = fs::current_path();
    fs::current_path(dir);
    const Status s = io::save_png(distinct_image(3, 2), "here.png");
    fs::current_path(old);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(listing(dir), std::vector<std::string>{"here.png"});
}

}  // namespace
}  // namespace tessera
