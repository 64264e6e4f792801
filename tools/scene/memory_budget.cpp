#include "scene/memory_budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace tessera::scene {
namespace {

constexpr uint64_t kNoLimit = std::numeric_limits<uint64_t>::max();

std::optional<uint64_t> read_number(const std::string& path) {
    std::ifstream in(path);
    std::string text;
    if (!(in >> text) || text == "max") return std::nullopt;
    try {
        return uint64_t(std::stoull(text));
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

std::optional<uint64_t> mem_available() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    uint64_t kb = 0;
    std::string unit;
    while (in >> key >> kb >> unit)
        if (key == "MemAvailable:") return kb * 1024;
    return std::nullopt;
}

// The room left under this process's cgroup memory limit, walking up from its own cgroup (a
// parent's limit binds too).
std::optional<uint64_t> cgroup_room() {
    std::ifstream in("/proc/self/cgroup");
    std::optional<uint64_t> room;
    for (std::string line; std::getline(in, line);) {
        // "0::/path" (v2) or "4:memory:/path" (v1)
        const size_t a = line.find(':'), b = line.find(':', a + 1);
        if (a == std::string::npos || b == std::string::npos) continue;
        const std::string controllers = line.substr(a + 1, b - a - 1);
        std::string path = line.substr(b + 1);
        const bool v2 = controllers.empty();
        if (!v2 && controllers.find("memory") == std::string::npos) continue;
        const std::string root = v2 ? "/sys/fs/cgroup" : "/sys/fs/cgroup/memory";
        for (;;) {
            const std::string dir = root + path;
            const std::optional<uint64_t> limit =
                read_number(dir + (v2 ? "/memory.max" : "/memory.limit_in_bytes"));
            const std::optional<uint64_t> usage =
                read_number(dir + (v2 ? "/memory.current" : "/memory.usage_in_bytes"));
            // v1 reports "no limit" as a huge number.
            if (limit && *limit < (uint64_t(1) << 60)) {
                const uint64_t left = usage && *usage < *limit ? *limit - *usage : 0;
                room = room ? std::min(*room, left) : left;
            }
            if (path.empty() || path == "/") break;
            const size_t slash = path.find_last_of('/');
            path = slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
        }
    }
    return room;
}

}  // namespace

uint64_t available_memory_bytes() {
    const std::optional<uint64_t> system = mem_available(), cgroup = cgroup_room();
    if (system && cgroup) return std::min(*system, *cgroup);
    return system ? *system : cgroup.value_or(0);
}

uint64_t default_memory_budget() {
    const uint64_t available = available_memory_bytes();
    return available ? available / 4 * 3 : kNoLimit;
}

std::string byte_size_text(uint64_t bytes) {
    static const char* const kUnits[] = {"KB", "MB", "GB", "TB"};
    if (bytes < 1024) return std::to_string(bytes) + " bytes";
    double v = double(bytes) / 1024.0;
    int unit = 0;
    while (v >= 1024.0 && unit < 3) v /= 1024.0, ++unit;
    char text[32];
    std::snprintf(text, sizeof text, v < 10.0 ? "%.1f %s" : "%.0f %s", v, kUnits[unit]);
    return text;
}

std::optional<uint64_t> parse_byte_size(const std::string& text) {
    std::istringstream in(text);
    double number = 0;
    if (!(in >> number) || !(number > 0) || !std::isfinite(number)) return std::nullopt;
    std::string suffix;
    in >> suffix;
    if (!in.eof() && in.peek() != EOF) return std::nullopt;
    std::transform(suffix.begin(), suffix.end(), suffix.begin(),
                   [](unsigned char c) { return char(std::toupper(c)); });
    if (suffix.size() > 1 && (suffix.substr(1) == "B" || suffix.substr(1) == "IB"))
        suffix = suffix.substr(0, 1);
    double scale = 1;
    if (suffix == "K")
        scale = 1024.0;
    else if (suffix == "M")
        scale = 1024.0 * 1024;
    else if (suffix == "G")
        scale = 1024.0 * 1024 * 1024;
    else if (suffix == "T")
        scale = 1024.0 * 1024 * 1024 * 1024;
    else if (!suffix.empty() && suffix != "B")
        return std::nullopt;
    const double bytes = number * scale;
    if (!(bytes >= 1) || bytes >= 1.8e19) return std::nullopt;
    return uint64_t(bytes);
}

MemoryBudget::MemoryBudget(uint64_t limit)
    : limit_(limit ? limit : default_memory_budget()), explicit_limit_(limit != 0) {}

Status MemoryBudget::charge(uint64_t bytes, const std::string& what) {
    const uint64_t total = used_ + bytes < used_ ? kNoLimit : used_ + bytes;
    if (total > limit_) {
        return {ErrorCode::out_of_memory,
                what + " needs about " + byte_size_text(bytes) +
                    (used_ ? " (" + byte_size_text(total) + " in all)" : std::string()) +
                    ", more than the memory budget of " + byte_size_text(limit_) +
                    (explicit_limit_ ? " (--memory-limit)"
                                     : " (3/4 of the memory available to this process; "
                                       "--memory-limit sets another)")};
    }
    used_ = total;
    return Status::success();
}

}  // namespace tessera::scene
