// Small text and file helpers shared by the OBJ loader's parts (obj_scan, mtl_library,
// load_obj). Internal to the scene library.
#pragma once

#include <sys/stat.h>

#include <cerrno>
#include <cstddef>
#include <filesystem>
#include <streambuf>
#include <string>
#include <system_error>

#include "tessera/status.h"

namespace tessera::scene::obj_detail {

// tinyobjloader's IS_SPACE.
inline bool is_space(char c) { return c == ' ' || c == '\t'; }

inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

inline std::string with_forward_slashes(std::string s) {
    for (char& c : s)
        if (c == '\\') c = '/';
    return s;
}

// Calls f(line_number, begin, end) for each line of `text`, split as tinyobjloader's
// safeGetline splits it: "\n", "\r\n" and a lone "\r" each end a line, and a last line without an
// ending counts. Stops at the first error f returns.
template <class F>
inline Status for_each_line(const std::string& text, F&& f) {
    size_t pos = 0, line = 0;
    while (pos < text.size()) {
        const size_t end = text.find_first_of("\r\n", pos);
        const size_t stop = end == std::string::npos ? text.size() : end;
        ++line;
        if (Status s = f(line, pos, stop); !s.ok()) return s;
        if (end == std::string::npos) break;
        pos = end + 1;
        if (text[end] == '\r' && pos < text.size() && text[pos] == '\n') ++pos;
    }
    return Status::success();
}

// An istream over a buffer, without copying it.
class MemoryBuffer : public std::streambuf {
  public:
    MemoryBuffer(char* begin, char* end) { setg(begin, begin, end); }
};

inline bool regular_file(const std::filesystem::path& path, std::string& reason) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) {
        reason = std::generic_category().message(errno);
        return false;
    }
    if (S_ISDIR(st.st_mode)) {
        reason = "it is a directory";
        return false;
    }
    if (!S_ISREG(st.st_mode)) {
        reason = "not a regular file";
        return false;
    }
    return true;
}

}  // namespace tessera::scene::obj_detail
