// What loading and drawing a scene may take of the machine's memory. A scene that would not fit
// is refused up front with out_of_memory and both numbers, instead of the process being killed
// without a word (by a container's cgroup limit) or failing half-way: a 2.7 MB glTF can name
// eight 8192x8192 images (4.9 GB), one mesh instanced 10,000 times can be 1e9 triangles.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "tessera/status.h"

namespace tessera::scene {

// The bytes this process can still take: the smaller of the system's MemAvailable
// (/proc/meminfo) and the room left under its cgroup's memory limit (cgroup v2 memory.max, or
// v1 memory.limit_in_bytes, less the cgroup's usage). 0 when neither can be read.
uint64_t available_memory_bytes();

// The budget a load or a renderer uses when given none: three quarters of
// available_memory_bytes() (the rest for what is not counted), or no limit when that is 0.
uint64_t default_memory_budget();

// "1.5 GB", "300 MB", "12 KB", "100 bytes": for messages.
std::string byte_size_text(uint64_t bytes);

// "2G", "512M", "64K", "1.5G", "1000000" (bytes; K, M, G, T are powers of 1024, an optional
// trailing B or iB too); nullopt when it is not such a size or is zero.
std::optional<uint64_t> parse_byte_size(const std::string& text);

// A running count of the bytes a load or a renderer is about to need, against a limit.
class MemoryBudget {
  public:
    // 0: default_memory_budget(); UINT64_MAX: no limit.
    explicit MemoryBudget(uint64_t limit);

    // Adds `bytes` for `what` ("'x.gltf': image 3 (8192x8192)"); out_of_memory naming it, the
    // total and the limit when the total would pass the limit (nothing is added then).
    Status charge(uint64_t bytes, const std::string& what);

    uint64_t used() const { return used_; }
    uint64_t limit() const { return limit_; }

  private:
    uint64_t limit_;
    uint64_t used_ = 0;
    bool explicit_limit_;
};

}  // namespace tessera::scene
