#include "scene/resource_paths.h"

#include <algorithm>
#include <system_error>

namespace tessera::scene {

namespace fs = std::filesystem;

namespace {

Status refused(const std::string& why) {
    return {ErrorCode::bad_format,
            why + " (" + std::string(kAllowOutsidePathsOption) + " allows it)"};
}

// tinygltf's from_hex: anything else reads as 0.
unsigned hex_value(char c) {
    if (c >= '0' && c <= '9') return unsigned(c - '0');
    if (c >= 'a' && c <= 'f') return unsigned(c - 'a' + 10);
    if (c >= 'A' && c <= 'F') return unsigned(c - 'A' + 10);
    return 0;
}

bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

// The scheme of `uri` without its ':', or empty.
std::string_view uri_scheme(std::string_view uri) {
    if (uri.empty() || !is_alpha(uri[0])) return {};
    for (size_t i = 1; i < uri.size(); ++i) {
        const char c = uri[i];
        if (c == ':') return uri.substr(0, i);
        if (!is_alpha(c) && !(c >= '0' && c <= '9') && c != '+' && c != '-' && c != '.') break;
    }
    return {};
}

}  // namespace

std::string decoded_gltf_uri(std::string_view uri) {
    std::string out;
    out.reserve(uri.size());
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            out += ' ';
        } else if (uri[i] == '%' && uri.size() > i + 2) {
            out += char(hex_value(uri[i + 1]) << 4 | hex_value(uri[i + 2]));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

bool has_uri_scheme(std::string_view uri) { return !uri_scheme(uri).empty(); }

ResourceFolder::ResourceFolder(const std::string& scene_file, bool allow_outside)
    : folder_(fs::path(scene_file).parent_path()), allow_outside_(allow_outside) {
    if (folder_.empty()) folder_ = ".";
    std::error_code ec;
    canonical_folder_ = fs::canonical(folder_, ec);
    if (ec) canonical_folder_.clear();
}

bool ResourceFolder::holds(const fs::path& file) const {
    if (canonical_folder_.empty()) return false;
    std::error_code ec;
    const fs::path resolved = fs::canonical(file, ec);
    if (ec) return false;
    const auto [in_folder, in_file] = std::mismatch(
        canonical_folder_.begin(), canonical_folder_.end(), resolved.begin(), resolved.end());
    (void)in_file;
    return in_folder == canonical_folder_.end();
}

Status ResourceFolder::check(const std::string& reference, const fs::path& from) const {
    if (allow_outside_) return Status::success();
    if (reference.find('\0') != std::string::npos)
        return {ErrorCode::bad_format, "it contains a NUL character"};
    if (const std::string_view scheme = uri_scheme(reference); !scheme.empty()) {
        if (scheme.size() == 1)
            return refused(
                "it is an absolute Windows path; only paths relative to the scene's "
                "folder are allowed");
        return refused("it has the URI scheme '" + std::string(scheme) + ":'; only relative paths" +
                       (scheme == "data" ? std::string(" and base64 data: URIs of a buffer or "
                                                       "image type")
                                         : std::string()) +
                       " are allowed");
    }
    if (!reference.empty() && reference[0] == '/')
        return refused(
            "it is an absolute path; only paths relative to the scene's folder are "
            "allowed");
    // Lexically first, so that '..' is refused whether or not the file exists.
    const fs::path candidate = (from / reference).lexically_normal();
    const fs::path inside = candidate.lexically_relative(folder_.lexically_normal());
    if (inside.empty() || *inside.begin() == "..")
        return refused("its '..' components lead outside the scene's folder");
    std::error_code ec;
    if (fs::exists(candidate, ec) && !holds(candidate))
        return refused("a symbolic link takes it outside the scene's folder");
    return Status::success();
}

}  // namespace tessera::scene
