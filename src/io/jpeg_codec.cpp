// JPEG through libjpeg-turbo (Debian's libjpeg62-turbo): the reference decoder, fuzzed in
// OSS-Fuzz under MemorySanitizer, and much faster than stb_image.
//
// libjpeg does not stop at damaged data: it warns, substitutes (zero coefficients for a file
// that ends early, a resynchronisation after a bad Huffman code) and goes on. Here every warning
// that means image data was lost or invented refuses the file, so a picture is either the
// file's own or an error. Warnings about metadata only (an unknown JFIF revision or Adobe
// transform code, a bad ICC marker) are no reason to refuse a picture, and are not.
//
// libjpeg reports errors by calling error_exit, which must not return: it longjmps back here.
// The functions that call setjmp hold nothing with a destructor, so nothing is skipped.
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>

// clang-format off
#include <jpeglib.h>
#include <jerror.h>
// clang-format on

#include "image_codecs.h"

namespace tessera::io::detail {

namespace {

// A progressive file of thousands of tiny scans takes minutes to decode; no encoder writes more
// than a few dozen (TurboJPEG's own limit is 500).
constexpr int kMaxScans = 500;

struct Decoder {
    jpeg_decompress_struct info;
    jpeg_error_mgr errors;
    jpeg_progress_mgr progress;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];  // why decoding stopped
    bool failed;
};

Decoder& decoder_of(j_common_ptr info) {
    // `info` is the first member of Decoder.
    return *reinterpret_cast<Decoder*>(info);
}

[[noreturn]] void stop(j_common_ptr info) {
    Decoder& d = decoder_of(info);
    if (!d.failed) (*info->err->format_message)(info, d.message);
    d.failed = true;
    std::longjmp(d.jump, 1);
}

bool is_metadata_warning(int code) {
    return code == JWRN_JFIF_MAJOR || code == JWRN_ADOBE_XFORM || code == JWRN_BOGUS_ICC;
}

// Level -1 is a warning; higher levels are trace messages, which are ignored.
void on_message(j_common_ptr info, int level) {
    if (level == -1 && !is_metadata_warning(info->err->msg_code)) stop(info);
}

void on_progress(j_common_ptr info) {
    auto* d = reinterpret_cast<j_decompress_ptr>(info);
    if (d->input_scan_number > kMaxScans) {
        Decoder& decoder = decoder_of(info);
        std::snprintf(decoder.message, sizeof decoder.message,
                      "it has more than %d scans (a progressive file built to take minutes)",
                      kMaxScans);
        decoder.failed = true;
        std::longjmp(decoder.jump, 1);
    }
}

void start(Decoder& d) {
    std::memset(&d, 0, sizeof d);
    d.info.err = jpeg_std_error(&d.errors);
    d.errors.error_exit = stop;
    d.errors.emit_message = on_message;
    d.progress.progress_monitor = on_progress;
}

// The header, up to the first scan. False with d.message set when the data is refused.
bool read_header(Decoder& d, const uint8_t* data, size_t size) {
    if (setjmp(d.jump)) return false;
    jpeg_create_decompress(&d.info);
    d.info.progress = &d.progress;
    jpeg_mem_src(&d.info, data, static_cast<unsigned long>(size));
    // TRUE: a tables-only datastream (no image) is an error.
    jpeg_read_header(&d.info, TRUE);
    return true;
}

// Every row into `pixels` (width * height RGBA8, rows top first).
bool read_pixels(Decoder& d, uint8_t* pixels) {
    if (setjmp(d.jump)) return false;
    d.info.out_color_space = JCS_EXT_RGBA;  // greyscale is widened, alpha set to 255
    jpeg_start_decompress(&d.info);
    const size_t stride = size_t(d.info.output_width) * 4;
    while (d.info.output_scanline < d.info.output_height) {
        JSAMPROW row = pixels + size_t(d.info.output_scanline) * stride;
        jpeg_read_scanlines(&d.info, &row, 1);
    }
    jpeg_finish_decompress(&d.info);  // reads to EOI: damage after the last row counts too
    return true;
}

struct DecoderCleanup {
    Decoder& d;
    ~DecoderCleanup() { jpeg_destroy_decompress(&d.info); }
};

}  // namespace

bool has_jpeg_signature(const uint8_t* data, size_t size) {
    return size >= 3 && data[0] == 0xff && data[1] == 0xd8 && data[2] == 0xff;
}

Result<ImageSize> jpeg_size(const uint8_t* data, size_t size, const std::string& name) {
    Decoder d;
    start(d);
    DecoderCleanup cleanup{d};
    if (!read_header(d, data, size))
        return Status{ErrorCode::bad_format, in_quotes(name) + " is a corrupt JPEG: " + d.message};
    const JDIMENSION width = d.info.image_width, height = d.info.image_height;
    if (width > JDIMENSION(kMaxImageSize) || height > JDIMENSION(kMaxImageSize))
        return too_large(name, width, height);
    return ImageSize{int(width), int(height)};
}

Result<ColorImage> decode_jpeg(const uint8_t* data, size_t size, const std::string& name) {
    Decoder d;
    start(d);
    DecoderCleanup cleanup{d};
    const auto refused = [&]() -> Status {
        const bool memory = d.errors.msg_code == JERR_OUT_OF_MEMORY;
        return {memory ? ErrorCode::out_of_memory : ErrorCode::bad_format,
                memory ? "cannot decode " + in_quotes(name) + ": " + d.message
                       : in_quotes(name) + " is a corrupt JPEG: " + d.message};
    };
    if (!read_header(d, data, size)) return refused();
    const JDIMENSION width = d.info.image_width, height = d.info.image_height;
    if (width > JDIMENSION(kMaxImageSize) || height > JDIMENSION(kMaxImageSize))
        return too_large(name, width, height);
    if (d.info.jpeg_color_space == JCS_CMYK || d.info.jpeg_color_space == JCS_YCCK) {
        return {ErrorCode::bad_format,
                in_quotes(name) + " is a CMYK JPEG; only greyscale and colour JPEGs are read"};
    }
    Result<ColorImage> image = ColorImage::create(int(width), int(height));
    if (!image.ok()) return image.status();
    if (!read_pixels(d, reinterpret_cast<uint8_t*>(image->pixels().data()))) return refused();
    return image;
}

}  // namespace tessera::io::detail
