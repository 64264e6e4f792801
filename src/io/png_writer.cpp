// PNG out, deflated in parallel into one valid zlib stream (the way pigz does it): the filtered
// rows are cut into strips of about 1 MiB; each strip is deflated on its own, with the previous
// strip's last 32 KiB as its dictionary (so the file is nearly as small as one stream's), and
// ended with a sync flush, which leaves the stream on a byte boundary; the last strip finishes
// the stream; the strips' Adler-32s combine into the stream's. Strips do not depend on the
// thread count, so the file's bytes do not either.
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
#include <initializer_list>
#include <memory>
#include <new>
#include <thread>
#include <utility>
#include <vector>

#include "image_codecs.h"

namespace tessera::io::detail {
namespace {

constexpr size_t kStripBytes = size_t(1) << 20;  // filtered bytes a strip aims at
constexpr size_t kWindow = size_t(1) << 15;      // deflate's window: the dictionary's size
constexpr size_t kMaxChunk = size_t(1) << 30;    // IDAT data per chunk (PNG allows 2^31 - 1)

uint32_t row_cost(const uint8_t* filtered, size_t n) {
    uint32_t sum = 0;
    for (size_t i = 0; i < n; ++i) sum += uint32_t(std::abs(int(int8_t(filtered[i]))));
    return sum;
}

// Filters row `y` into out[0] (the filter type) and out[1..row_bytes].
void filter_row(const uint8_t* image, size_t row_bytes, int y, uint8_t* out, uint8_t* scratch) {
    const uint8_t* row = image + size_t(y) * row_bytes;
    const uint8_t* above = y > 0 ? row - row_bytes : nullptr;
    constexpr size_t bpp = 4;
    uint8_t* sub = out + 1;
    for (size_t i = 0; i < row_bytes; ++i) sub[i] = uint8_t(row[i] - (i >= bpp ? row[i - bpp] : 0));
    for (size_t i = 0; i < row_bytes; ++i) scratch[i] = uint8_t(row[i] - (above ? above[i] : 0));
    if (row_cost(scratch, row_bytes) < row_cost(sub, row_bytes)) {
        out[0] = 2;  // Up
        std::memcpy(sub, scratch, row_bytes);
    } else {
        out[0] = 1;  // Sub
    }
}

struct Strip {
    int first_row = 0, rows = 0;
    std::unique_ptr<uint8_t[]> deflated;  // not zero-filled: only what deflate writes is touched
    size_t deflated_size = 0;
    uint32_t adler = 1;
    int error = Z_OK;  // a zlib error, or Z_MEM_ERROR for a failed allocation
};

// One thread's part: strips taken in turn, each filtered row by row and deflated by the
// thread's one z_stream, with the rows before it filtered again for its dictionary (a row's
// filtering depends only on it and the row above).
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
        const size_t line = row_bytes_ + 1;
        const int from = std::max(0, s.first_row - int(rows_before_));
        try {
            rows_.resize(size_t(s.first_row - from + 1) * line);
            up_.resize(row_bytes_);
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
            filter_row(image_, row_bytes_, y, rows_.data() + size_t(y - from) * line, up_.data());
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
            filter_row(image_, row_bytes_, y, row, up_.data());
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
    }

