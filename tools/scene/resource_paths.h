// Where a scene file's references to other files may lead: glTF buffer and image URIs, OBJ
// mtllib names and MTL texture maps must stay inside the scene file's folder (its subfolders
// included) unless the user allows more (LoadOptions::allow_outside_paths).
//
// Refused: a URI scheme ("file:", "http:", "C:"; glTF data: URIs are read from memory and never
// reach a file), an absolute path, '..' components that climb out of the folder, and a path
// that symbolic links take out of it (the file's canonical path is compared with the folder's).
// The check is made when the file is looked up; a link changed between the check and the read
// is not caught.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "tessera/status.h"

namespace tessera::scene {

// The name of the option that lifts the restriction, for messages.
inline constexpr const char* kAllowOutsidePathsOption = "--allow-outside-paths";

// `uri` with its %XX escapes decoded exactly as tinygltf 2.7.0 decodes a URI before it opens
// the file ('+' reads as a space, a non-hex digit as 0), so that the check sees the path that
// will be opened.
std::string decoded_gltf_uri(std::string_view uri);

// Whether `uri` starts with an RFC 3986 scheme ("data:", "file:", "https:", a drive "C:").
bool has_uri_scheme(std::string_view uri);

class ResourceFolder {
  public:
    // The folder of `scene_file` (the path as given: "." for a bare file name), which resources
    // must stay in unless `allow_outside`.
    ResourceFolder(const std::string& scene_file, bool allow_outside);

    const std::filesystem::path& path() const { return folder_; }
    bool allows_outside() const { return allow_outside_; }

    // Checks `reference`, a path as written in the scene ('/'-separated, already decoded),
    // looked up relative to the folder `from` (this folder or one inside it). The message says
    // what is wrong without naming the reference or the scene file; callers put those in front.
    Status check(const std::string& reference, const std::filesystem::path& from) const;

    // Whether `file` exists and, symbolic links and '..' resolved, lies inside the folder
    // (whether outside paths are allowed or not).
    bool holds(const std::filesystem::path& file) const;

  private:
    std::filesystem::path folder_;
    std::filesystem::path canonical_folder_;  // empty when it cannot be resolved
    bool allow_outside_;
};

}  // namespace tessera::scene
