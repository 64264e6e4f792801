// Image files: PNG, JPEG and the other formats stb_image reads, in as RGBA8; PNG out.
//
// Images are RGBA8 with the top row first, as everywhere in Tessera. Nothing here throws or
// aborts: every failure comes back as a Status naming the file and the problem.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tessera/image.h"
#include "tessera/status.h"

namespace tessera::io {

// Reads and decodes an image file. Errors: io_error when the file cannot be opened or read;
// bad_format when it is empty, not an image stb_image can decode, or larger than
// kMaxImageSize in either direction (checked from the header before anything is decoded).
Result<ColorImage> load_image(const std::string& path);

// Decodes an image held in memory (an image embedded in another file, say); `name` stands for
// it in error messages. Errors as for load_image; a null `data` with a non-zero size is
// invalid_argument.
Result<ColorImage> load_image_from_memory(const void* data, size_t size, const std::string& name);

// Writes `image` as an RGBA8 PNG. The file is written in full to a temporary file in the same
// directory and then renamed over `path`, so a failure never leaves a half-written file and
// never damages an existing one (the temporary file is removed). A new file gets permissions
// 0666 less the umask; a replaced file keeps its permissions. A symbolic link at `path` is
// replaced by the file, not followed.
Status save_png(const ColorImage& image, const std::string& path);

// The bytes of an RGBA8 PNG of `image`.
Result<std::vector<uint8_t>> encode_png(const ColorImage& image);

// A whole file's bytes (up to 2 GiB). Errors: io_error naming the file and the reason.
Result<std::vector<uint8_t>> read_file(const std::string& path);

// Writes `bytes` as the file `path`, whole or not at all, as save_png does (temporary file in
// the same directory, fsync, rename; permissions and symbolic links as for save_png).
Status write_file(const std::string& path, std::span<const uint8_t> bytes);

}  // namespace tessera::io
