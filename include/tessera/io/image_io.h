// Image files: PNG and JPEG in, as RGBA8; PNG out.
//
// Images are RGBA8 with the top row first, as everywhere in Tessera. Nothing here throws or
// aborts: every failure comes back as a Status naming the file and the problem. The decoders
// (libspng, libjpeg-turbo) are made for untrusted input: a file is decoded whole, every pixel of
// a returned image comes from the file, and data that is truncated or corrupt anywhere (a bad
// CRC or zlib stream, entropy-coded data that ends early) is refused rather than patched.
// Greyscale, palette, 16-bit and interlaced PNGs, and greyscale, colour and progressive JPEGs,
// are read; PNG transparency (tRNS) becomes alpha, JPEGs are opaque; gamma is not applied.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tessera/image.h"
#include "tessera/status.h"

namespace tessera::io {

// Reads and decodes an image file; the format is the signature at its first byte. Errors:
// io_error when the file cannot be opened or read; bad_format when it is empty, neither a PNG
// nor a JPEG, corrupt or truncated, a CMYK JPEG, or larger than kMaxImageSize in either
// direction (checked from the header before the image is allocated); out_of_memory.
Result<ColorImage> load_image(const std::string& path);

// Decodes an image held in memory (an image embedded in another file, say); `name` stands for
// it in error messages. Errors as for load_image; a null `data` with a non-zero size is
// invalid_argument.
Result<ColorImage> load_image_from_memory(const void* data, size_t size, const std::string& name);

// "image/png" or "image/jpeg" when `bytes` start with that format's signature (the formats the
// loaders read); nullptr otherwise.
const char* image_mime_type(std::span<const uint8_t> bytes);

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
