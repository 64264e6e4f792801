// A glTF's images are decoded on several threads (LoadOptions::threads): the scene, the order
// of its images and the first error reported are the same for every thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "eight_images_scene.h"
#include "scene/gltf_writer.h"
#include "scene/scene_io.h"
#include "tessera/io/image_io.h"

namespace tessera::scene {
namespace {

namespace fs = std::filesystem;

// Image i is (i + 1) x (2i + 1) pixels of one colour of its own.
void write_distinct_images(const fs::path& dir) {
    for (int i = 0; i < 8; ++i) {
        ColorImage image = ColorImage::create(i + 1, 2 * i + 1).value();
        for (Rgba8& p : image.pixels()) p = {uint8_t(30 * i), uint8_t(255 - 20 * i), 7, 255};
        ASSERT_TRUE(
            io::save_png(image, (dir / ("big" + std::to_string(i) + ".png")).string()).ok());
    }
}

TEST(ParallelImages, TheSceneIsTheSameForEveryThreadCount) {
    const fs::path dir = gltf_test::scratch_dir();
    const fs::path gltf = scene_test::write_eight_images_scene(dir, {});
    write_distinct_images(dir);
    for (int threads : {1, 2, 3, 8}) {
        SCOPED_TRACE(threads);
        LoadOptions options;
        options.threads = threads;
        const Result<Scene> scene = load_gltf(gltf.string(), options);
        ASSERT_TRUE(scene.ok()) << scene.status().message();
        ASSERT_EQ(scene->images.size(), 8u);
        for (int m = 0; m < 8; ++m) {
            const int image = scene->materials[size_t(m)].base_color_image;
            ASSERT_EQ(image, m);  // in glTF index order
            const ColorImage& pixels = scene->images[size_t(image)].pixels;
            EXPECT_EQ(pixels.width(), m + 1);
            EXPECT_EQ(pixels.height(), 2 * m + 1);
            EXPECT_EQ(pixels.at(0, 0).r, uint8_t(30 * m));
        }
    }
}

TEST(ParallelImages, TheFirstBadImageIsReportedForEveryThreadCount) {
    const fs::path dir = gltf_test::scratch_dir();
    const fs::path gltf = scene_test::write_eight_images_scene(dir, {});
    write_distinct_images(dir);
    // Images 2 and 5 keep a valid header (they pass the budget check) and lose their pixels.
    for (int bad : {5, 2}) {
        const fs::path path = dir / ("big" + std::to_string(bad) + ".png");
        const std::vector<uint8_t> png =
            io::encode_png(ColorImage::create(bad + 1, 2 * bad + 1).value()).value();
        std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), 40);
    }
    for (int threads : {1, 2, 8}) {
        LoadOptions options;
        options.threads = threads;
        const Result<Scene> scene = load_gltf(gltf.string(), options);
        ASSERT_FALSE(scene.ok());
        EXPECT_NE(scene.status().message().find("image 2"), std::string::npos)
            << threads << " threads: " << scene.status().message();
    }
}

// Without keep_encoded_images the pixels are the same and the files' bytes are not kept; with
// it (the default) each image keeps its file's bytes, a PNG that decodes to its pixels.
TEST(ParallelImages, TheFilesBytesAreKeptOnlyWhenAskedFor) {
    const fs::path dir = gltf_test::scratch_dir();
    const fs::path gltf = scene_test::write_eight_images_scene(dir, {});
    write_distinct_images(dir);
    LoadOptions options;
    const Result<Scene> kept = load_gltf(gltf.string(), options);
    options.keep_encoded_images = false;
    const Result<Scene> dropped = load_gltf(gltf.string(), options);
    ASSERT_TRUE(kept.ok()) << kept.status().message();
    ASSERT_TRUE(dropped.ok()) << dropped.status().message();
    ASSERT_EQ(kept->images.size(), dropped->images.size());
    for (size_t i = 0; i < kept->images.size(); ++i) {
        const SceneImage &a = kept->images[i], &b = dropped->images[i];
        EXPECT_TRUE(b.encoded.empty()) << i;
        EXPECT_EQ(a.mime_type, b.mime_type) << i;
        ASSERT_EQ(a.pixels.width(), b.pixels.width()) << i;
        EXPECT_TRUE(std::equal(a.pixels.pixels().begin(), a.pixels.pixels().end(),
                               b.pixels.pixels().begin()))
            << i;
        const Result<ColorImage> decoded =
            io::load_image_from_memory(a.encoded.data(), a.encoded.size(), "kept");
        ASSERT_TRUE(decoded.ok()) << i;
        EXPECT_TRUE(std::equal(a.pixels.pixels().begin(), a.pixels.pixels().end(),
                               decoded->pixels().begin()))
            << i;
    }
}

}  // namespace
}  // namespace tessera::scene
