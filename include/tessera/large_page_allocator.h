// The allocator of images' and textures' storage: buffers of 2 MiB and more are mapped on their
// own, aligned to 2 MiB, and asked to be served in 2 MiB pages where the system offers them
// (Linux's transparent huge pages on request, madvise(MADV_HUGEPAGE)); smaller ones, which could
// not hold one, come from operator new.
//
// Why: a frame's targets are first touched by the draw that clears them, and on a virtual
// machine every 4 KiB page first touched costs a fault of several microseconds; a 1080p colour
// and depth target alone are 4,000 of them (docs/performance.md, "Large pages"). One fault a
// 2 MiB page takes most of that away. A buffer holds at most half a large page more memory than in
// small pages (src/image/large_pages.cpp).
#pragma once

#include <cstddef>
#include <new>

namespace tessera::detail {

// Buffers this large or larger get their own mapping.
inline constexpr size_t kLargeBufferBytes = size_t(2) << 20;

// Throws std::bad_alloc when the memory cannot be had; free_large_buffer takes the same size.
void* allocate_large_buffer(size_t bytes);
void free_large_buffer(void* p, size_t bytes) noexcept;

// False where large buffers come from operator new like the rest: off Linux, under
// AddressSanitizer, and in builds configured with TESSERA_LARGE_PAGES=OFF (the valgrind one).
bool large_buffers_are_mapped();

template <class T>
struct LargePageAllocator {
    using value_type = T;
    LargePageAllocator() = default;
    template <class U>
    LargePageAllocator(const LargePageAllocator<U>&) noexcept {}

    T* allocate(size_t n) {
        if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
        return static_cast<T*>(allocate_large_buffer(n * sizeof(T)));
    }
    void deallocate(T* p, size_t n) noexcept { free_large_buffer(p, n * sizeof(T)); }

    template <class U>
    friend bool operator==(const LargePageAllocator&, const LargePageAllocator<U>&) {
        return true;
    }
};

}  // namespace tessera::detail
