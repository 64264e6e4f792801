#include "huffman_code.h"

#include <algorithm>
#include <cassert>
#include <vector>

namespace tessera::io::detail {
namespace {

struct Leaf {
    uint32_t freq;
    uint16_t symbol;
};

// Depth of each leaf of a Huffman tree over `leaves` (sorted by frequency, then symbol), built
// with two queues: the leaves in order and the internal nodes in the order they are made, which
// is by weight too (van Leeuwen). Returns the deepest.
int tree_depths(const std::vector<Leaf>& leaves, std::vector<uint8_t>& depth) {
    const size_t n = leaves.size();
    std::vector<uint64_t> weight(2 * n - 1);
    std::vector<uint32_t> parent(2 * n - 1);
    for (size_t i = 0; i < n; ++i) weight[i] = leaves[i].freq;
    size_t next_leaf = 0, next_node = n;
    const auto smallest = [&](size_t made) {
        // A leaf wins ties, which keeps the tree shallow.
        if (next_leaf < n && (next_node == made || weight[next_leaf] <= weight[next_node]))
            return next_leaf++;
        return next_node++;
    };
    for (size_t made = n; made < 2 * n - 1; ++made) {
        const size_t a = smallest(made), b = smallest(made);
        weight[made] = weight[a] + weight[b];
        parent[a] = parent[b] = uint32_t(made);
    }
    // A node's parent is made after it, so a walk down the indices meets parents first.
    std::vector<uint32_t> node_depth(2 * n - 1, 0);
    for (size_t i = 2 * n - 1; i-- > 0;)
        if (i != 2 * n - 2) node_depth[i] = node_depth[parent[i]] + 1;
    int deepest = 0;
    depth.resize(n);
    for (size_t i = 0; i < n; ++i) {
        depth[i] = uint8_t(std::min<uint32_t>(node_depth[i], 255));
        deepest = std::max(deepest, int(node_depth[i]));
    }
    return deepest;
}

}  // namespace

void huffman_code_lengths(std::span<const uint32_t> freq, int max_bits,
                          std::span<uint8_t> lengths) {
    assert(lengths.size() >= freq.size());
    std::fill(lengths.begin(), lengths.end(), uint8_t(0));
    std::vector<Leaf> leaves;
    for (size_t s = 0; s < freq.size(); ++s)
        if (freq[s]) leaves.push_back({freq[s], uint16_t(s)});
    if (leaves.empty()) return;
    if (leaves.size() == 1) {
        lengths[leaves[0].symbol] = 1;
        return;
    }
    assert(leaves.size() <= (size_t(1) << max_bits));
    std::vector<uint8_t> depth;
    for (;;) {
        std::sort(leaves.begin(), leaves.end(), [](const Leaf& a, const Leaf& b) {
            return a.freq != b.freq ? a.freq < b.freq : a.symbol < b.symbol;
        });
        if (tree_depths(leaves, depth) <= max_bits) break;
        for (Leaf& leaf : leaves) leaf.freq = (leaf.freq >> 1) | 1;
    }
    for (size_t i = 0; i < leaves.size(); ++i) lengths[leaves[i].symbol] = depth[i];
}

void canonical_codes(std::span<const uint8_t> lengths, std::span<uint16_t> codes) {
    assert(codes.size() >= lengths.size());
    constexpr int kMaxBits = 15;
    uint16_t count[kMaxBits + 1] = {};
    for (uint8_t l : lengths) {
        assert(l <= kMaxBits);
        ++count[l];
    }
    count[0] = 0;
    uint16_t next[kMaxBits + 2] = {};
    for (int bits = 1, code = 0; bits <= kMaxBits; ++bits) {
        code = (code + count[bits - 1]) << 1;
        next[bits] = uint16_t(code);
    }
    for (size_t s = 0; s < lengths.size(); ++s) {
        const int l = lengths[s];
        if (!l) {
            codes[s] = 0;
            continue;
        }
        uint32_t code = next[l]++, reversed = 0;
        for (int b = 0; b < l; ++b, code >>= 1) reversed = (reversed << 1) | (code & 1);
        codes[s] = uint16_t(reversed);
    }
}

}  // namespace tessera::io::detail
