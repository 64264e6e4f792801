// The tools' operator new (tools/tessera-render/large_page_new.cpp), linked into this test as
// into the tools: blocks of 2 MiB and more in mappings of their own, advised for large pages,
// each starting at its own offset under 64 KiB past a 2 MiB boundary; everything else from
// malloc; every block freed where it came from, its contents kept through growth and copies.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <set>
#include <vector>

#include "image/process_mappings.h"
#include "large_page_new.h"

namespace tessera {
namespace {

constexpr uintptr_t kLargePage = uintptr_t(2) << 20;

uintptr_t offset_of(const void* p) { return reinterpret_cast<uintptr_t>(p) % kLargePage; }

TEST(LargePageNew, LargeBlocksAreMappedAdvisedAndUnmappedWhenFreed) {
    if (!cli::large_blocks_in_large_pages())
        GTEST_SKIP() << "compiled out here (a sanitizer, or the valgrind build)";
    std::set<uintptr_t> offsets;
    for (size_t n : {kLargePage, 3 * kLargePage + 5, 7 * kLargePage}) {
        const uint8_t* last = nullptr;
        {
            std::vector<uint8_t> block(n, 1);
            const uintptr_t offset = offset_of(block.data());
            EXPECT_GT(offset, 0u);
            EXPECT_LT(offset, 64u * 1024);
            EXPECT_EQ(offset % 64, 0u);
            offsets.insert(offset);
            const std::optional<test::Mapping> m = test::mapping_of(block.data());
            if (!m) GTEST_SKIP() << "/proc/self/smaps cannot be read";
            EXPECT_NE(m->flags.find(" hg "), std::string::npos) << "VmFlags:" << m->flags;
            last = block.data() + n - 1;
        }
        EXPECT_FALSE(test::mapping_of(last)) << "the mapping outlived its block";
    }
    EXPECT_EQ(offsets.size(), 3u) << "blocks at the same offset share cache sets";
}

TEST(LargePageNew, SmallBlocksComeFromMalloc) {
    const std::vector<uint8_t> block(kLargePage - 1);
    const std::optional<test::Mapping> m = test::mapping_of(block.data());
    if (m) {
        EXPECT_EQ(m->flags.find(" hg "), std::string::npos) << "VmFlags:" << m->flags;
    }
    std::vector<int> small(1000, 7);
    EXPECT_EQ(small[999], 7);
}

TEST(LargePageNew, ContentsSurviveGrowthCopiesAndEveryOrderOfFrees) {
    std::mt19937 rng(3);
    std::vector<std::vector<uint8_t>> live;
    for (int round = 0; round < 60; ++round) {
        const size_t n = rng() % (5 * kLargePage);
        std::vector<uint8_t> v(n);
        for (size_t i = 0; i < n; i += 4093) v[i] = uint8_t(i / 4093 + round);
        v.resize(n + rng() % kLargePage, 0xab);  // across the threshold, or not
        std::vector<uint8_t> copy = v;
        for (size_t i = 0; i < n; i += 4093) ASSERT_EQ(copy[i], uint8_t(i / 4093 + round));
        for (size_t i = n; i < copy.size(); i += 4093) ASSERT_EQ(copy[i], 0xab);
        live.push_back(std::move(copy));
        if (live.size() > 6) live.erase(live.begin() + std::ptrdiff_t(rng() % live.size()));
    }
}

}  // namespace
}  // namespace tessera
