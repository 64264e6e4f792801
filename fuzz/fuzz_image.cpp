// Image loader fuzzing: the bytes are an image file (PNG or JPEG; anything else must be
// refused), decoded by io::load_image_from_memory; an image of up to a megapixel (bigger ones only
// cost time) must decode to the same pixels through io::load_image from a file, makes a Texture
// with its mip chain whose every level has the halved size, and (up to 256x256) survives a PNG
// round trip unchanged.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "tessera/io/image_io.h"
#include "tessera/texture.h"

namespace {

using namespace tessera;

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "fuzz_image: %s\n", what);
    std::abort();
}

bool same_pixels(const ColorImage& a, const ColorImage& b) {
    if (a.width() != b.width() || a.height() != b.height()) return false;
    for (size_t i = 0; i < a.pixels().size(); ++i)
        if (!(a.pixels()[i] == b.pixels()[i])) return false;
    return true;
}

void check_texture(const ColorImage& image) {
    Result<Texture> texture = Texture::from_image(image, true);
    if (!texture.ok()) {
        fuzz::require_explained(texture.status(), "Texture::from_image");
        return;
    }
    int w = image.width(), h = image.height();
    for (int level = 0; level < texture->level_count(); ++level) {
        if (texture->width(level) != w || texture->height(level) != h)
            fail("a mip level does not have the halved size");
        if (w == 1 && h == 1 && level + 1 != texture->level_count())
            fail("the mip chain goes on past 1x1");
        w = w > 1 ? w / 2 : 1;
        h = h > 1 ? h / 2 : 1;
    }
    const TextureView view = texture->view();
    if (view.level_count != texture->level_count()) fail("the view has another level count");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string path = fuzz::scratch_dir() + "/image";
    Result<ColorImage> from_memory = io::load_image_from_memory(data, size, "input");
    if (!from_memory.ok()) fuzz::require_explained(from_memory.status(), "load_image_from_memory");
    // A few KiB can make a valid multi-megapixel image (deflate packs a flat PNG 1000:1); the code
    // below is the same for every size, so big ones only cost time (seconds under ASan).
    if (from_memory.ok() &&
        size_t(from_memory->width()) * size_t(from_memory->height()) > 1024 * 1024)
        return 0;
    fuzz::write_file_or_die(path, data, size);
    Result<ColorImage> from_file = io::load_image(path);
    if (from_file.ok() != from_memory.ok()) fail("load_image and load_image_from_memory disagree");
    if (!from_file.ok()) {
        fuzz::require_explained(from_file.status(), "load_image");
        return 0;
    }
    if (!same_pixels(*from_file, *from_memory)) fail("file and memory decode to other pixels");
    check_texture(*from_file);
    // Encoding is slow for big images; the round trip is about pixels, not size.
    if (size_t(from_file->width()) * size_t(from_file->height()) > 256 * 256) return 0;
    Result<std::vector<uint8_t>> png = io::encode_png(*from_file);
    if (!png.ok()) {
        fuzz::require_explained(png.status(), "encode_png");
        return 0;
    }
    Result<ColorImage> again = io::load_image_from_memory(png->data(), png->size(), "encoded");
    if (!again.ok() || !same_pixels(*from_file, *again)) fail("the PNG round trip changed pixels");
    return 0;
}
