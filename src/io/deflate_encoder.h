// A deflate (RFC 1951) encoder made for filtered PNG rows of 4-byte pixels, several times
// faster than zlib's fastest level for a smaller file (docs/performance.md, "PNG writing"). It
// looks for a match only where a pixel starts, and only at the last pixel of the same value (a
// hash table of one entry a bucket, holding the pixels sent as literals and the last pixel of
// each match); takes it if it is a pixel long at least (greedy, no lazy matching), and codes
// blocks of up to 16K symbols with their own Huffman codes (or stored, or the fixed codes,
// whichever is smallest).
//
// Where the rows come from only changes what is found, never what is valid: any bytes deflate
// into a stream that inflates back to them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace tessera::io::detail {

class DeflateEncoder {
  public:
    // `line_bytes`: a filtered row with its filter-type byte; window[0] starts one.
    explicit DeflateEncoder(size_t line_bytes);

    // The most deflate() writes for `n` bytes.
    static size_t bound(size_t n);

    // Deflates window[from, to) into `out`, which holds bound(to - from) bytes; window[0, from)
    // is what comes before it in the stream (matches reach into its last 32 KiB). The piece ends
    // with the stream's last block (`final`) or with a sync flush (an empty stored block), so
    // pieces deflated apart join into one stream. Returns the bytes written; out[0] is the start
    // of a block and the last byte is the end of one. `to` is below 4 GiB - 64 KiB (positions are
    // kept in 32 bits; the PNG writer's windows are a strip and 32 KiB, at most about 1 MiB).
    size_t deflate(const uint8_t* window, size_t from, size_t to, bool final, uint8_t* out);

  private:
    struct BitWriter;
    // A run of literals (bytes copied from the window when the block is written) and the match
    // after it (length 0: none).
    struct Sequence {
        uint32_t literals;
        uint16_t length, distance;
    };
    void prime(const uint8_t* window, size_t from);
    void write_block(BitWriter& w, const uint8_t* raw, size_t raw_size, bool final);

    size_t line_;
    std::vector<uint32_t> table_;  // hash of a pixel's bytes -> its position + kBias (0: none)
    std::unique_ptr<Sequence[]> sequences_;             // the block's, not zero-filled
    size_t sequence_count_ = 0, pending_literals_ = 0;  // the block's, for write_block
    // Literals are counted in four histograms, one for each byte of a pixel, so that equal
    // bytes in a row do not wait on each other's increment; summed when the block is written.
    uint32_t literal_freq_[4][256] = {}, length_freq_[29] = {}, distance_freq_[30] = {};
};

}  // namespace tessera::io::detail