  private:
    const uint8_t* image_;
    size_t row_bytes_;
    int level_;
    size_t rows_before_;
    z_stream z_{};
    bool ready_ = false;
    std::vector<uint8_t> rows_, up_;  // the dictionary's rows, then the row being deflated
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

void put_u32(std::vector<uint8_t>& out, uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(uint8_t(v >> s));
}

// A chunk whose data is the pieces in order (a piece may be empty).
void put_chunk(std::vector<uint8_t>& out, const char type[4],
               std::initializer_list<std::pair<const uint8_t*, size_t>> pieces) {
    size_t size = 0;
    for (const auto& [data, n] : pieces) size += n;
    put_u32(out, uint32_t(size));
    const size_t type_at = out.size();
    out.insert(out.end(), type, type + 4);
    uLong crc = crc32_z(0, out.data() + type_at, 4);
    for (const auto& [data, n] : pieces) {
        if (!n) continue;
        out.insert(out.end(), data, data + n);
        crc = crc32_z(crc, data, n);
    }
    put_u32(out, uint32_t(crc));
}

}  // namespace

Result<std::vector<uint8_t>> encode_png(const ColorImage& image, const PngOptions& options) {
    const std::string what = "cannot encode a " + std::to_string(image.width()) + "x" +
                             std::to_string(image.height()) + " image as PNG";
    if (options.level < 0 || options.level > 9)
        return {ErrorCode::invalid_argument, what + ": the compression level must be 0 to 9, not " +
                                                 std::to_string(options.level)};
    const size_t row_bytes = size_t(image.width()) * 4, line = row_bytes + 1;
    const int rows_per_strip = int(std::max<size_t>(1, kStripBytes / line));
    int threads = options.threads;
    if (threads <= 0) threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
    try {
        std::vector<Strip> strips;
        for (int y = 0; y < image.height(); y += rows_per_strip)
            strips.push_back({y, std::min(rows_per_strip, image.height() - y), {}, 0, 1, Z_OK});
        deflate_strips(image, options.level, strips, threads);

        uint32_t adler = 1;
        size_t total = 0;
        for (const Strip& s : strips) {
            if (s.error == Z_MEM_ERROR) return {ErrorCode::out_of_memory, what + ": out of memory"};
            if (s.error != Z_OK && s.error != Z_STREAM_END)
                return {ErrorCode::invalid_argument,
                        what + ": zlib error " + std::to_string(s.error)};
            adler = uint32_t(adler32_combine(adler, s.adler, z_off_t(size_t(s.rows) * line)));
            total += s.deflated_size;
        }
        // The zlib header: deflate with a 32 KiB window, FLEVEL from the level, and the check
        // bits that make it a multiple of 31 (RFC 1950); the Adler-32 of all rows at the end.
        const int flevel = options.level < 2    ? 0
                           : options.level < 6  ? 1
                           : options.level == 6 ? 2
                                                : 3;
        const uint8_t cmf = 0x78;
        const uint8_t flg = uint8_t((flevel << 6) + (31 - (cmf * 256 + (flevel << 6)) % 31) % 31);
        const uint8_t header[2] = {cmf, flg};
        uint8_t trailer[4];
        for (int i = 0; i < 4; ++i) trailer[i] = uint8_t(adler >> (24 - 8 * i));

        std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
        png.reserve(8 + 25 + total + 6 + 12 * (strips.size() + total / kMaxChunk + 2) + 12);
        uint8_t ihdr[13];
        const uint32_t w = uint32_t(image.width()), h = uint32_t(image.height());
        for (int i = 0; i < 4; ++i) ihdr[i] = uint8_t(w >> (24 - 8 * i));
        for (int i = 0; i < 4; ++i) ihdr[4 + i] = uint8_t(h >> (24 - 8 * i));
        ihdr[8] = 8;   // bit depth
        ihdr[9] = 6;   // RGBA
        ihdr[10] = 0;  // deflate
        ihdr[11] = 0;  // adaptive filtering
        ihdr[12] = 0;  // no interlace
        put_chunk(png, "IHDR", {{ihdr, sizeof ihdr}});
        // One IDAT a strip (the first with the zlib header, the last with the Adler-32), cut
        // where a strip is longer than a chunk may be.
        for (size_t k = 0; k < strips.size(); ++k) {
            const Strip& s = strips[k];
            size_t at = 0;
            do {
                const size_t n = std::min(kMaxChunk, s.deflated_size - at);
                const bool first = k == 0 && at == 0;
                const bool last = k + 1 == strips.size() && at + n == s.deflated_size;
                put_chunk(png, "IDAT",
                          {{first ? header : nullptr, first ? 2u : 0u},
                           {s.deflated.get() + at, n},
                           {last ? trailer : nullptr, last ? 4u : 0u}});
                at += n;
            } while (at < s.deflated_size);
        }
        put_chunk(png, "IEND", {});
        return png;
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory, what + ": out of memory"};
    }
}

}  // namespace tessera::io::detail
