// MTL files: the tinyobj::MaterialReader that the OBJ loader hands to tinyobjloader.
// Include this only from sources that link tinyobjloader::tinyobjloader (it configures the
// header's real_t).
#pragma once

#include <tiny_obj_loader.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "scene/resource_paths.h"
#include "tessera/status.h"

namespace tessera::scene::obj_detail {

// Reads the MTL files named by mtllib with tinyobjloader's LoadMtl, relative to the OBJ's
// directory, and remembers which file each material came from (textures are relative to it).
//
// LoadMtl does not reset its "has Kd" flag at newmtl, so after the first material with a Kd,
// a material with map_Kd but no Kd keeps diffuse 0 instead of 0.6. Each newmtl block is
// therefore given to LoadMtl on its own, with the blocks it would have dropped (the properties
// before the first newmtl, a newmtl without a name) left out as it leaves them out.
//
// tinyobjloader stops at the first file of an mtllib line that its reader loads; this reader
// reports every file as not loaded so that all of them are read (and drops the "Failed to load
// material file(s)" warning that this causes).
//
// A library that `folder` refuses (resource_paths.h) is not read; the first refusal is kept
// in `refused` for the loader to report as its error.
class MtlLibraryReader final : public tinyobj::MaterialReader {
  public:
    MtlLibraryReader(std::filesystem::path obj_dir, const ResourceFolder& folder)
        : obj_dir_(std::move(obj_dir)), folder_(folder) {}

    bool operator()(const std::string& mat_id, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* material_map, std::string* warn,
                    std::string* err) override;

    std::vector<std::filesystem::path> dirs;  // per material: the directory of its MTL file
    std::vector<std::string> warnings;        // without the OBJ's name
    std::vector<std::string> files_read;      // the MTL files read, for Scene::source_files
    Status refused;                           // without the OBJ's name

  private:
    std::filesystem::path obj_dir_;
    const ResourceFolder& folder_;
    std::set<std::string> loaded_;
};

}  // namespace tessera::scene::obj_detail
