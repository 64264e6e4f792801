// Loading and saving image files through stb.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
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

namespace fs = std::filesystem;

// A fresh directory per test, so tests can run in parallel and can list what they leave.
fs::path scratch_dir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path dir = fs::path(TESSERA_TEST_TMPDIR) / "io" /
                         (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::vector<std::string> listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
    std::sort(names.begin(), names.end());
    return names;
}

void write_bytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

std::vector<uint8_t> read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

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
    ASSERT_NE(stbi_write_jpg(path.c_str(), w, h, 3, rgb.data(), 95), 0);
    Result<ColorImage> image = io::load_image(path);
    ASSERT_TRUE(image.ok()) << image.status().message();
    ASSERT_EQ(image->width(), w);
    ASSERT_EQ(image->height(), h);
    int worst = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const Rgba8 p = image->at(x, y);
            const uint8_t* q = &rgb[(size_t(y) * w + x) * 3];
            worst =
                std::max({worst, std::abs(p.r - q[0]), std::abs(p.g - q[1]), std::abs(p.b - q[2])});
            ASSERT_EQ(p.a, 255);
        }
    }
    EXPECT_LE(worst, 12);
    // Top row first: the green gradient grows downwards.
    EXPECT_LT(image->at(10, 2).g, image->at(10, h - 3).g);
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
    expect_message_has(image.status(), "'" + path.string() + "' is not an image stb can read: ");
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
        if (keep == png->size() - 12 && image.ok()) continue;  // stb may not need IEND
        ASSERT_FALSE(image.ok()) << keep << " bytes";
        EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
        expect_message_has(image.status(), "'" + path.string() + "'");
    }
}

TEST(ImageIo, HugeHeaderIsRefusedBeforeDecoding) {
    for (bool good_crc : {true, false}) {
        const std::vector<uint8_t> png = png_header(100000, 100000, good_crc);
        Result<ColorImage> image = io::load_image_from_memory(png.data(), png.size(), "x.png");
        ASSERT_FALSE(image.ok());
        EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
        EXPECT_EQ(image.status().message(), "'x.png' is 100000x100000, larger than 8192x8192");
    }
    const std::vector<uint8_t> png = png_header(9000, 9000, true);
    Result<ColorImage> image = io::load_image_from_memory(png.data(), png.size(), "x.png");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().message(), "'x.png' is 9000x9000, larger than 8192x8192");
    // Wider than the limit only in one direction.
    const std::vector<uint8_t> wide = png_header(8193, 1, true);
    image = io::load_image_from_memory(wide.data(), wide.size(), "wide.png");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().message(), "'wide.png' is 8193x1, larger than 8192x8192");
}

TEST(ImageIo, HugeJpegHeaderIsRefusedBeforeDecoding) {
    // SOI, an APP0 segment to skip, then a baseline SOF claiming 20000 x 30000.
    const std::vector<uint8_t> jpeg = {0xff, 0xd8, 0xff, 0xe0, 0x00, 0x04, 0x00, 0x00, 0xff,
                                       0xc0, 0x00, 0x11, 0x08, 0x75, 0x30, 0x4e, 0x20, 0x03,
                                       0x01, 0x22, 0x00, 0x02, 0x11, 0x01, 0x03, 0x11, 0x01};
    Result<ColorImage> image = io::load_image_from_memory(jpeg.data(), jpeg.size(), "big.jpg");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
    EXPECT_EQ(image.status().message(), "'big.jpg' is 20000x30000, larger than 8192x8192");
}

TEST(ImageIo, CorruptPngHeaderSaysWhatItLooksLike) {
    std::vector<uint8_t> png = png_header(16, 16, true);
    png[24] = 7;  // bit depth 7 does not exist
    Result<ColorImage> image = io::load_image_from_memory(png.data(), png.size(), "odd.png");
    ASSERT_FALSE(image.ok());
    EXPECT_EQ(image.status().code(), ErrorCode::bad_format);
    expect_message_has(image.status(), "'odd.png' is not an image stb can read: ");
    expect_message_has(image.status(), "PNG");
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
    // The target is a directory: everything up to the rename works, the rename fails, and
    // neither the directory nor a temporary file may be left changed.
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
