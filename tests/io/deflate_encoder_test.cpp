// Tessera's deflate encoder (src/io/deflate_encoder.cpp) and its prefix codes
// (src/io/huffman_code.cpp), checked by zlib's inflate, which shares no code with them: every
// kind of input inflates back to itself, alone, after a history, and as pieces joined into one
// stream; codes are never longer than deflate allows, and complete.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "io/deflate_encoder.h"
#include "io/huffman_code.h"

namespace tessera::io::detail {
namespace {

// Raw inflate (no zlib header) of `deflated`, with `dictionary` as the bytes before it; fails the
// test if the stream is invalid, does not end, or is followed by anything.
std::vector<uint8_t> inflate_raw(const std::vector<uint8_t>& deflated, size_t expected_size,
                                 const std::vector<uint8_t>& dictionary = {}) {
    z_stream z{};
    EXPECT_EQ(inflateInit2(&z, -15), Z_OK);
    if (!dictionary.empty()) {
        const size_t n = std::min<size_t>(dictionary.size(), 32768);
        EXPECT_EQ(inflateSetDictionary(&z, dictionary.data() + dictionary.size() - n, uInt(n)),
                  Z_OK);
    }
    std::vector<uint8_t> out(expected_size + 1);
    z.next_in = const_cast<uint8_t*>(deflated.data());
    z.avail_in = uInt(deflated.size());
    z.next_out = out.data();
    z.avail_out = uInt(out.size());
    EXPECT_EQ(inflate(&z, Z_FINISH), Z_STREAM_END) << (z.msg ? z.msg : "");
    EXPECT_EQ(z.avail_in, 0u) << "bytes after the stream's end";
    out.resize(z.total_out);
    inflateEnd(&z);
    return out;
}

// Deflates data[from, to) after data[0, from); `out` sized by bound() and trimmed.
std::vector<uint8_t> deflate_piece(DeflateEncoder& encoder, const std::vector<uint8_t>& data,
                                   size_t from, size_t to, bool final) {
    std::vector<uint8_t> out(DeflateEncoder::bound(to - from));
    const size_t n = encoder.deflate(data.data(), from, to, final, out.data());
    EXPECT_LE(n + 8, out.size()) << "the writer's 8 bytes of room past the end";
    out.resize(n);
    return out;
}

void expect_round_trip(const std::vector<uint8_t>& data, size_t line, const std::string& what) {
    SCOPED_TRACE(what + ", " + std::to_string(data.size()) + " bytes, rows of " +
                 std::to_string(line));
    DeflateEncoder encoder(line);
    const std::vector<uint8_t> deflated = deflate_piece(encoder, data, 0, data.size(), true);
    EXPECT_TRUE(inflate_raw(deflated, data.size()) == data);
}

// Filtered rows as a PNG writer makes them: a filter byte, then pixels that repeat the one to
// the left (half of them), or a recent one (a fifth), or are small residuals, a few noise.
std::vector<uint8_t> png_like_rows(size_t line, size_t rows, uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<uint8_t> data(line * rows);
    for (size_t y = 0; y < rows; ++y) {
        uint8_t* row = &data[y * line];
        row[0] = uint8_t(1 + rng() % 2);
        for (size_t i = 1; i < line; i += 4) {
            const uint32_t r = rng() % 100;
            for (size_t c = 0; c < 4 && i + c < line; ++c) {
                uint8_t& b = row[i + c];
                const size_t back = r < 50 ? 4 : 4 * (2 + r % 16);
                b = r < 70 && i + c > back ? row[i + c - back]
                    : r < 95               ? uint8_t(rng() % 4)
                                           : uint8_t(rng());
            }
        }
    }
    return data;
}

TEST(DeflateEncoder, EveryKindOfInputInflatesBackToItself) {
    std::mt19937 rng(7);
    std::vector<uint8_t> noise(300000);
    for (uint8_t& b : noise) b = uint8_t(rng());
    expect_round_trip({}, 7681, "nothing");
    expect_round_trip({42}, 7681, "one byte");
    expect_round_trip({1, 2, 3, 4, 5}, 5, "one pixel row");
    expect_round_trip(std::vector<uint8_t>(1000000, 0), 7681, "zeros");
    expect_round_trip(std::vector<uint8_t>(100000, 0xab), 3, "a byte repeated, rows of 3");
    expect_round_trip(noise, 7681, "noise (sent stored)");
    expect_round_trip(png_like_rows(7681, 200, 1), 7681, "1080p-wide rows");
    expect_round_trip(png_like_rows(13, 5000, 2), 13, "rows of 3 pixels");
    // Rows whose pixels do not start 1 byte in (rows of 2 and 7 bytes, or one row).
    expect_round_trip(png_like_rows(2, 50000, 3), 2, "rows of 2 bytes");
    expect_round_trip(png_like_rows(7, 50000, 4), 7, "rows of 7 bytes");
    expect_round_trip(png_like_rows(1, 50000, 5), 1, "rows of 1 byte");
    // The pixel above is beyond deflate's reach.
    expect_round_trip(png_like_rows(40001, 20, 6), 40001, "rows longer than 32 KiB");
    // Rows that are not what the encoder was told: valid all the same.
    expect_round_trip(png_like_rows(7681, 100, 7), 1001, "rows of another length");
}

TEST(DeflateEncoder, IncompressibleDataCostsLittleMoreThanItsSize) {
    std::mt19937 rng(11);
    std::vector<uint8_t> noise(1 << 20);
    for (uint8_t& b : noise) b = uint8_t(rng());
    DeflateEncoder encoder(7681);
    const std::vector<uint8_t> deflated = deflate_piece(encoder, noise, 0, noise.size(), true);
    // Stored: 5 bytes for each block of 16K literals.
    EXPECT_LE(deflated.size(), noise.size() + noise.size() / 2048 + 16);
    EXPECT_TRUE(inflate_raw(deflated, noise.size()) == noise);
}

TEST(DeflateEncoder, RepeatsAndSmoothRowsCompress) {
    const std::vector<uint8_t> zeros(1 << 20, 0);
    DeflateEncoder encoder(7681);
    EXPECT_LT(deflate_piece(encoder, zeros, 0, zeros.size(), true).size(), zeros.size() / 200);
    const std::vector<uint8_t> rows = png_like_rows(7681, 100, 9);
    const std::vector<uint8_t> deflated = deflate_piece(encoder, rows, 0, rows.size(), true);
    // zlib's fastest level on the same rows, for scale: ours is at most a little larger.
    std::vector<uint8_t> zlib1(compressBound(uLong(rows.size())));
    uLongf zlib1_size = uLongf(zlib1.size());
    ASSERT_EQ(compress2(zlib1.data(), &zlib1_size, rows.data(), uLong(rows.size()), 1), Z_OK);
    EXPECT_LT(deflated.size(), rows.size() / 2);
    EXPECT_LT(double(deflated.size()), 1.1 * double(zlib1_size)) << zlib1_size;
}

TEST(DeflateEncoder, MatchesReachIntoTheHistory) {
    // The second half repeats the first, noise: after it as history, it costs next to nothing.
    std::mt19937 rng(13);
    std::vector<uint8_t> data(1025 * 30);
    for (uint8_t& b : data) b = uint8_t(rng());
    const size_t half = data.size();
    data.insert(data.end(), data.begin(), data.begin() + std::ptrdiff_t(half));
    DeflateEncoder encoder(1025);
    const std::vector<uint8_t> alone = deflate_piece(encoder, data, 0, half, true);
    const std::vector<uint8_t> after = deflate_piece(encoder, data, half, data.size(), true);
    EXPECT_LT(after.size() * 10, alone.size());
    const std::vector<uint8_t> history(data.begin(), data.begin() + std::ptrdiff_t(half));
    EXPECT_TRUE(inflate_raw(after, half, history) ==
                std::vector<uint8_t>(data.begin() + std::ptrdiff_t(half), data.end()));
}

TEST(DeflateEncoder, PiecesDeflatedApartJoinIntoOneStream) {
    // As the PNG writer's strips: each piece after the bytes before it, all but the last ended
    // with a sync flush, an empty piece among them.
    const std::vector<uint8_t> data = png_like_rows(301, 900, 17);
    const size_t cuts[] = {0, 301 * 100, 301 * 100, 301 * 500, 301 * 501, data.size()};
    DeflateEncoder encoder(301);
    std::vector<uint8_t> stream;
    for (size_t k = 0; k + 1 < std::size(cuts); ++k) {
        const std::vector<uint8_t> piece =
            deflate_piece(encoder, data, cuts[k], cuts[k + 1], k + 2 == std::size(cuts));
        stream.insert(stream.end(), piece.begin(), piece.end());
    }
    EXPECT_TRUE(inflate_raw(stream, data.size()) == data);
}

TEST(DeflateEncoder, ManyBlocksAndSkewedCountsStayValid) {
    // Byte values with Fibonacci frequencies: an unlimited Huffman code would be 25 deep.
    std::vector<uint8_t> data;
    uint32_t a = 1, b = 1;
    for (int v = 0; v < 26; ++v) {
        data.insert(data.end(), a, uint8_t(v * 7));
        const uint32_t c = a + b;
        a = b;
        b = c;
    }
    std::shuffle(data.begin(), data.end(), std::mt19937(19));
    expect_round_trip(data, 7681, "Fibonacci counts");
    // More symbols than one block holds, all literals (distinct pixels, no repeats nearby).
    std::vector<uint8_t> literals(600000);
    for (size_t i = 0; i < literals.size(); ++i) literals[i] = uint8_t((i * 2654435761u) >> 13);
    expect_round_trip(literals, 1 << 20, "several blocks of literals");
}

TEST(DeflateEncoder, TheBytesDependOnlyOnTheInput) {
    const std::vector<uint8_t> data = png_like_rows(7681, 60, 23);
    DeflateEncoder first(7681), reused(7681);
    const std::vector<uint8_t> other = png_like_rows(7681, 60, 29);
    deflate_piece(reused, other, 0, other.size(), true);  // state left behind by another input
    EXPECT_TRUE(deflate_piece(first, data, 0, data.size(), true) ==
                deflate_piece(reused, data, 0, data.size(), true));
}

// Sum over the code of 2^-length, in units of 2^-max_bits: exactly 2^max_bits when complete.
uint64_t kraft_sum(const std::vector<uint8_t>& lengths, int max_bits) {
    uint64_t sum = 0;
    for (uint8_t l : lengths)
        if (l) sum += uint64_t(1) << (max_bits - l);
    return sum;
}

TEST(HuffmanCode, OptimalLengthsForASmallExample) {
    const std::vector<uint32_t> freq = {4, 0, 1, 1, 2};
    std::vector<uint8_t> lengths(freq.size());
    huffman_code_lengths(freq, 15, lengths);
    EXPECT_EQ(lengths, (std::vector<uint8_t>{1, 0, 3, 3, 2}));
}

TEST(HuffmanCode, NoCodeIsLongerThanAllowedAndEveryCodeIsComplete) {
    std::vector<uint32_t> fib(30);
    fib[0] = fib[1] = 1;
    for (size_t i = 2; i < fib.size(); ++i) fib[i] = fib[i - 1] + fib[i - 2];
    std::mt19937 rng(31);
    for (int max_bits : {7, 9, 15}) {
        for (int trial = 0; trial < 50; ++trial) {
            const size_t n = trial == 0 ? 19 : 2 + rng() % 285;
            if (n > (size_t(1) << max_bits)) continue;
            std::vector<uint32_t> freq(n, 0);
            for (size_t i = 0; i < n; ++i)
                freq[i] = trial % 3 == 0   ? fib[i % fib.size()]  // the deepest trees
                          : trial % 3 == 1 ? (rng() % 4 ? 0u : rng() % 1000000)
                                           : rng() % 10;
            freq[0] = std::max(freq[0], 1u);
            freq[n - 1] = std::max(freq[n - 1], 1u);
            std::vector<uint8_t> lengths(n);
            huffman_code_lengths(freq, max_bits, lengths);
            for (size_t i = 0; i < n; ++i) {
                EXPECT_LE(lengths[i], max_bits);
                EXPECT_EQ(lengths[i] == 0, freq[i] == 0) << "symbol " << i;
            }
            EXPECT_EQ(kraft_sum(lengths, max_bits), uint64_t(1) << max_bits)
                << "max_bits " << max_bits << " trial " << trial;
        }
    }
}

TEST(HuffmanCode, CanonicalCodesAsRfc1951Gives) {
    // RFC 1951, 3.2.2: lengths (3, 3, 3, 3, 3, 2, 4, 4) give 010 011 100 101 110 00 1110 1111.
    const std::vector<uint8_t> lengths = {3, 3, 3, 3, 3, 2, 4, 4};
    const uint16_t msb_first[] = {0b010, 0b011, 0b100, 0b101, 0b110, 0b00, 0b1110, 0b1111};
    std::vector<uint16_t> codes(lengths.size());
    canonical_codes(lengths, codes);
    for (size_t s = 0; s < lengths.size(); ++s) {
        uint16_t reversed = 0;
        for (int b = 0; b < lengths[s]; ++b)
            reversed |= ((msb_first[s] >> b) & 1) << (lengths[s] - 1 - b);
        EXPECT_EQ(codes[s], reversed) << "symbol " << s;
    }
}

}  // namespace
}  // namespace tessera::io::detail
