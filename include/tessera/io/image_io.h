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
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tessera/image.h"
#include "tessera/io/files.h"  // read_file, write_file, OutputFiles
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

struct ImageSize {
    int width = 0, height = 0;
};

// The size a PNG or JPEG says it has, from its header alone, without decoding (to know what
// decoding will cost first). Errors as for load_image_from_memory, for the header.
Result<ImageSize> read_image_size(const void* data, size_t size, const std::string& name);

// "image/png" or "image/jpeg" when `bytes` start with that format's signature (the formats the
// loaders read); nullptr otherwise.
const char* image_mime_type(std::span<const uint8_t> bytes);

// How PNGs are written. The default level is 1, Tessera's own deflate encoder made for pixel
// rows: the demo frame in a seventh of zlib level 6's time for a file 18% larger
// (docs/performance.md, "PNG writing").
struct PngOptions {
    int level = 1;    // 0 (stored), 1 (Tessera's encoder), 2-9 (zlib's levels; 9 smallest)
    int threads = 0;  // deflating in parallel; 0: the machine's hardware threads, at most 8
};

namespace detail {
struct EncodedPngBuilder;
}

// A PNG as the encoder made it: the file's bytes in pieces, in order (the strips deflated on
// separate threads, and the chunk framing between them), which OutputFiles::stage and
// write_file write as they are, without the copy that joining them costs.
class EncodedPng {
  public:
    FilePieces pieces() const { return pieces_; }
    size_t size() const { return size_; }
    // The whole file in one buffer; out_of_memory.
    Result<std::vector<uint8_t>> join() const;

  private:
    friend struct detail::EncodedPngBuilder;
    std::vector<std::unique_ptr<uint8_t[]>> buffers_;  // what the pieces point into
    std::vector<std::span<const uint8_t>> pieces_;
    size_t size_ = 0;
};

// Writes `image` as an RGBA8 PNG, whole or not at all, as write_file does (files.h: where it
// lands for a symbolic link, a device or a FIFO; permissions).
Status save_png(const ColorImage& image, const std::string& path, const PngOptions& options = {});

// The bytes of an RGBA8 PNG of `image`; the same bytes for every thread count.
// invalid_argument for an empty image or a level outside 0-9.
Result<std::vector<uint8_t>> encode_png(const ColorImage& image, const PngOptions& options = {});

// The same bytes as encode_png, in pieces.
Result<EncodedPng> encode_png_pieces(const ColorImage& image, const PngOptions& options = {});

}  // namespace tessera::io
