// Fragments of several small faces of one tile, waiting to be shaded together in full
// registers (issue 13, lane utilisation). A face of one or two pixels would otherwise run the
// shader on a register of N lanes for its few pixels; the queue takes its interpolated inputs
// instead and shades when N lanes are waiting.
//
// Shading in a different order than the faces' is exact because the queue never holds two
// fragments of one pixel: a face that touches a queued pixel has the queue shaded first
// (QueuedPixels), so every pixel sees its faces' depth tests and writes in submission order.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>

#include "tessera/kernel/stage_io.h"
#include "tessera/shader.h"

namespace tessera::detail {

// The pixels of one tile that have a fragment in the queue: a 64-bit word per 8x8 block, and
// the list of words in use, so that emptying costs a few stores, not the whole tile's words.
class QueuedPixels {
  public:
    static constexpr int kMaxTileBlocks = 32 * 32;  // tiles of up to 256x256 pixels

    explicit QueuedPixels(int tile_size)
        : tile_mask_(tile_size - 1), blocks_per_row_(tile_size / kBlockSize) {
        std::memset(words_, 0, sizeof(uint64_t) * size_t(blocks_per_row_ * blocks_per_row_));
    }

    // Whether any of the pixels `bits` of the block at (bx, by) (in pixels) is queued.
    bool overlaps(int bx, int by, uint64_t bits) const { return words_[word(bx, by)] & bits; }
    void add(int bx, int by, uint64_t bits) {
        uint64_t& w = words_[word(bx, by)];
        if (w == 0) used_[used_count_++] = uint16_t(word(bx, by));
        w |= bits;
    }
    void clear() {
        for (int i = 0; i < used_count_; ++i) words_[used_[i]] = 0;
        used_count_ = 0;
    }

  private:
    int word(int bx, int by) const {
        return ((by & tile_mask_) / kBlockSize) * blocks_per_row_ + (bx & tile_mask_) / kBlockSize;
    }

    int tile_mask_, blocks_per_row_;
    int used_count_ = 0;
    // A queue of N lanes holds at most N faces' blocks between two clears.
    uint16_t used_[64];
    uint64_t words_[kMaxTileBlocks];
};

// The shader's inputs of up to N queued fragments, lane by lane, with room for one more
// face's full register past the last queued lane (a face is stored as a whole register; the
// lanes past its pixels repeat its first pixel, so every lane below N always holds the inputs
// of some real fragment, and idle lanes shade harmless values).
template <int N, int K>
struct FragmentQueue {
    static constexpr int kLanes = 2 * N;

    alignas(64) float x[kLanes], y[kLanes], depth[kLanes], w[kLanes];
    alignas(64) std::array<std::array<float, kLanes>, K> varyings;
    // Pixel offsets from the tile's first pixel in the depth and colour targets, and each
    // lane's face in `gradients`.
    alignas(64) int32_t depth_offset[kLanes], color_offset[kLanes], face[kLanes];
    std::array<VaryingGradients<K>, N> gradients;
    uint32_t active = 0;  // queued lanes that passed the depth test
    int count = 0;        // lanes queued
    int faces = 0;
    bool front_facing = false;
};

}  // namespace tessera::detail
