#include "deflate_encoder.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cstring>

#include "huffman_code.h"

namespace tessera::io::detail {
namespace {

constexpr size_t kBlockSymbols = size_t(1) << 14;  // literals and matches a block holds at most
constexpr size_t kSymbolSlack = 16;
constexpr int kHashBits = 12;
constexpr size_t kMaxDistance = 32768;
// The hash table holds a pixel's position plus kBias, so that an empty entry (0) is always
// out of reach and needs no test of its own.
constexpr size_t kBias = kMaxDistance + 1;
constexpr size_t kMaxLength = 258;
constexpr int kPixel = 4;

// RFC 1951, 3.2.5: lengths 3-258 and distances 1-32768 as a symbol and extra bits.
constexpr uint16_t kLengthBase[29] = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                      15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                      67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr uint8_t kLengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr uint16_t kDistanceBase[30] = {
    1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
    193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr uint8_t kDistanceExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                        6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
// The order in which the code-length code's lengths are sent (3.2.7).
constexpr uint8_t kCodeLengthOrder[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                          11, 4,  12, 3, 13, 2, 14, 1, 15};

struct SymbolTables {
    uint8_t length_symbol[256];  // length - 3 -> its symbol - 257
    // distance - 1 -> its symbol: below 256 at [distance - 1], above at [256 + (distance-1) >> 7]
    uint8_t distance_symbols[512];
    uint8_t fixed_lit_lengths[288], fixed_dist_lengths[30];
    uint16_t fixed_lit_codes[288], fixed_dist_codes[30];

    SymbolTables() {
        for (int s = 0; s < 29; ++s)
            for (int l = kLengthBase[s]; l < (s + 1 < 29 ? kLengthBase[s + 1] : 259); ++l)
                length_symbol[l - 3] = uint8_t(s);
        for (int s = 0; s < 30; ++s) {
            const int end = s + 1 < 30 ? kDistanceBase[s + 1] : 32769;
            for (int d = kDistanceBase[s]; d < end; ++d) {
                if (d - 1 < 256)
                    distance_symbols[d - 1] = uint8_t(s);
                else
                    distance_symbols[256 + ((d - 1) >> 7)] = uint8_t(s);
            }
        }
        for (int s = 0; s < 288; ++s)
            fixed_lit_lengths[s] = s < 144 ? 8 : s < 256 ? 9 : s < 280 ? 7 : 8;
        std::fill(std::begin(fixed_dist_lengths), std::end(fixed_dist_lengths), uint8_t(5));
        canonical_codes(fixed_lit_lengths, fixed_lit_codes);
        canonical_codes(fixed_dist_lengths, fixed_dist_codes);
    }
    // Without a branch: distances near and far come mixed.
    int distance_symbol(uint32_t distance_minus_1) const {
        const uint32_t far = 256 + (distance_minus_1 >> 7);
        return distance_symbols[distance_minus_1 < 256 ? distance_minus_1 : far];
    }
};

const SymbolTables& tables() {
    static const SymbolTables t;
    return t;
}

uint32_t load32(const uint8_t* p) {
    uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}

uint64_t load64(const uint8_t* p) {
    uint64_t v;
    std::memcpy(&v, p, 8);
    return v;
}

uint32_t hash_pixel(uint32_t v) { return (v * 0x9E3779B1u) >> (32 - kHashBits); }

// How far a and b agree, given that their first 4 bytes do, up to `limit`.
size_t match_length(const uint8_t* a, const uint8_t* b, size_t limit) {
    size_t n = 4;
    for (; n + 8 <= limit; n += 8) {
        const uint64_t x = load64(a + n) ^ load64(b + n);
        if (x) return n + size_t(__builtin_ctzll(x) >> 3);
    }
    while (n < limit && a[n] == b[n]) ++n;
    return n;
}

// A complete code needs two symbols at least; one more is added where a block uses fewer
// (it costs nothing: it is never sent).
void give_two_symbols(uint32_t* freq, size_t n) {
    int used = 0;
    for (size_t s = 0; s < n; ++s) used += freq[s] != 0;
    for (size_t s = 0; s < n && used < 2; ++s)
        if (!freq[s]) {
            freq[s] = 1;
            ++used;
        }
}

struct CodeLengthToken {
    uint8_t symbol, extra, extra_bits;
};

// The literal/length and distance code lengths, run-length coded with symbols 16-18 (3.2.7).
int run_length_code(const uint8_t* lengths, int n, CodeLengthToken* out) {
    int count = 0;
    for (int i = 0; i < n;) {
        const uint8_t v = lengths[i];
        int run = 1;
        while (i + run < n && lengths[i + run] == v) ++run;
        i += run;
        if (v == 0) {
            for (; run >= 11; run -= std::min(run, 138))
                out[count++] = {18, uint8_t(std::min(run, 138) - 11), 7};
            if (run >= 3) {
                out[count++] = {17, uint8_t(run - 3), 3};
                run = 0;
            }
        } else {
            out[count++] = {v, 0, 0};
            --run;
            for (; run >= 3; run -= std::min(run, 6))
                out[count++] = {16, uint8_t(std::min(run, 6) - 3), 2};
        }
        for (; run > 0; --run) out[count++] = {v, 0, 0};
    }
    return count;
}

}  // namespace

struct DeflateEncoder::BitWriter {
    uint8_t* out;
    uint64_t bits = 0;
    int count = 0;  // bits held, below 8 between calls

