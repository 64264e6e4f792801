#include "tessera/io/image_io.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <new>

#include "image_codecs.h"

namespace tessera::io {

namespace {

using detail::in_quotes;

// The first bytes of data that is neither format, for the message.
std::string leading_bytes(const uint8_t* p, size_t n) {
    static const char digits[] = "0123456789abcdef";
    std::string text;
    for (size_t i = 0; i < std::min<size_t>(n, 4); ++i) {
        if (i) text += ' ';
        text += digits[p[i] >> 4];
        text += digits[p[i] & 15];
    }
    return text;
}

// Empty data, a null pointer, and data that is neither format: what both entry points refuse.
Status check_data(const void* data, size_t size, const std::string& name) {
    if (size == 0) return {ErrorCode::bad_format, in_quotes(name) + " is empty"};
    if (data == nullptr) {
        return {ErrorCode::invalid_argument, "the data of " + in_quotes(name) +
                                                 " is a null pointer (" + std::to_string(size) +
                                                 " bytes)"};
    }
    return Status::success();
}

Status unknown_format(const uint8_t* bytes, size_t size, const std::string& name) {
    return {ErrorCode::bad_format, in_quotes(name) + " is not a PNG or JPEG file (it starts with " +
                                       leading_bytes(bytes, size) + ")"};
}

}  // namespace

// The format is the signature at byte 0, nothing else: no sniffing past leading bytes.
Result<ColorImage> load_image_from_memory(const void* data, size_t size, const std::string& name) {
    if (Status s = check_data(data, size, name); !s.ok()) return s;
    const auto* bytes = static_cast<const uint8_t*>(data);
    if (detail::has_png_signature(bytes, size)) return detail::decode_png(bytes, size, name);
    if (detail::has_jpeg_signature(bytes, size)) return detail::decode_jpeg(bytes, size, name);
    return unknown_format(bytes, size, name);
}

Result<ImageSize> read_image_size(const void* data, size_t size, const std::string& name) {
    if (Status s = check_data(data, size, name); !s.ok()) return s;
    const auto* bytes = static_cast<const uint8_t*>(data);
    if (detail::has_png_signature(bytes, size)) return detail::png_size(bytes, size, name);
    if (detail::has_jpeg_signature(bytes, size)) return detail::jpeg_size(bytes, size, name);
    return unknown_format(bytes, size, name);
}

const char* image_mime_type(std::span<const uint8_t> bytes) {
    if (detail::has_png_signature(bytes.data(), bytes.size())) return "image/png";
    if (detail::has_jpeg_signature(bytes.data(), bytes.size())) return "image/jpeg";
    return nullptr;
}

Result<ColorImage> load_image(const std::string& path) {
    Result<std::vector<uint8_t>> bytes = read_file(path);
    if (!bytes.ok()) return bytes.status();
    return load_image_from_memory(bytes->data(), bytes->size(), path);
}

Result<EncodedPng> encode_png_pieces(const ColorImage& image, const PngOptions& options) {
    if (image.empty()) return {ErrorCode::invalid_argument, "cannot encode an empty image as PNG"};
    return detail::encode_png(image, options);
}

Result<std::vector<uint8_t>> encode_png(const ColorImage& image, const PngOptions& options) {
    Result<EncodedPng> png = encode_png_pieces(image, options);
    if (!png.ok()) return png.status();
    return png->join();
}

Result<std::vector<uint8_t>> EncodedPng::join() const {
    try {
        std::vector<uint8_t> bytes;
        bytes.reserve(size_);
        for (const std::span<const uint8_t> piece : pieces_)
            bytes.insert(bytes.end(), piece.begin(), piece.end());
        return bytes;
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory,
                "cannot join a PNG's " + std::to_string(size_) + " bytes: out of memory"};
    }
}

Status save_png(const ColorImage& image, const std::string& path, const PngOptions& options) {
    if (path.empty()) return {ErrorCode::invalid_argument, "cannot save a PNG to an empty path"};
    Result<EncodedPng> png = encode_png_pieces(image, options);
    if (!png.ok())
        return {png.status().code(),
                "cannot save " + in_quotes(path) + ": " + png.status().message()};
    return write_file(path, png->pieces());
}

}  // namespace tessera::io
