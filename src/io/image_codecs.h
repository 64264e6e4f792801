// The decoders and the encoder behind image_io.h, one file each, each wrapping a Debian library
// made for hostile input: libspng for PNG (png_codec.cpp), libjpeg-turbo for JPEG
// (jpeg_codec.cpp); PNG out is deflated over several threads (png_writer.cpp), by Tessera's own
// encoder (deflate_encoder.h) or zlib. Each decodes into a ColorImage that it allocates itself and
// fills in full, or refuses the data: no pixel of a returned image is left undefined.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tessera/image.h"
#include "tessera/io/image_io.h"
#include "tessera/status.h"

namespace tessera::io::detail {

bool has_png_signature(const uint8_t* data, size_t size);
bool has_jpeg_signature(const uint8_t* data, size_t size);

// `name` stands for the data in messages. Both refuse a size above kMaxImageSize in either
// direction from the header, before anything large is allocated.
Result<ColorImage> decode_png(const uint8_t* data, size_t size, const std::string& name);
Result<ColorImage> decode_jpeg(const uint8_t* data, size_t size, const std::string& name);

// The size from the header alone (nothing large is allocated); errors as for decoding.
Result<ImageSize> png_size(const uint8_t* data, size_t size, const std::string& name);
Result<ImageSize> jpeg_size(const uint8_t* data, size_t size, const std::string& name);

// png_writer.cpp: in parallel.
Result<EncodedPng> encode_png(const ColorImage& image, const PngOptions& options);

// 'name', for messages.
inline std::string in_quotes(const std::string& name) { return "'" + name + "'"; }

inline Status too_large(const std::string& name, uint64_t width, uint64_t height) {
    return {ErrorCode::bad_format, in_quotes(name) + " is " + std::to_string(width) + "x" +
                                       std::to_string(height) + ", larger than " +
                                       std::to_string(kMaxImageSize) + "x" +
                                       std::to_string(kMaxImageSize)};
}

}  // namespace tessera::io::detail
