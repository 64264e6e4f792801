// Images' storage (tessera/large_page_allocator.h): buffers of 2 MiB and more in their own
// mappings, aligned to 2 MiB and advised for large pages; smaller ones from the heap. What is
// checked here is what the kernel reports about this process's own mappings (/proc/self/smaps),
// not whether the system had large pages to give, which depends on the machine.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "image/process_mappings.h"
#include "tessera/image.h"
#include "tessera/large_page_allocator.h"

namespace tessera {
namespace {

using detail::LargePageAllocator;
using Bytes = std::vector<uint8_t, LargePageAllocator<uint8_t>>;
using test::Mapping;
using test::mapping_of;
constexpr uintptr_t kLargePage = uintptr_t(2) << 20;

TEST(LargePageAllocator, BuffersOfEverySizeHoldWhatIsWrittenThroughCopiesMovesAndGrowth) {
    for (size_t n : {size_t(1), size_t(4095), detail::kLargeBufferBytes - 1,
                     detail::kLargeBufferBytes, size_t(kLargePage) - 1, size_t(kLargePage),
                     size_t(kLargePage) + 1, 3 * size_t(kLargePage) + 12345}) {
        Bytes bytes(n);
        for (size_t i = 0; i < n; ++i) bytes[i] = uint8_t(i * 7 + 1);
        Bytes copy = bytes;
        Bytes moved = std::move(bytes);
        ASSERT_EQ(copy, moved) << n;
        moved.resize(n + detail::kLargeBufferBytes, 9);  // across the threshold, or further
        for (size_t i = 0; i < n; ++i) ASSERT_EQ(moved[i], uint8_t(i * 7 + 1)) << n << " " << i;
        for (size_t i = n; i < moved.size(); ++i) ASSERT_EQ(moved[i], 9) << n << " " << i;
        moved.shrink_to_fit();
        EXPECT_EQ(moved.back(), 9) << n;
    }
}

TEST(LargePageAllocator, ALargeBufferIsItsOwnMappingAlignedAndAdvisedForLargePages) {
    if (!detail::large_buffers_are_mapped())
        GTEST_SKIP() << "large buffers come from the heap here";
    const size_t n = 5 * size_t(kLargePage) + 100;
    Bytes bytes(n, 1);
    const uintptr_t at = reinterpret_cast<uintptr_t>(bytes.data());
    EXPECT_EQ(at % kLargePage, 0u);
    const std::optional<Mapping> m = mapping_of(bytes.data());
    if (!m) GTEST_SKIP() << "/proc/self/smaps cannot be read";
    // Its own mapping (neighbours may merge with it, so at least).
    EXPECT_LE(m->begin, at);
    EXPECT_GE(m->end, at + n);
    EXPECT_NE(m->flags.find(" hg "), std::string::npos) << "VmFlags:" << m->flags;
}

TEST(LargePageAllocator, AFreedLargeBufferIsUnmappedWhole) {
    if (!detail::large_buffers_are_mapped())
        GTEST_SKIP() << "large buffers come from the heap here";
    const uint8_t* first = nullptr;
    const uint8_t* last = nullptr;
    {
        Bytes bytes(3 * size_t(kLargePage) + 1, 2);
        first = bytes.data();
        last = bytes.data() + bytes.size() - 1;
        ASSERT_TRUE(mapping_of(first));
        ASSERT_TRUE(mapping_of(last));
    }
    if (!std::ifstream("/proc/self/smaps")) GTEST_SKIP() << "/proc/self/smaps cannot be read";
    EXPECT_FALSE(mapping_of(first));
    EXPECT_FALSE(mapping_of(last));
}

TEST(LargePageAllocator, ImagesMadeThereStartClearedAndAtTheFarPlane) {
    Result<ColorImage> color = ColorImage::create(1920, 1080);
    Result<DepthImage> depth = DepthImage::create(1920, 1080, kMultisampleCount);
    ASSERT_TRUE(color.ok() && depth.ok());
    for (const Rgba8& p : color->pixels()) ASSERT_EQ(p, Rgba8{});
    for (float d : depth->depths()) ASSERT_EQ(d, 1.0f);
    EXPECT_EQ(depth->depths().size(), size_t(1920) * 1080 * kMultisampleCount);
    if (detail::large_buffers_are_mapped()) {
        EXPECT_EQ(reinterpret_cast<uintptr_t>(color->pixels().data()) % kLargePage, 0u);
        EXPECT_EQ(reinterpret_cast<uintptr_t>(depth->depths().data()) % kLargePage, 0u);
    }
    ColorImage copy = *color;  // a copy is a mapping of its own
    copy.pixels()[0] = Rgba8{1, 2, 3, 4};
    EXPECT_EQ(color->pixels()[0], Rgba8{});
}

}  // namespace
}  // namespace tessera
