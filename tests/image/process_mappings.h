// This process's own mappings as the kernel reports them (/proc/self/smaps): where a buffer
// lies and with which flags ("hg": advised for large pages), for the tests of the allocators
// that map large buffers on their own.
#pragma once

#include <cstdint>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace tessera::test {

struct Mapping {
    uintptr_t begin = 0, end = 0;
    std::string flags;  // VmFlags
};

// The mapping of /proc/self/smaps that holds `address`, if any.
inline std::optional<Mapping> mapping_of(const void* address) {
    std::ifstream smaps("/proc/self/smaps");
    const uintptr_t a = reinterpret_cast<uintptr_t>(address);
    std::optional<Mapping> found;
    for (std::string line; std::getline(smaps, line);) {
        unsigned long long lo = 0, hi = 0;
        char dash = 0;
        std::istringstream head(line);
        if (line.find(':') > line.find(' ') && (head >> std::hex >> lo >> dash >> hi) &&
            dash == '-') {
            if (found && !found->flags.empty()) return found;
            found.reset();
            if (a >= lo && a < hi) found = Mapping{uintptr_t(lo), uintptr_t(hi), ""};
        } else if (found && line.rfind("VmFlags:", 0) == 0) {
            found->flags = line.substr(8) + " ";
        }
    }
    return found;
}

}  // namespace tessera::test
