#include <cstdint>

#include "tessera/large_page_allocator.h"

// Off under AddressSanitizer, whose redzones around operator new's blocks are what catch a read
// past an image's end, and in the valgrind build (TESSERA_LARGE_PAGES=OFF) for the same reason.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TESSERA_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define TESSERA_UNDER_ASAN 1
#endif
#if defined(__linux__) && !defined(TESSERA_UNDER_ASAN) && !defined(TESSERA_NO_LARGE_PAGES)
#define TESSERA_MAP_LARGE_BUFFERS 1
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace tessera::detail {

#if defined(TESSERA_MAP_LARGE_BUFFERS)
namespace {

constexpr size_t kLargePage = size_t(2) << 20;

// The buffer's mapping. The kernel backs only whole aligned 2 MiB ranges with a large page, so
// the last, partly filled one is mapped whole when the buffer fills at least half of it (a 1080p
// RGBA8 image fills 95% of its fourth), and otherwise left to small pages: no buffer holds more
// than half a large page beyond what it would in small ones.
size_t mapped_bytes(size_t bytes) {
    static const size_t page = size_t(sysconf(_SC_PAGESIZE));
    const size_t whole = bytes / kLargePage * kLargePage;
    if (bytes - whole >= kLargePage / 2) return whole + kLargePage;
    return (bytes + page - 1) / page * page;
}

}  // namespace

bool large_buffers_are_mapped() { return true; }

void* allocate_large_buffer(size_t bytes) {
    if (bytes < kLargeBufferBytes) return ::operator new(bytes);
    if (bytes > size_t(-1) - 2 * kLargePage) throw std::bad_alloc();
    // Map a large page more than the buffer needs, then unmap what lies before the first 2 MiB
    // boundary and after the buffer, so that its large pages are aligned.
    const size_t size = mapped_bytes(bytes);
    void* const mapped = mmap(nullptr, size + kLargePage, PROT_READ | PROT_WRITE,
                              MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t start = reinterpret_cast<uintptr_t>(mapped);
    const uintptr_t aligned = (start + kLargePage - 1) & ~uintptr_t(kLargePage - 1);
    if (aligned > start) munmap(mapped, aligned - start);
    if (const size_t tail = start + kLargePage - aligned; tail > 0)
        munmap(reinterpret_cast<void*>(aligned + size), tail);
    // A request, not a demand: where the system has no large pages to give (or gives them only
    // to everyone, or to no one) the buffer is served in small ones, as before.
    madvise(reinterpret_cast<void*>(aligned), size, MADV_HUGEPAGE);
    return reinterpret_cast<void*>(aligned);
}

void free_large_buffer(void* p, size_t bytes) noexcept {
    if (!p) return;
    if (bytes >= kLargeBufferBytes)
        munmap(p, mapped_bytes(bytes));
    else
        ::operator delete(p);
}

#else

bool large_buffers_are_mapped() { return false; }
void* allocate_large_buffer(size_t bytes) { return ::operator new(bytes); }
void free_large_buffer(void* p, size_t) noexcept { ::operator delete(p); }

#endif

}  // namespace tessera::detail
