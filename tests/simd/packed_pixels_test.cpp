// simd::PackedPixels (pixel_group.h): the covered pixels of a block packed into lanes in mask
// order, loaded and stored one pixel at a time, never touching a pixel whose lane is inactive.
#include <bit>

#include "simd/lane_check.h"
#include "tessera/simd/pixel_group.h"

namespace tessera::simd::test {
namespace {

template <class W>
class PackedPixelsTest : public ::testing::Test {};
TYPED_TEST_SUITE(PackedPixelsTest, Widths, WidthName);

TYPED_TEST(PackedPixelsTest, PacksInMaskOrderAndTouchesOnlyActivePixels) {
    constexpr int N = TypeParam::value;
    constexpr int kStride = 11;  // elements per row of the image around the block
    std::mt19937 rng{uint32_t(N)};
    for (int trial = 0; trial < 2000; ++trial) {
        // A mask of 1..N pixels of the block.
        uint64_t bits = 0;
        const int want = 1 + int(rng() % uint32_t(N));
        while (std::popcount(bits) < want) bits |= uint64_t(1) << (rng() % 64);
        const PackedPixels<N> p = pack_pixels<N>(bits);
        ASSERT_EQ(p.count, want);
        uint64_t left = bits;
        for (int l = 0; l < N; ++l) {
            const int bit = l < p.count ? std::countr_zero(left) : std::countr_zero(bits);
            if (l < p.count) left &= left - 1;
            EXPECT_EQ(p.offset[l], bit) << l;
            EXPECT_EQ(p.column[l], float(bit % 8)) << l;
            EXPECT_EQ(p.row[l], float(bit / 8)) << l;
        }

        // Round trip through an image of distinct values, with a random subset of lanes active.
        std::vector<float> image(8 * kStride);
        for (size_t i = 0; i < image.size(); ++i) image[i] = float(i);
        const uint32_t active = uint32_t(rng()) & ((1u << p.count) - 1u);
        const Mask<N> m = Mask<N>::from_bits(active);
        const Float<N> loaded = load_packed<N>(image.data(), kStride, p, m);
        for (int l = 0; l < N; ++l) {
            const float expected =
                (active >> l) & 1u ? float((p.offset[l] / 8) * kStride + p.offset[l] % 8) : 0.0f;
            EXPECT_EQ(loaded.lane(l), expected) << l;
        }
        std::vector<float> stored = image;
        store_packed<N>(stored.data(), kStride, p, m, Float<N>(-1.0f));
        for (size_t i = 0; i < image.size(); ++i) {
            bool written = false;
            for (int l = 0; l < p.count; ++l)
                written |= ((active >> l) & 1u) &&
                           size_t((p.offset[l] / 8) * kStride + p.offset[l] % 8) == i;
            EXPECT_EQ(stored[i], written ? -1.0f : image[i]) << i;
        }
    }
}

}  // namespace
}  // namespace tessera::simd::test
