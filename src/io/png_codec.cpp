// PNG through libspng (Debian's libspng0): a decoder written for untrusted input (fuzzed in
// OSS-Fuzz, bounded chunk sizes, checked CRCs and zlib streams) that decodes into the caller's
// buffer, so a refused file never leaves a half-filled image behind.
#include <spng.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#include "image_codecs.h"

namespace tessera::io::detail {

namespace {

struct ContextDeleter {
    void operator()(spng_ctx* ctx) const { spng_ctx_free(ctx); }
};
using Context = std::unique_ptr<spng_ctx, ContextDeleter>;

// Ancillary chunks (text, ICC profiles, EXIF) are never used; these bound what spng keeps of
// them, so that a small file cannot claim gigabytes of metadata.
constexpr size_t kMaxChunkBytes = size_t(16) << 20;
constexpr size_t kMaxChunkCacheBytes = size_t(64) << 20;

std::string reason(int error) {
    if (error == SPNG_EMEM) return "out of memory";
    // spng's own words, which name the chunk or field at fault ("IDAT stream error", ...).
    return spng_strerror(error);
}

Status failure(int error, const std::string& what) {
    return {error == SPNG_EMEM ? ErrorCode::out_of_memory : ErrorCode::bad_format,
            what + ": " + reason(error)};
}

// Deflate codes at most 258 bytes in 2 bits (a length and a distance code of one bit each), so
// a zlib stream never expands more than 1032 times. The image's pixel bits (without the filter
// bytes and row padding, interlaced or not) cannot come out of a file smaller than that: such a
// file is refused before its pixels are allocated, and a header claiming a huge image in a few
// bytes costs nothing.
uint64_t least_png_bytes(const spng_ihdr& ihdr) {
    static constexpr uint64_t kChannels[7] = {1, 0, 3, 1, 2, 0, 4};  // by colour type
    const uint64_t bits = ihdr.color_type < 7 ? kChannels[ihdr.color_type] * ihdr.bit_depth : 0;
    return uint64_t(ihdr.width) * ihdr.height * bits / 8 / 1032;
}

}  // namespace

bool has_png_signature(const uint8_t* data, size_t size) {
    static const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    return size >= 8 && std::memcmp(data, signature, 8) == 0;
}

Result<ImageSize> png_size(const uint8_t* data, size_t size, const std::string& name) {
    Context ctx(spng_ctx_new(0));
    if (!ctx)
        return {ErrorCode::out_of_memory, "cannot decode " + in_quotes(name) + ": out of memory"};
    const std::string corrupt = in_quotes(name) + " is a corrupt PNG";
    if (int e = spng_set_png_buffer(ctx.get(), data, size)) return failure(e, corrupt);
    spng_ihdr ihdr{};
    if (int e = spng_get_ihdr(ctx.get(), &ihdr)) return failure(e, corrupt);
    if (ihdr.width > uint32_t(kMaxImageSize) || ihdr.height > uint32_t(kMaxImageSize))
        return too_large(name, ihdr.width, ihdr.height);
    return ImageSize{int(ihdr.width), int(ihdr.height)};
}

Result<ColorImage> decode_png(const uint8_t* data, size_t size, const std::string& name) {
    Context ctx(spng_ctx_new(0));
    if (!ctx)
        return {ErrorCode::out_of_memory, "cannot decode " + in_quotes(name) + ": out of memory"};
    const std::string corrupt = in_quotes(name) + " is a corrupt PNG";
    if (int e = spng_set_chunk_limits(ctx.get(), kMaxChunkBytes, kMaxChunkCacheBytes))
        return failure(e, corrupt);
    if (int e = spng_set_png_buffer(ctx.get(), data, size)) return failure(e, corrupt);
    spng_ihdr ihdr{};
    if (int e = spng_get_ihdr(ctx.get(), &ihdr)) return failure(e, corrupt);
    if (ihdr.width > uint32_t(kMaxImageSize) || ihdr.height > uint32_t(kMaxImageSize))
        return too_large(name, ihdr.width, ihdr.height);
    if (const uint64_t least = least_png_bytes(ihdr); size < least) {
        return {ErrorCode::bad_format,
                corrupt + ": " + std::to_string(size) + " bytes cannot hold a " +
                    std::to_string(ihdr.width) + "x" + std::to_string(ihdr.height) +
                    " image (its pixels take at least " + std::to_string(least) +
                    " compressed bytes); the file is truncated"};
    }

    Result<ColorImage> image = ColorImage::create(int(ihdr.width), int(ihdr.height));
    if (!image.ok()) return image.status();
    const size_t bytes = image->pixels().size() * sizeof(Rgba8);
    size_t needed = 0;
    if (int e = spng_decoded_image_size(ctx.get(), SPNG_FMT_RGBA8, &needed))
        return failure(e, corrupt);
    if (needed != bytes) {
        return {ErrorCode::bad_format, corrupt + ": it decodes to " + std::to_string(needed) +
                                           " bytes where " + std::to_string(bytes) +
                                           " were expected"};
    }
    // tRNS applied, as every viewer does; no gamma correction (textures are used as stored).
    if (int e = spng_decode_image(ctx.get(), image->pixels().data(), bytes, SPNG_FMT_RGBA8,
                                  SPNG_DECODE_TRNS))
        return failure(e, corrupt);
    // The rest of the file up to IEND: spng stops reading the image data at its last row, and
    // only here checks the data's CRC (and everything after it), so damage is still refused.
    if (int e = spng_decode_chunks(ctx.get())) return failure(e, corrupt);
    return image;
}

}  // namespace tessera::io::detail
