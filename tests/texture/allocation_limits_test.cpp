// Images and textures the library accepts but the machine cannot allocate: a clear
// out_of_memory Status naming the size, never a throw or an abort. The allocations fail for
// real, in a child process with a lowered address-space limit (texture/address_space_limit.h).
#include <gtest/gtest.h>
#include <sys/mman.h>

#include <string>

#include "tessera/image.h"
#include "tessera/texture.h"
#include "texture/address_space_limit.h"

namespace tessera::test {
namespace {

constexpr size_t kMiB = size_t(1) << 20;

// "" when `status` is out_of_memory and its message names all of `words`.
std::string expect_out_of_memory(const Status& status, std::initializer_list<const char*> words) {
    if (status.ok()) return "the allocation succeeded under the limit";
    if (status.code() != ErrorCode::out_of_memory)
        return std::string("code ") + error_code_name(status.code()) + ": " + status.message();
    for (const char* w : words)
        if (status.message().find(w) == std::string::npos)
            return "the message \"" + status.message() + "\" does not name " + w;
    return "";
}

TEST(AllocationLimits, LargestImagesFailCleanlyWhenMemoryIsShort) {
    TESSERA_SKIP_UNDER_SANITIZERS();
    // 8192 x 8192 x 4 bytes = 256 MiB each, with 32 MiB of room.
    expect_in_limited_child(32 * kMiB, [] {
        std::string verdict = expect_out_of_memory(ColorImage::create(8192, 8192).status(),
                                                   {"8192x8192", "268435456"});
        if (!verdict.empty()) return "colour: " + verdict;
        verdict = expect_out_of_memory(DepthImage::create(8192, 8192).status(), {"8192x8192"});
        if (!verdict.empty()) return "depth: " + verdict;
        // Small images still work: the failure left nothing behind.
        Result<ColorImage> small = ColorImage::create(64, 64);
        if (!small.ok()) return "a 64x64 image after the failure: " + small.status().message();
        return std::string();
    });
}

TEST(AllocationLimits, LargeTexturesAndMipChainsFailCleanlyWhenMemoryIsShort) {
    TESSERA_SKIP_UNDER_SANITIZERS();
    // The source texels: 256 MiB of zero pages, mapped but never touched (no physical memory).
    const size_t source_bytes = size_t(8192) * 8192 * 4;
    void* source = mmap(nullptr, source_bytes, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(source, MAP_FAILED);
    expect_in_limited_child(40 * kMiB, [&] {
        std::string verdict = expect_out_of_memory(
            Texture::create(TextureFormat::rgba8, 8192, 8192, source, false).status(),
            {"8192x8192", "268435456"});
        if (!verdict.empty()) return "level 0: " + verdict;
        // A 2048 x 2048 level (16 MiB) and its mips (5.3 MiB) fit: the failure left nothing.
        Result<Texture> fits = Texture::create(TextureFormat::r32f, 2048, 2048, source, true);
        if (!fits.ok()) return "a 2048x2048 texture: " + fits.status().message();
        if (fits->level_count() != 12) return std::string("the 2048x2048 mip chain is short");
        return std::string();
    });
    // Level 0 of 4096 x 4096 (64 MiB) fits in 72 MiB; its mip chain (21 MiB more) does not.
    expect_in_limited_child(72 * kMiB, [&] {
        return expect_out_of_memory(
            Texture::create(TextureFormat::rgba8, 4096, 4096, source, true).status(),
            {"mip chain", "4096x4096"});
    });
    munmap(source, source_bytes);
}

// The sizes themselves: the largest accepted one cannot overflow the byte count (8192^2 x 4 fits
// in 32 bits even), and anything past it is refused before any allocation.
TEST(AllocationLimits, SizesPastTheLimitAreRefusedWithTheSize) {
    for (auto [w, h] : {std::pair{8193, 1},
                        {1, 8193},
                        {65536, 65536},
                        {1 << 30, 1 << 30},
                        {0x7fffffff, 0x7fffffff},
                        {-8192, -8192}}) {
        const Status color = ColorImage::create(w, h).status();
        EXPECT_EQ(color.code(), ErrorCode::invalid_argument) << w << "x" << h;
        EXPECT_NE(color.message().find(std::to_string(w) + "x" + std::to_string(h)),
                  std::string::npos)
            << color.message();
        EXPECT_EQ(DepthImage::create(w, h).status().code(), ErrorCode::invalid_argument);
        const uint32_t texel = 0;
        EXPECT_EQ(Texture::create(TextureFormat::rgba8, w, h, &texel, true).status().code(),
                  ErrorCode::invalid_argument);
    }
}

}  // namespace
}  // namespace tessera::test