    // n <= 56, and v has no bits above the n-th. Eight bytes are stored each time and the whole
    // ones kept, so the output needs 8 bytes of room past its end (bound() has them).
    void put(uint64_t v, int n) {
        bits |= v << count;
        count += n;
        uint64_t little_endian = bits;
        if constexpr (std::endian::native == std::endian::big)
            little_endian = __builtin_bswap64(bits);
        std::memcpy(out, &little_endian, 8);
        out += count >> 3;
        bits >>= count & ~7;
        count &= 7;
    }
    void align() {
        if (count) ++out;
        count = 0;
        bits = 0;
    }
};

DeflateEncoder::DeflateEncoder(size_t line_bytes)
    : line_(std::max<size_t>(line_bytes, 1)),
      table_(size_t(1) << kHashBits),
      sequences_(new Sequence[kBlockSymbols + kSymbolSlack]) {}

size_t DeflateEncoder::bound(size_t n) { return n + (n >> 11) + 64; }

void DeflateEncoder::prime(const uint8_t* window, size_t from) {
    std::fill(table_.begin(), table_.end(), 0u);
    const size_t start = from > kMaxDistance ? from - kMaxDistance : 0;
    for (size_t row = start - start % line_; row < from; row += line_) {
        const size_t end = std::min(row + line_, from);
        for (size_t q = row + 1; q + kPixel <= end; q += kPixel)
            if (q >= start) table_[hash_pixel(load32(window + q))] = uint32_t(q + kBias);
    }
}

void DeflateEncoder::write_block(BitWriter& w, const uint8_t* raw, size_t raw_size, bool final) {
    const SymbolTables& t = tables();
    if (pending_literals_) {
        sequences_[sequence_count_++] = {uint32_t(pending_literals_), 0, 0};
        pending_literals_ = 0;
    }
    // The block's counts: literals, then the end of block, then lengths (286), and distances.
    uint32_t freq[286 + 30] = {};
    for (int s = 0; s < 256; ++s)
        freq[s] =
            literal_freq_[0][s] + literal_freq_[1][s] + literal_freq_[2][s] + literal_freq_[3][s];
    freq[256] = 1;
    std::copy(std::begin(length_freq_), std::end(length_freq_), freq + 257);
    std::copy(std::begin(distance_freq_), std::end(distance_freq_), freq + 286);
    uint32_t code_freq[286 + 30];
    std::copy(std::begin(freq), std::end(freq), code_freq);
    give_two_symbols(code_freq, 286);
    give_two_symbols(code_freq + 286, 30);
    uint8_t lengths[286 + 30];
    huffman_code_lengths({code_freq, 286}, 15, {lengths, 286});
    huffman_code_lengths({code_freq + 286, 30}, 15, {lengths + 286, 30});
    int hlit = 286, hdist = 30;
    while (hlit > 257 && !lengths[hlit - 1]) --hlit;
    while (hdist > 1 && !lengths[286 + hdist - 1]) --hdist;
    // The lengths sent are the two codes' back to back (a run may cross from one to the other).
    uint8_t sent[286 + 30];
    std::copy(lengths, lengths + hlit, sent);
    std::copy(lengths + 286, lengths + 286 + hdist, sent + hlit);
    CodeLengthToken cl_tokens[286 + 30];
    const int cl_count = run_length_code(sent, hlit + hdist, cl_tokens);
    uint32_t cl_freq[19] = {};
    for (int i = 0; i < cl_count; ++i) ++cl_freq[cl_tokens[i].symbol];
    give_two_symbols(cl_freq, 19);
    uint8_t cl_len[19];
    uint16_t cl_code[19];
    huffman_code_lengths(cl_freq, 7, cl_len);
    canonical_codes(cl_len, cl_code);
    int hclen = 19;
    while (hclen > 4 && !cl_len[kCodeLengthOrder[hclen - 1]]) --hclen;

    // Sizes in bits of the three ways to send the block, from the block's own counts.
    uint64_t extra_bits = 0;
    for (int s = 0; s < 29; ++s) extra_bits += uint64_t(freq[257 + s]) * kLengthExtra[s];
    for (int s = 0; s < 30; ++s) extra_bits += uint64_t(freq[286 + s]) * kDistanceExtra[s];
    uint64_t dynamic_bits = 3 + 14 + 3 * uint64_t(hclen) + extra_bits;
    for (int i = 0; i < cl_count; ++i)
        dynamic_bits += cl_len[cl_tokens[i].symbol] + cl_tokens[i].extra_bits;
    uint64_t fixed_bits = 3 + extra_bits;
    for (int s = 0; s < 286; ++s) {
        dynamic_bits += uint64_t(freq[s]) * lengths[s];
        fixed_bits += uint64_t(freq[s]) * t.fixed_lit_lengths[s];
    }
    for (int s = 0; s < 30; ++s) {
        dynamic_bits += uint64_t(freq[286 + s]) * lengths[286 + s];
        fixed_bits += uint64_t(freq[286 + s]) * 5;
    }
    const size_t stored_chunks = std::max<size_t>(1, (raw_size + 65534) / 65535);
    const uint64_t stored_bits = stored_chunks * (3 + 7 + 32) + 8 * uint64_t(raw_size);

    if (stored_bits <= std::min(dynamic_bits, fixed_bits)) {
        for (size_t k = 0, at = 0; k < stored_chunks; ++k) {
            const size_t n = std::min<size_t>(65535, raw_size - at);
            w.put(final && k + 1 == stored_chunks, 1);
            w.put(0, 2);
            w.align();
            const uint8_t header[4] = {uint8_t(n), uint8_t(n >> 8), uint8_t(~n), uint8_t(~n >> 8)};
            std::memcpy(w.out, header, 4);
            std::memcpy(w.out + 4, raw + at, n);
            w.out += 4 + n;
            at += n;
        }
    } else {
        uint16_t codes[286 + 30];
        const uint8_t* lit_bits = lengths;
        const uint8_t* dist_bits = lengths + 286;
        const uint16_t* lit_codes = codes;
        const uint16_t* dist_codes = codes + 286;
        w.put(final, 1);
        if (dynamic_bits < fixed_bits) {
            canonical_codes({lengths, 286}, {codes, 286});
            canonical_codes({lengths + 286, 30}, {codes + 286, 30});
            w.put(2, 2);
            w.put(uint32_t(hlit - 257), 5);
            w.put(uint32_t(hdist - 1), 5);
            w.put(uint32_t(hclen - 4), 4);
            for (int i = 0; i < hclen; ++i) w.put(cl_len[kCodeLengthOrder[i]], 3);
            for (int i = 0; i < cl_count; ++i) {
                const CodeLengthToken& c = cl_tokens[i];
                w.put(cl_code[c.symbol] | uint32_t(c.extra) << cl_len[c.symbol],
                      cl_len[c.symbol] + c.extra_bits);
            }
        } else {
            w.put(1, 2);
            lit_bits = t.fixed_lit_lengths;
            dist_bits = t.fixed_dist_lengths;
            lit_codes = t.fixed_lit_codes;
            dist_codes = t.fixed_dist_codes;
        }
        // Each length as one code with its extra bits.
        uint32_t length_code[256];
        uint8_t length_bits[256];
        for (int l = 0; l < 256; ++l) {
            const int s = t.length_symbol[l];
            length_code[l] = lit_codes[257 + s] | uint32_t(l + 3 - kLengthBase[s])
                                                      << lit_bits[257 + s];
            length_bits[l] = uint8_t(lit_bits[257 + s] + kLengthExtra[s]);
        }
        const uint8_t* q = raw;
        for (size_t i = 0; i < sequence_count_; ++i) {
            const Sequence& seq = sequences_[i];
            size_t n = seq.literals;
            for (; n >= 3; n -= 3, q += 3)  // three codes of up to 15 bits in one put
                w.put(lit_codes[q[0]] | uint64_t(lit_codes[q[1]]) << lit_bits[q[0]] |
                          uint64_t(lit_codes[q[2]]) << (lit_bits[q[0]] + lit_bits[q[1]]),
                      lit_bits[q[0]] + lit_bits[q[1]] + lit_bits[q[2]]);
            for (; n > 0; --n, ++q) w.put(lit_codes[*q], lit_bits[*q]);
            if (!seq.length) continue;
            const uint32_t distance_1 = seq.distance - 1u;
            const int ds = t.distance_symbol(distance_1);
            const int lb = length_bits[seq.length - 3];
            w.put(
                length_code[seq.length - 3] |
                    uint64_t(dist_codes[ds] | (distance_1 + 1 - kDistanceBase[ds]) << dist_bits[ds])
                        << lb,
                lb + dist_bits[ds] + kDistanceExtra[ds]);
            q += seq.length;
        }
        assert(q == raw + raw_size);
        w.put(lit_codes[256], lit_bits[256]);
    }
    sequence_count_ = 0;
    std::memset(literal_freq_, 0, sizeof literal_freq_);
    std::memset(length_freq_, 0, sizeof length_freq_);
    std::memset(distance_freq_, 0, sizeof distance_freq_);
}

size_t DeflateEncoder::deflate(const uint8_t* window, size_t from, size_t to, bool final,
                               uint8_t* out) {
    assert(from <= to && to + kBias < (size_t(1) << 32));
    const SymbolTables& t = tables();
    BitWriter w{out};
    prime(window, from);
    std::memset(literal_freq_, 0, sizeof literal_freq_);
    std::memset(length_freq_, 0, sizeof length_freq_);
    std::memset(distance_freq_, 0, sizeof distance_freq_);
    size_t block_start = from;
    // The block's state in locals, which the loop keeps in registers; written back to the
    // members only for write_block.
    size_t pending = 0, symbols = 0, sequence_count = 0;
    Sequence* const sequences = sequences_.get();
    uint32_t(&literal_freq)[4][256] = literal_freq_;
    const auto literal = [&](uint8_t byte) {
        ++literal_freq[0][byte];
        ++pending;
        ++symbols;
    };
    const auto end_block = [&](size_t p, bool last) {
        pending_literals_ = pending;
        sequence_count_ = sequence_count;
        write_block(w, window + block_start, p - block_start, last);
        block_start = p;
        pending = symbols = sequence_count = 0;
    };
    uint32_t* const table = table_.data();
    for (size_t p = from; p < to;) {
        const size_t row = p - p % line_;
        const size_t row_end = std::min(row + line_, to);
        // A row's first and last few bytes go without a look at the room left: a block has
        // kSymbolSlack symbols more than kBlockSymbols.
        if (symbols + 2 * kPixel > kBlockSymbols) end_block(p, false);
        if (p == row) literal(window[p++]);  // the filter type
        for (; p < row_end && (p - row - 1) % kPixel; ++p) literal(window[p]);
        for (; p + kPixel <= row_end;) {
            if (symbols + 2 * kPixel > kBlockSymbols) end_block(p, false);
            const uint8_t* here = window + p;
            const uint32_t v = load32(here);
            const size_t limit = std::min(kMaxLength, row_end - p);
            size_t length = 0, distance = 0;
            uint32_t& slot = table[hash_pixel(v)];
            const size_t seen = slot;
            slot = uint32_t(p + kBias);
            if (p + kBias - seen - 1 < kMaxDistance && load32(window + seen - kBias) == v) {
                length = match_length(here, window + seen - kBias, limit);
                distance = p + kBias - seen;
            }
            length &= ~size_t(kPixel - 1);  // the next look starts on a pixel again
            if (length >= kPixel) {
                sequences[sequence_count++] = {uint32_t(pending), uint16_t(length),
                                               uint16_t(distance)};
                pending = 0;
                ++symbols;
                ++length_freq_[t.length_symbol[length - 3]];
                ++distance_freq_[t.distance_symbol(uint32_t(distance - 1))];
                p += length;
                // The match's last pixel is the one a run of equal pixels finds next.
                table[hash_pixel(load32(window + p - kPixel))] = uint32_t(p - kPixel + kBias);
            } else {
                for (int i = 0; i < kPixel; ++i) ++literal_freq[i][here[i]];
                pending += kPixel;
                symbols += kPixel;
                p += kPixel;
            }
        }
        for (; p < row_end; ++p) literal(window[p]);
    }
    pending_literals_ = pending;
    sequence_count_ = sequence_count;
    if (symbols) {
        write_block(w, window + block_start, to - block_start, final);
    } else if (final) {
        w.put(1, 1);  // an empty last block: the fixed codes' end of block, 7 zero bits
        w.put(1, 2);
        w.put(0, 7);
    }
    if (!final) {
        // The sync flush: an empty stored block, which ends on a byte boundary.
        w.put(0, 3);
        w.align();
        const uint8_t empty[4] = {0, 0, 0xff, 0xff};
        std::memcpy(w.out, empty, 4);
        w.out += 4;
    }
    w.align();
    return size_t(w.out - out);
}

}  // namespace tessera::io::detail
