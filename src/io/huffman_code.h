// Prefix codes for deflate's dynamic blocks (RFC 1951, 3.2.2 and 3.2.7): the lengths of an
// optimal code no longer than deflate allows, and the canonical codes those lengths define.
#pragma once

#include <cstdint>
#include <span>

namespace tessera::io::detail {

// The code lengths of an optimal prefix code for `freq` with no code longer than `max_bits`;
// a symbol of frequency zero gets length zero. Where the optimal code is too deep, the
// frequencies are halved (each kept above zero) until it is not, which costs a fraction of a
// percent of size and always ends (equal frequencies make a balanced code: 2^max_bits must be at
// least the number of symbols). With one symbol in use its length is 1. The result depends only
// on `freq`, so the bytes written do not depend on anything else.
void huffman_code_lengths(std::span<const uint32_t> freq, int max_bits, std::span<uint8_t> lengths);

// The canonical code of each symbol with a nonzero length, bit-reversed, since deflate writes
// Huffman codes from their most significant bit into a stream read from the least.
void canonical_codes(std::span<const uint8_t> lengths, std::span<uint16_t> codes);

}  // namespace tessera::io::detail
