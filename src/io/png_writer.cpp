// PNG out, deflated in parallel into one valid zlib stream (the way pigz does it): the filtered
// rows are cut into strips of 256 KiB or 1 MiB; each strip is deflated on its own, with the
// previous strip's last 32 KiB as its dictionary (so the file is nearly as small as one stream's),
// and ended with a sync flush, which leaves the stream on a byte boundary; the last strip finishes
// the stream; the strips' Adler-32s combine into the stream's. Strips do not depend on the
// thread count, so the file's bytes do not either. Level 1, the default, deflates with
// Tessera's own encoder for pixel rows (deflate_encoder.h); the other levels with zlib's.
//
// Rows are filtered with Sub or Up, whichever gives the smaller sum of absolute (signed)
// bytes, the heuristic libpng and libspng use; the other three filters rarely win on rendered
// frames and cost a pass each (docs/performance.md, "PNG writing").
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "deflate_encoder.h"
#include "image_codecs.h"

namespace tessera::io::detail {
namespace {

// Filtered bytes a strip aims at: zlib's strips are larger, as each begins with its dictionary
// hashed again; ours are smaller, so that a thread's buffers touch fewer fresh pages (which cost
// microseconds each on a VM) and two threads share the strips more evenly.
constexpr size_t kZlibStripBytes = size_t(1) << 20;
constexpr size_t kOwnStripBytes = size_t(1) << 18;
constexpr size_t kWindow = size_t(1) << 15;  // deflate's window: the dictionary's size
// A strip is one IDAT chunk, which PNG allows up to 2^31 - 1 bytes: a strip of kZlibStripBytes
// and a row of the widest image (the longest) deflates to far less.
static_assert(kZlibStripBytes + 4 * size_t(kMaxImageSize) + 1 < (size_t(1) << 30));
constexpr int kOwnEncoderLevel = 1;  // DeflateEncoder's; every other level is zlib's

// Filters row `y` into out[0] (the filter type) and out[1..row_bytes]: the costs of Sub and Up
// summed in one pass, the winner written in a second.
void filter_row(const uint8_t* image, size_t row_bytes, int y, uint8_t* out) {
    constexpr size_t bpp = 4;
    const uint8_t* row = image + size_t(y) * row_bytes;
    const uint8_t* above = y > 0 ? row - row_bytes : nullptr;
    uint32_t sub_cost = 0, up_cost = 0;
    for (size_t i = 0; i < row_bytes; ++i) {
        sub_cost += uint32_t(std::abs(int(int8_t(row[i] - (i >= bpp ? row[i - bpp] : 0)))));
        up_cost += uint32_t(std::abs(int(int8_t(row[i] - (above ? above[i] : 0)))));
    }
    uint8_t* f = out + 1;
    if (above && up_cost < sub_cost) {
        out[0] = 2;  // Up
        for (size_t i = 0; i < row_bytes; ++i) f[i] = uint8_t(row[i] - above[i]);
    } else {
        out[0] = 1;  // Sub
        for (size_t i = 0; i < bpp && i < row_bytes; ++i) f[i] = row[i];
        for (size_t i = bpp; i < row_bytes; ++i) f[i] = uint8_t(row[i] - row[i - bpp]);
    }
}

struct Strip {
    int first_row = 0, rows = 0;
    std::unique_ptr<uint8_t[]> deflated;  // not zero-filled: only what deflate writes is touched
    size_t deflated_size = 0;
    uint32_t adler = 1;
    uint32_t crc = 0;  // of the deflated bytes alone, for their IDAT's CRC
    int error = Z_OK;  // a zlib error, or Z_MEM_ERROR for a failed allocation
};

// One thread's part: strips taken in turn, each filtered with the rows before it filtered again
// for its dictionary (a row's filtering depends only on it and the row above), and deflated by
// the thread's one encoder: ours, on the whole strip at once, or zlib's, fed row by row.
class StripWorker {
  public:
    StripWorker(const ColorImage& image, int level, size_t rows_before)
        : image_(reinterpret_cast<const uint8_t*>(image.pixels().data())),
          row_bytes_(size_t(image.width()) * 4),
          level_(level),
          rows_before_(rows_before) {}
    ~StripWorker() {
        if (ready_) deflateEnd(&z_);
    }
    StripWorker(const StripWorker&) = delete;
    StripWorker& operator=(const StripWorker&) = delete;

