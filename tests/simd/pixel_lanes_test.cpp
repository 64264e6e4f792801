// simd::pixel_lanes (pixel_group.h): the covered pixels of a block, one per lane in mask order,
// and the masked gather that reads them, which never touches a pixel whose lane is inactive.
#include <bit>

#include "simd/lane_check.h"
#include "tessera/simd/pixel_group.h"

namespace tessera::simd::test {
namespace {

template <class W>
class PixelLanesTest : public ::testing::Test {};
TYPED_TEST_SUITE(PixelLanesTest, Widths, WidthName);

// A mask of `count` distinct random pixels of the block.
uint64_t random_mask(std::mt19937& rng, int count) {
    uint64_t bits = 0;
    while (std::popcount(bits) < count) bits |= uint64_t(1) << (rng() % 64);
    return bits;
}

TYPED_TEST(PixelLanesTest, LanesHoldTheSetBitsInOrderThenRepeatTheFirst) {
    constexpr int N = TypeParam::value;
    std::mt19937 rng{uint32_t(N)};
    for (int trial = 0; trial < 4000; ++trial) {
        const int want = 1 + int(rng() % uint32_t(N));
        const uint64_t bits = random_mask(rng, want);
        const PixelLanes<N> p = pixel_lanes<N>(bits);
        ASSERT_EQ(p.count, want);
        std::vector<int> expected;
        for (int b = 0; b < 64; ++b)
            if ((bits >> b) & 1u) expected.push_back(b);
        for (int l = 0; l < N; ++l)
            EXPECT_EQ(p.bit.lane(l), l < want ? expected[size_t(l)] : expected[0])
                << "lane " << l << " of mask " << std::hex << bits;
    }
    // Every quarter of the mask alone, and the last bit.
    for (int q = 0; q < 4; ++q) {
        const PixelLanes<N> p = pixel_lanes<N>(uint64_t(1) << (16 * q + 15));
        EXPECT_EQ(p.count, 1);
        for (int l = 0; l < N; ++l) EXPECT_EQ(p.bit.lane(l), 16 * q + 15);
    }
}

TYPED_TEST(PixelLanesTest, MaskedGatherReadsOnlyActiveLanes) {
    constexpr int N = TypeParam::value;
    std::mt19937 rng{uint32_t(N) + 7u};
    std::vector<float> image(64);
    for (size_t i = 0; i < image.size(); ++i) image[i] = float(i) + 0.5f;
    for (int trial = 0; trial < 2000; ++trial) {
        alignas(64) int32_t index[N];
        const uint32_t active = uint32_t(rng()) & ((uint64_t(1) << N) - 1);
        // Inactive lanes point just past the image: a read there is caught by AddressSanitizer.
        for (int l = 0; l < N; ++l)
            index[l] = (active >> l) & 1u ? int32_t(rng() % 64) : int32_t(image.size());
        const Float<N> got = gather(image.data(), Int<N>::load(index), Mask<N>::from_bits(active));
        for (int l = 0; l < N; ++l)
            EXPECT_EQ(got.lane(l), (active >> l) & 1u ? image[size_t(index[l])] : 0.0f) << l;
    }
}

}  // namespace
}  // namespace tessera::simd::test
