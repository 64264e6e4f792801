// MTL files: MtlLibraryReader (see mtl_library.h).
#include "scene/mtl_library.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <istream>
#include <map>
#include <string>
#include <vector>

#include "scene/obj_text.h"
#include "tessera/io/image_io.h"
#include "tessera/status.h"

namespace tessera::scene::obj_detail {

namespace fs = std::filesystem;

bool MtlLibraryReader::operator()(const std::string& mat_id,
                                  std::vector<tinyobj::material_t>* materials,
                                  std::map<std::string, int>* material_map, std::string* warn,
                                  std::string* err) {
    (void)warn;
    (void)err;
    const std::string name = with_forward_slashes(mat_id);
    if (Status s = folder_.check(name, obj_dir_); !s.ok()) {
        if (refused.ok())
            refused = Status(s.code(),
                             "material library " + quoted(mat_id) + " is refused: " + s.message());
        return false;
    }
    fs::path file(name);
    if (file.is_relative()) file = obj_dir_ / file;
    if (!loaded_.insert(file.lexically_normal().string()).second) return false;

    std::string reason;
    Result<std::vector<uint8_t>> bytes =
        regular_file(file, reason) ? io::read_file(file.string())
                                   : Result<std::vector<uint8_t>>(ErrorCode::io_error, reason);
    if (!bytes.ok()) {
        warnings.push_back("material library " + quoted(name) + " cannot be read (" +
                           bytes.status().message() +
                           "): faces using its materials get the default material");
        return false;
    }
    files_read.push_back(file.string());
    std::string text(bytes->begin(), bytes->end());
    bytes = Result<std::vector<uint8_t>>(std::vector<uint8_t>());

    struct Block {
        size_t begin;
        std::string name;
    };
    std::vector<Block> blocks{{0, ""}};  // the lines before the first newmtl
    std::string line_text;
    (void)for_each_line(text, [&](size_t, size_t begin, size_t end) -> Status {
        // LoadMtl's own reading of a line: trailing spaces and tabs trimmed, up to a NUL.
        line_text.assign(text, begin, end - begin);
        line_text.erase(line_text.find_last_not_of(" \t") + 1);
        const char* token = line_text.c_str();
        token += std::strspn(token, " \t");
        if (std::strncmp(token, "newmtl", 6) == 0 && is_space(token[6]))
            blocks.push_back({begin, std::string(token + 7)});
        return Status::success();
    });
    for (size_t i = 0; i < blocks.size(); ++i) {
        const bool last = i + 1 == blocks.size();
        if (blocks[i].name.empty() && !last) continue;
        const size_t end = last ? text.size() : blocks[i + 1].begin;
        MemoryBuffer buffer(text.data() + blocks[i].begin, text.data() + end);
        std::istream in(&buffer);
        std::string mtl_warn, mtl_err;
        tinyobj::LoadMtl(material_map, materials, &in, &mtl_warn, &mtl_err);
        for (const std::string* s : {&mtl_warn, &mtl_err})
            for (size_t b = 0; b < s->size();) {
                size_t e = s->find('\n', b);
                if (e == std::string::npos) e = s->size();
                if (e > b) warnings.push_back(name + ": " + s->substr(b, e - b));
                b = e + 1;
            }
    }
    dirs.resize(materials->size(), file.parent_path());
    return false;
}

}  // namespace tessera::scene::obj_detail