    void run(Strip& s, bool last) {
        if (level_ == kOwnEncoderLevel)
            run_own_encoder(s, last);
        else
            run_zlib(s, last);
    }

  private:
    // The whole strip filtered, after the rows before it, for DeflateEncoder.
    void run_own_encoder(Strip& s, bool last) {
        const size_t line = row_bytes_ + 1;
        const int from = std::max(0, s.first_row - int(rows_before_));
        const size_t dict_bytes = size_t(s.first_row - from) * line;
        const size_t strip_bytes = size_t(s.rows) * line;
        try {
            if (window_size_ < dict_bytes + strip_bytes) {
                window_size_ = dict_bytes + strip_bytes;
                window_.reset(new uint8_t[window_size_]);  // not zero-filled: filtered in full
            }
            if (!own_) own_.emplace(line);
        } catch (const std::bad_alloc&) {
            s.error = Z_MEM_ERROR;
            return;
        }
        for (int y = from; y < s.first_row + s.rows; ++y)
            filter_row(image_, row_bytes_, y, window_.get() + size_t(y - from) * line);
        s.deflated.reset(new (std::nothrow) uint8_t[DeflateEncoder::bound(strip_bytes)]);
        if (!s.deflated) {
            s.error = Z_MEM_ERROR;
            return;
        }
        s.adler =
            uint32_t(adler32_z(adler32_z(0, nullptr, 0), window_.get() + dict_bytes, strip_bytes));
        s.deflated_size = own_->deflate(window_.get(), dict_bytes, dict_bytes + strip_bytes, last,
                                        s.deflated.get());
        s.crc = uint32_t(crc32_z(0, s.deflated.get(), s.deflated_size));
    }

    void run_zlib(Strip& s, bool last) {
        const size_t line = row_bytes_ + 1;
        const int from = std::max(0, s.first_row - int(rows_before_));
        try {
            rows_.resize(size_t(s.first_row - from + 1) * line);
        } catch (const std::bad_alloc&) {
            s.error = Z_MEM_ERROR;
            return;
        }
        // Raw deflate (negative window bits): the zlib header and the Adler-32 are written once
        // for the whole stream, around the strips.
        if (!ready_) {
            if ((s.error = deflateInit2(&z_, level_, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY)) !=
                Z_OK)
                return;
            ready_ = true;
        } else if ((s.error = deflateReset(&z_)) != Z_OK) {
            return;
        }
        // The dictionary: the previous strip's last rows, filtered again.
        for (int y = from; y < s.first_row; ++y)
            filter_row(image_, row_bytes_, y, rows_.data() + size_t(y - from) * line);
        const size_t dict_bytes = size_t(s.first_row - from) * line;
        if (dict_bytes > 0 && level_ > 0) {
            const size_t dict = std::min(kWindow, dict_bytes);
            deflateSetDictionary(&z_, rows_.data() + dict_bytes - dict, uInt(dict));
        }
        const size_t bound = deflateBound(&z_, uLong(size_t(s.rows) * line)) + 16;  // + flush
        s.deflated.reset(new (std::nothrow) uint8_t[bound]);
        if (!s.deflated) {
            s.error = Z_MEM_ERROR;
            return;
        }
        z_.next_out = s.deflated.get();
        z_.avail_out = uInt(bound);
        // Row by row: only one filtered row is held (the memory a frame's worth would take is
        // paid for in page faults on every run).
        uint8_t* row = rows_.data() + dict_bytes;
        uLong adler = adler32_z(0, nullptr, 0);
        for (int y = s.first_row; y < s.first_row + s.rows; ++y) {
            filter_row(image_, row_bytes_, y, row);
            adler = adler32_z(adler, row, line);
            const bool end = y + 1 == s.first_row + s.rows;
            z_.next_in = row;
            z_.avail_in = uInt(line);
            const int r = deflate(&z_, !end ? Z_NO_FLUSH : last ? Z_FINISH : Z_SYNC_FLUSH);
            if (r == Z_STREAM_ERROR || z_.avail_in != 0 || (end && last && r != Z_STREAM_END)) {
                s.error = r == Z_OK ? Z_BUF_ERROR : r;
                return;
            }
        }
        s.adler = uint32_t(adler);
        s.deflated_size = bound - z_.avail_out;
        s.crc = uint32_t(crc32_z(0, s.deflated.get(), s.deflated_size));
    }

