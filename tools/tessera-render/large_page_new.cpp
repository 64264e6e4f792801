#include "large_page_new.h"

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

#include "tessera/large_page_allocator.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define TESSERA_TOOL_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TESSERA_TOOL_SANITIZED 1
#endif
#if defined(__linux__) && !defined(TESSERA_TOOL_SANITIZED) && !defined(TESSERA_NO_LARGE_PAGES)
#define TESSERA_TOOL_LARGE_BLOCKS 1
#endif

#if defined(TESSERA_TOOL_LARGE_BLOCKS)

namespace {

using tessera::detail::kLargeBufferBytes;

// A large block starts a little way into its mapping, which allocate_large_buffer aligns to
// 2 MiB, after a header saying so: by a multiple of 64 bytes under 64 KiB that changes from one
// block to the next, so that blocks a loop walks together (a mesh's vertex arrays) do not all
// start in the same cache sets. (A precaution: on the scenes measured it made no difference
// that could be told from noise.) A pointer that is not that far past a 2 MiB boundary came
// from malloc; one that is, and whose header (the 16 bytes before it, which for a block from
// glibc's malloc are its chunk's own header, so reading them is safe) holds its address mixed
// with kMagic, came from here.
constexpr uintptr_t kMaxOffset = 64 * 1024;
constexpr uint64_t kMagic = 0x7e55e7a1a29e5b1dULL;

struct Header {
    uint64_t check;
    size_t mapped;  // the size allocate_large_buffer was asked for
};

std::atomic<uint32_t> next_offset{0};

// 64 to 64 KiB - 64, in steps of 64, visiting every one (37 is prime to 1023).
uintptr_t block_offset() {
    const uint32_t k = next_offset.fetch_add(1, std::memory_order_relaxed);
    return 64 * (1 + (uintptr_t(k) * 37) % 1023);
}

void* allocate_small(std::size_t n) {
    for (;;) {
        if (void* p = std::malloc(n ? n : 1)) return p;
        std::new_handler handler = std::get_new_handler();
        if (!handler) throw std::bad_alloc();
        handler();
    }
}

}  // namespace

void* operator new(std::size_t n) {
    // Where the library serves large buffers from operator new itself, asking it for one would
    // come back here.
    static const bool large_pages = tessera::detail::large_buffers_are_mapped();
    if (!large_pages || n < kLargeBufferBytes || n > SIZE_MAX / 2) return allocate_small(n);
    const uintptr_t offset = block_offset();
    const size_t mapped = n + offset;
    char* const base = static_cast<char*>(tessera::detail::allocate_large_buffer(mapped));
    char* const block = base + offset;
    auto* header = reinterpret_cast<Header*>(block - sizeof(Header));
    header->check = kMagic ^ reinterpret_cast<uintptr_t>(block);
    header->mapped = mapped;
    return block;
}

void operator delete(void* p) noexcept {
    if (!p) return;
    const uintptr_t at = reinterpret_cast<uintptr_t>(p);
    const uintptr_t offset = at & (kLargeBufferBytes - 1);
    if (offset % 64 == 0 && offset > 0 && offset < kMaxOffset) {
        auto* header = reinterpret_cast<Header*>(at - sizeof(Header));
        if (header->check == (kMagic ^ at)) {
            header->check = 0;
            tessera::detail::free_large_buffer(reinterpret_cast<void*>(at - offset),
                                               header->mapped);
            return;
        }
    }
    std::free(p);
}

void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

// libstdc++'s other forms (arrays, nothrow) call these; the aligned ones keep their own, on
// aligned_alloc and free.

namespace tessera::cli {
bool large_blocks_in_large_pages() { return detail::large_buffers_are_mapped(); }
}  // namespace tessera::cli

#else

namespace tessera::cli {
bool large_blocks_in_large_pages() { return false; }
}  // namespace tessera::cli

#endif