    const uint8_t* image_;
    size_t row_bytes_;
    int level_;
    size_t rows_before_;
    z_stream z_{};
    bool ready_ = false;
    std::optional<DeflateEncoder> own_;
    std::vector<uint8_t> rows_;          // zlib: the dictionary's rows, then the row being deflated
    std::unique_ptr<uint8_t[]> window_;  // ours: the dictionary's rows, then the whole strip
    size_t window_size_ = 0;
};

// Runs every strip on up to `threads` threads, the caller among them, each with its own worker.
void deflate_strips(const ColorImage& image, int level, std::vector<Strip>& strips, int threads) {
    const size_t line = size_t(image.width()) * 4 + 1;
    const size_t rows_before = (kWindow + line - 1) / line;
    std::atomic<size_t> next{0};
    const auto work = [&] {
        StripWorker worker(image, level, rows_before);
        for (size_t i; (i = next.fetch_add(1)) < strips.size();)
            worker.run(strips[i], i + 1 == strips.size());
    };
    std::vector<std::thread> helpers;
    const int extra = int(std::min<size_t>(size_t(std::max(threads, 1)), strips.size())) - 1;
    try {
        for (int t = 0; t < extra; ++t) helpers.emplace_back(work);
    } catch (const std::exception&) {
        // No more threads to be had: the ones started (and this one) do the rest.
    }
    work();
    for (std::thread& t : helpers) t.join();
}

// Big-endian, as PNG stores its numbers.
uint8_t* put_u32(uint8_t* out, uint32_t v) {
    for (int i = 0; i < 4; ++i) out[i] = uint8_t(v >> (24 - 8 * i));
    return out + 4;
}

}  // namespace

// The file as pieces: the framing (signature, IHDR, each IDAT's length, type and CRC, IEND)
// written into one small buffer, the strips' deflated bytes left where their threads put them.
struct EncodedPngBuilder {
    static Result<EncodedPng> build(const ColorImage& image, int level, std::vector<Strip>& strips,
                                    const std::string& what) {
        const size_t line = size_t(image.width()) * 4 + 1;
        uint32_t adler = 1;
        for (const Strip& s : strips) {
            if (s.error == Z_MEM_ERROR) return {ErrorCode::out_of_memory, what + ": out of memory"};
            if (s.error != Z_OK && s.error != Z_STREAM_END)
                return {ErrorCode::invalid_argument,
                        what + ": zlib error " + std::to_string(s.error)};
            adler = uint32_t(adler32_combine(adler, s.adler, z_off_t(size_t(s.rows) * line)));
        }
        // The zlib header: deflate with a 32 KiB window, FLEVEL from the level, and the check
        // bits that make it a multiple of 31 (RFC 1950); the Adler-32 of all rows at the end.
        const int flevel = level < 2 ? 0 : level < 6 ? 1 : level == 6 ? 2 : 3;
        const uint8_t cmf = 0x78;
        const uint8_t flg = uint8_t((flevel << 6) + (31 - (cmf * 256 + (flevel << 6)) % 31) % 31);

        EncodedPng png;
        const size_t framing_size = 8 + 25 + strips.size() * 12 + 2 + 4 + 12;
        png.buffers_.push_back(std::unique_ptr<uint8_t[]>(new uint8_t[framing_size]));
        uint8_t* const framing = png.buffers_.back().get();
        uint8_t* at = framing;
        const uint8_t* run = at;  // the framing not yet made a piece
        const auto end_run = [&] {
            if (at > run) png.pieces_.push_back({run, size_t(at - run)});
            run = at;
        };
        static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
        at = std::copy(std::begin(kSignature), std::end(kSignature), at);
        const uint8_t* chunk = at + 4;  // a chunk's CRC covers its type and data
        at = put_u32(at, 13);
        at = std::copy_n("IHDR", 4, at);
        at = put_u32(at, uint32_t(image.width()));
        at = put_u32(at, uint32_t(image.height()));
        // 8 bits a channel, RGBA, deflate, adaptive filtering, no interlace.
        const uint8_t ihdr_rest[5] = {8, 6, 0, 0, 0};
        at = std::copy(std::begin(ihdr_rest), std::end(ihdr_rest), at);
        at = put_u32(at, uint32_t(crc32_z(0, chunk, size_t(at - chunk))));
        // One IDAT a strip, the first with the zlib header, the last with the Adler-32; the CRC
        // of the strip's bytes came with them from their thread.
        for (size_t k = 0; k < strips.size(); ++k) {
            Strip& s = strips[k];
            const bool first = k == 0, last = k + 1 == strips.size();
            at = put_u32(at, uint32_t(s.deflated_size + (first ? 2 : 0) + (last ? 4 : 0)));
            chunk = at;
            at = std::copy_n("IDAT", 4, at);
            if (first) {
                *at++ = cmf;
                *at++ = flg;
            }
            uLong crc = crc32_z(0, chunk, size_t(at - chunk));
            end_run();
            if (s.deflated_size) png.pieces_.push_back({s.deflated.get(), s.deflated_size});
            crc = crc32_combine(crc, s.crc, z_off_t(s.deflated_size));
            png.buffers_.push_back(std::move(s.deflated));
            if (last) {
                chunk = at;
                at = put_u32(at, adler);
                crc = crc32_z(crc, chunk, 4);
            }
            at = put_u32(at, uint32_t(crc));
        }
        at = put_u32(at, 0);
        chunk = at;
        at = std::copy_n("IEND", 4, at);
        at = put_u32(at, uint32_t(crc32_z(0, chunk, 4)));
        end_run();
        for (const std::span<const uint8_t> piece : png.pieces_) png.size_ += piece.size();
        return png;
    }
};

Result<EncodedPng> encode_png(const ColorImage& image, const PngOptions& options) {
    const std::string what = "cannot encode a " + std::to_string(image.width()) + "x" +
                             std::to_string(image.height()) + " image as PNG";
    if (options.level < 0 || options.level > 9)
        return {ErrorCode::invalid_argument, what + ": the compression level must be 0 to 9, not " +
                                                 std::to_string(options.level)};
    const size_t line = size_t(image.width()) * 4 + 1;
    const size_t strip_bytes = options.level == kOwnEncoderLevel ? kOwnStripBytes : kZlibStripBytes;
    const int rows_per_strip = int(std::max<size_t>(1, strip_bytes / line));
    int threads = options.threads;
    if (threads <= 0) threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
    try {
        std::vector<Strip> strips;
        for (int y = 0; y < image.height(); y += rows_per_strip)
            strips.push_back({y, std::min(rows_per_strip, image.height() - y), {}, 0, 1, 0, Z_OK});
        deflate_strips(image, options.level, strips, threads);
        return EncodedPngBuilder::build(image, options.level, strips, what);
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory, what + ": out of memory"};
    }
}

}  // namespace tessera::io::detail
