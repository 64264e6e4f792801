// Wavefront OBJ/MTL in, through Debian's tinyobjloader (2.0.0rc10).
//
// What the loader does (render-contract.md, "OBJ"), and the choices it makes where the contract
// is silent:
// - One Mesh and one Instance (identity world, named after the file). One Primitive per
//   (material, has-normals) pair, in the order of first use; faces keep their file order.
// - Faces are fanned (v0, vi, vi+1) in the file's vertex order; tinyobjloader's own
//   triangulation is off (it picks other diagonals). Faces with fewer than 3 vertices are skipped
//   with a warning.
// - Vertices are the unique (v, vt, vn) index triples of a primitive, so shared corners stay
//   shared. Texture v is flipped (v' = 1 - v); a face vertex without vt gets uv (0,0) exactly;
//   a primitive in which no vertex has a vt has empty uvs (which reads as (0,0) too).
// - Normals: a face counts as having normals only if every one of its vertices has a vn. Faces
//   that do and faces that do not go to separate primitives; the latter get empty normals (flat
//   normals, computed by the renderer), and their vn indices are ignored.
// - Materials: tinyobjloader's MTL parser (LoadMtl), one call per newmtl block (see
//   MtlLibraryReader: this works around a bug that breaks "no Kd: 0, or 0.6 when map_Kd is
//   given" for every material after the first one with a Kd). Base colour = (Kd, 1); map_Kd is
//   the base colour texture, its path relative to the MTL file's directory (then the OBJ's),
//   backslashes read as '/'. Wrap repeat, not double-sided. Only materials that faces use are in
//   Scene::materials (first-use order). usemtl of an unknown name, and faces before any usemtl:
//   the default material (-1, white).
// - A missing or unreadable MTL file is a warning, not an error: its materials are then unknown
//   and their faces get the default material (tinyobjloader's behaviour; such files are common
//   and their geometry is still worth drawing). A missing or undecodable texture is an error.
// - Vertex colours, lines ('l'), points ('p'), skin weights ('vw') and tags ('t') are ignored.
// - Errors: the file cannot be opened (io_error); NUL bytes or UTF-16 text; a coordinate that is
//   missing, not a number, NaN, infinite or out of float range; an index that is 0, out of int
//   range, or refers to an element that does not exist (relative indices count the elements
//   defined before the face, as tinyobjloader does; absolute ones may refer forward). A file
//   without faces is an empty scene with a warning.
//
// tinyobjloader is checked line by line before it runs (scan_obj mirrors its tokenizer), because
// on its own it misreads some input silently: a failed number parse reads as 0 ("nan", "inf",
// "1e99999999999"), an exponent past INT_MAX/10 overflows, a relative index one before the
// first element reads as "absent" (-1), a face of more than 255 vertices has its count
// truncated to a byte, atoi wraps indices beyond int, 't' lines allocate up to 8192 x 3 values
// each whatever their length, and a negative joint in a 'vw' line fails the whole file.
//
// The CMake target tinyobjloader::tinyobjloader is Debian's float build (the _double target is
// the one that defines TINYOBJLOADER_USE_DOUBLE); the header is used as the target configures
// it, and this code works with either real_t.
#include <sys/stat.h>
#include <tiny_obj_loader.h>

#include <cerrno>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <istream>
#include <map>
#include <new>
#include <set>
#include <streambuf>
#include <string>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "scene/scene_io.h"
#include "tessera/io/image_io.h"

namespace tessera::scene {
namespace {

namespace fs = std::filesystem;

// tinyobjloader's IS_SPACE, IS_DIGIT and IS_NEW_LINE.
bool is_space(char c) { return c == ' ' || c == '\t'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_new_line(char c) { return c == '\r' || c == '\n' || c == '\0'; }

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string with_forward_slashes(std::string s) {
    for (char& c : s)
        if (c == '\\') c = '/';
    return s;
}

// Calls f(line_number, begin, end) for each line of `text`, split as tinyobjloader's
// safeGetline splits it: "\n", "\r\n" and a lone "\r" each end a line, and a last line without an
// ending counts. Stops at the first error f returns.
template <class F>
Status for_each_line(const std::string& text, F&& f) {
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

bool regular_file(const fs::path& path, std::string& reason) {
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

// ------------------------------------------------------------------------------------------------
// The check before tinyobjloader runs.

enum class Number { ok, missing, not_a_number, out_of_range };

// Whether tinyobjloader's tryParseDouble accepts [s, e) (it reads the longest prefix of the form
// [+-](digits[.digits]|.digits)([eE][+-]digits) and leaves the default, 0, when there is none),
// and whether the value is representable (its exponent arithmetic overflows an int from
// 2147483648 on; any exponent past 9999 is out of range for a float anyway, or underflows).
Number tinyobj_number(const char* s, const char* e) {
    if (s >= e) return Number::missing;
    const char* c = s;
    bool leading_dot = false;
    if (*c == '+' || *c == '-') {
        ++c;
        if (c != e && *c == '.') leading_dot = true;
    } else if (*c == '.') {
        leading_dot = true;
    } else if (!is_digit(*c)) {
        return Number::not_a_number;
    }
    if (!leading_dot) {
        int digits = 0;
        while (c != e && is_digit(*c)) ++c, ++digits;
        if (digits == 0) return Number::not_a_number;
    }
    if (c == e) return Number::ok;
    if (*c == '.') {
        ++c;
        while (c != e && is_digit(*c)) ++c;
        if (c == e) return Number::ok;
    }
    if (*c != 'e' && *c != 'E') return Number::ok;
    ++c;
    if (c != e && (*c == '+' || *c == '-'))
        ++c;
    else if (c == e || !is_digit(*c))
        return Number::not_a_number;
    long long exponent = 0;
    int digits = 0;
    while (c != e && is_digit(*c)) {
        if (exponent > 214748364) return Number::not_a_number;  // tinyobjloader gives up here
        exponent = exponent * 10 + (*c - '0');
        ++c, ++digits;
    }
    if (digits == 0) return Number::not_a_number;
    return exponent > 9999 ? Number::out_of_range : Number::ok;
}

struct ObjScan {
    std::vector<uint32_t> face_sizes;  // vertex counts of the faces with 3 or more, in file order
    size_t vertices = 0, texcoords = 0, normals = 0;  // 'v', 'vt' and 'vn' lines
    size_t ignored_elements = 0;                      // 'l' and 'p' lines
    std::vector<std::string> warnings;
    size_t degenerate_faces = 0;
};

struct MaxIndex {
    long value = 0;
    size_t line = 0;
};

Status line_error(ErrorCode code, const std::string& path, size_t line, const std::string& what) {
    return {code, path + ": line " + std::to_string(line) + ": " + what};
}

// Reads the numbers that tinyobjloader reads after a 'v', 'vn' or 'vt' keyword (parseReal:
// skip spaces and tabs, the token runs to the next space, tab or CR); `required` of the `count`
// must be there, and every one that is there must be a number.
Status check_numbers(const char* token, int count, int required, const std::string& path,
                     size_t line, const char* keyword) {
    for (int i = 0; i < count; ++i) {
        token += std::strspn(token, " \t");
        const char* end = token + std::strcspn(token, " \t\r");
        switch (tinyobj_number(token, end)) {
            case Number::ok:
                break;
            case Number::missing:
                if (i < required)
                    return line_error(ErrorCode::bad_format, path, line,
                                      std::string("'") + keyword + "' needs " +
                                          std::to_string(required) + " numbers, found " +
                                          std::to_string(i));
                return Status::success();
            case Number::not_a_number:
                return line_error(ErrorCode::bad_format, path, line,
                                  quoted(std::string(token, end)) + " is not a number");
            case Number::out_of_range:
                return line_error(ErrorCode::bad_format, path, line,
                                  quoted(std::string(token, end)) + " is out of range");
        }
        token = end;
    }
    return Status::success();
}

// One index of a face vertex, read where tinyobjloader reads it (atoi at `token`).
Status check_index(const char* token, size_t defined, MaxIndex& max, const char* what,
                   const std::string& path, size_t line) {
    errno = 0;
    const long value = std::strtol(token, nullptr, 10);
    const std::string text(token, std::strcspn(token, "/ \t\r"));
    if (value == 0)
        return line_error(ErrorCode::bad_format, path, line,
                          "face " + std::string(what) + " index " + quoted(text) +
                              " is not a valid index (OBJ indices start at 1)");
    if (errno == ERANGE || value > INT_MAX || value < INT_MIN)
        return line_error(
            ErrorCode::out_of_range, path, line,
            "face " + std::string(what) + " index " + quoted(text) + " is out of range");
    if (value < 0) {
        if (size_t(-value) > defined)
            return line_error(ErrorCode::out_of_range, path, line,
                              "relative " + std::string(what) + " index " + std::to_string(value) +
                                  " is out of range (" + std::to_string(defined) +
                                  " defined before it)");
    } else if (value > max.value) {
        max.value = value;
        max.line = line;
    }
    return Status::success();
}

// Checks the whole file as tinyobjloader will read it, records each face's vertex count, and
// turns the lines that are ignored but that tinyobjloader might choke on into comments: 't'
// (tags), 'vw' (skin weights), 'l' and 'p' (lines and points, not drawn). Backslashes in mtllib
// lines become '/' (tinyobjloader would read them as escapes), except before a space.
Status scan_obj(std::string& text, const std::string& path, ObjScan& scan) {
    if (text.size() >= 2 && ((uint8_t(text[0]) == 0xFE && uint8_t(text[1]) == 0xFF) ||
                             (uint8_t(text[0]) == 0xFF && uint8_t(text[1]) == 0xFE)))
        return {ErrorCode::bad_format, path + ": UTF-16 text is not supported (save it as UTF-8)"};
    if (text.size() >= 3 && uint8_t(text[0]) == 0xEF && uint8_t(text[1]) == 0xBB &&
        uint8_t(text[2]) == 0xBF)
        text[0] = text[1] = text[2] = ' ';  // a UTF-8 byte order mark: skipped like spaces

    MaxIndex max_v, max_vt, max_vn;
    std::string line_text;
    Status status = for_each_line(text, [&](size_t line, size_t begin, size_t end) -> Status {
        line_text.assign(text, begin, end - begin);
        if (line_text.find('\0') != std::string::npos)
            return line_error(ErrorCode::bad_format, path, line,
                              "a NUL byte (binary data, not an OBJ text file)");
        const char* start = line_text.c_str();
        const char* token = start + std::strspn(start, " \t");
        const size_t at = begin + size_t(token - start);  // where `token` is in `text`
        if (token[0] == '\0' || token[0] == '#') return Status::success();

        if (token[0] == 'v' && is_space(token[1])) {
            ++scan.vertices;
            return check_numbers(token + 2, 3, 3, path, line, "v");
        }
        if (token[0] == 'v' && token[1] == 'n' && is_space(token[2])) {
            ++scan.normals;
            return check_numbers(token + 3, 3, 3, path, line, "vn");
        }
        if (token[0] == 'v' && token[1] == 't' && is_space(token[2])) {
            ++scan.texcoords;
            return check_numbers(token + 3, 2, 1, path, line, "vt");
        }
        if ((token[0] == 'v' && token[1] == 'w' && is_space(token[2])) ||
            (token[0] == 't' && is_space(token[1]))) {
            text[at] = '#';
            return Status::success();
        }
        if ((token[0] == 'l' || token[0] == 'p') && is_space(token[1])) {
            ++scan.ignored_elements;
            text[at] = '#';
            return Status::success();
        }
        if (token[0] == 'f' && is_space(token[1])) {
            // tinyobjloader's face loop and parseTriple, pointer step for pointer step.
            const char* t = token + 2;
            t += std::strspn(t, " \t");
            size_t count = 0;
            while (!is_new_line(t[0])) {
                if (Status s = check_index(t, scan.vertices, max_v, "vertex", path, line); !s.ok())
                    return s;
                t += std::strcspn(t, "/ \t\r");
                if (t[0] == '/') {
                    ++t;
                    if (t[0] == '/') {
                        ++t;
                        if (Status s = check_index(t, scan.normals, max_vn, "normal", path, line);
                            !s.ok())
                            return s;
                        t += std::strcspn(t, "/ \t\r");
                    } else {
                        if (Status s =
                                check_index(t, scan.texcoords, max_vt, "texcoord", path, line);
                            !s.ok())
                            return s;
                        t += std::strcspn(t, "/ \t\r");
                        if (t[0] == '/') {
                            ++t;
                            if (Status s =
                                    check_index(t, scan.normals, max_vn, "normal", path, line);
                                !s.ok())
                                return s;
                            t += std::strcspn(t, "/ \t\r");
                        }
                    }
                }
                ++count;
                t += std::strspn(t, " \t\r");
            }
            if (count >= 3) {
                if (count > UINT32_MAX)
                    return line_error(ErrorCode::bad_format, path, line, "too many vertices");
                scan.face_sizes.push_back(uint32_t(count));
            } else {
                if (++scan.degenerate_faces <= 10)
                    scan.warnings.push_back(path + ": line " + std::to_string(line) +
                                            ": a face with " + std::to_string(count) +
                                            " vertices is skipped");
            }
            return Status::success();
        }
        if (std::strncmp(token, "mtllib", 6) == 0 && is_space(token[6])) {
            const size_t len = std::strlen(token);
            for (size_t i = 7; i < len; ++i)
                if (text[at + i] == '\\' && (i + 1 == len || text[at + i + 1] != ' '))
                    text[at + i] = '/';
        }
        return Status::success();
    });
    if (!status.ok()) return status;

    if (scan.degenerate_faces > 10)
        scan.warnings.push_back(path + ": " + std::to_string(scan.degenerate_faces - 10) +
                                " more faces with fewer than 3 vertices are skipped");
    if (scan.ignored_elements > 0)
        scan.warnings.push_back(path + ": " + std::to_string(scan.ignored_elements) +
                                " line and point elements ('l', 'p') are ignored");
    struct Check {
        const MaxIndex& max;
        size_t defined;
        const char* what;
    };
    for (const Check& c :
         {Check{max_v, scan.vertices, "vertex"}, Check{max_vt, scan.texcoords, "texcoord"},
          Check{max_vn, scan.normals, "normal"}})
        if (size_t(c.max.value) > c.defined)
            return line_error(ErrorCode::out_of_range, path, c.max.line,
                              std::string(c.what) + " index " + std::to_string(c.max.value) +
                                  " is out of range (the file has " + std::to_string(c.defined) +
                                  ")");
    return Status::success();
}

// ------------------------------------------------------------------------------------------------
// MTL files.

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
class MtlLibraryReader final : public tinyobj::MaterialReader {
  public:
    explicit MtlLibraryReader(fs::path obj_dir) : obj_dir_(std::move(obj_dir)) {}

    bool operator()(const std::string& mat_id, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* material_map, std::string* warn,
                    std::string* err) override {
        (void)warn;
        (void)err;
        const std::string name = with_forward_slashes(mat_id);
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

    std::vector<fs::path> dirs;         // per material: the directory of its MTL file
    std::vector<std::string> warnings;  // without the OBJ's name

  private:
    fs::path obj_dir_;
    std::set<std::string> loaded_;
};

// ------------------------------------------------------------------------------------------------
// Building the scene.

bool is_png(const std::vector<uint8_t>& b) {
    static const uint8_t magic[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    return b.size() >= 8 && std::memcmp(b.data(), magic, 8) == 0;
}
bool is_jpeg(const std::vector<uint8_t>& b) {
    return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

struct VertexKey {
    int v, vt, vn;
    bool operator==(const VertexKey&) const = default;
};
struct VertexKeyHash {
    size_t operator()(const VertexKey& k) const {
        uint64_t h = uint64_t(uint32_t(k.v)) * 0x9E3779B97F4A7C15ull;
        h ^= (uint64_t(uint32_t(k.vt)) + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
        h ^= (uint64_t(uint32_t(k.vn)) + 0x165667B19E3779F9ull) * 0xD6E8FEB86659FD93ull;
        return size_t(h ^ (h >> 29));
    }
};

struct PrimitiveBuilder {
    Primitive primitive;
    bool normals = false;
    bool any_uv = false;
    std::unordered_map<VertexKey, uint32_t, VertexKeyHash> vertices;
};

bool float_range(double x) { return std::isfinite(x) && std::fabs(x) <= double(FLT_MAX); }

class ObjLoader {
  public:
    explicit ObjLoader(const std::string& path) : path_(path) {}

    Result<Scene> load() {
        std::string reason;
        if (!regular_file(path_, reason))
            return {ErrorCode::io_error, path_ + ": cannot open (" + reason + ")"};
        std::string text;
        {
            Result<std::vector<uint8_t>> bytes = io::read_file(path_);
            if (!bytes.ok())
                return {bytes.status().code(), path_ + ": " + bytes.status().message()};
            text.assign(bytes->begin(), bytes->end());
        }
        obj_dir_ = fs::path(path_).parent_path();
        if (obj_dir_.empty()) obj_dir_ = ".";

        ObjScan scan;
        if (Status s = scan_obj(text, path_, scan); !s.ok()) return s;

        tinyobj::attrib_t attrib;
        std::vector<tinyobj::shape_t> shapes;
        std::vector<tinyobj::material_t> materials;
        std::string warn, err;
        MtlLibraryReader reader(obj_dir_);
        MemoryBuffer buffer(text.data(), text.data() + text.size());
        std::istream in(&buffer);
        const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &reader,
                                         /*triangulate=*/false, /*default_vcols_fallback=*/false);
        text = std::string();
        if (!ok) {
            std::string message = lines_of(err, "; ");
            if (message.empty()) message = "tinyobjloader cannot read it";
            return {ErrorCode::bad_format, path_ + ": " + message};
        }
        add_tinyobj_warnings(warn);
        add_tinyobj_warnings(err);
        for (const std::string& w : reader.warnings) scene_.warnings.push_back(path_ + ": " + w);
        for (std::string& w : scan.warnings) scene_.warnings.push_back(std::move(w));
        if (reader.dirs.size() != materials.size()) reader.dirs.resize(materials.size(), obj_dir_);

        if (Status s = check_attributes(attrib); !s.ok()) return s;
        if (Status s = build(attrib, shapes, materials, reader.dirs, scan.face_sizes); !s.ok())
            return s;
        if (Status s = validate(scene_); !s.ok()) return {s.code(), path_ + ": " + s.message()};
        return std::move(scene_);
    }

  private:
    static std::string lines_of(const std::string& s, const char* separator) {
        std::string out;
        for (size_t b = 0; b < s.size();) {
            size_t e = s.find('\n', b);
            if (e == std::string::npos) e = s.size();
            if (e > b) out += (out.empty() ? "" : separator) + s.substr(b, e - b);
            b = e + 1;
        }
        return out;
    }

    void add_tinyobj_warnings(std::string warn) {
        // Faces of fewer than 3 vertices are reported from the scan, with their lines (and this
        // warning of tinyobjloader's ends in "\n.", which would run into the next one).
        const std::string degenerate = "Degenerated face found\n.";
        for (size_t at; (at = warn.find(degenerate)) != std::string::npos;)
            warn.erase(at, degenerate.size());
        for (size_t b = 0; b < warn.size();) {
            size_t e = warn.find('\n', b);
            if (e == std::string::npos) e = warn.size();
            const std::string line = warn.substr(b, e - b);
            b = e + 1;
            if (line.empty() || line == "Failed to load material file(s). Use default material.")
                continue;
            scene_.warnings.push_back(path_ + ": " + line);
        }
    }

    Status check_attributes(const tinyobj::attrib_t& attrib) {
        struct Array {
            const std::vector<tinyobj::real_t>& values;
            size_t width;
            const char* keyword;
        };
        for (const Array& a : {Array{attrib.vertices, 3, "v"}, Array{attrib.normals, 3, "vn"},
                               Array{attrib.texcoords, 2, "vt"}}) {
            if (a.values.size() % a.width != 0)
                return {ErrorCode::bad_format, path_ + ": tinyobjloader returned " +
                                                   std::to_string(a.values.size()) +
                                                   " values for '" + a.keyword + "' lines"};
            for (size_t i = 0; i < a.values.size(); ++i)
                if (!float_range(double(a.values[i])))
                    return {ErrorCode::bad_format,
                            path_ + ": '" + a.keyword + "' number " +
                                std::to_string(i / a.width + 1) +
                                " holds a value that is infinite, NaN or out of float range"};
        }
        return Status::success();
    }

    Status build(const tinyobj::attrib_t& attrib, const std::vector<tinyobj::shape_t>& shapes,
                 const std::vector<tinyobj::material_t>& materials,
                 const std::vector<fs::path>& material_dirs,
                 const std::vector<uint32_t>& face_sizes) {
        const size_t nv = attrib.vertices.size() / 3, nt = attrib.texcoords.size() / 2,
                     nn = attrib.normals.size() / 3;

        // tinyobjloader's faces, all shapes in order, are the scan's faces: their counts agree
        // modulo 256 (it keeps them in a byte) and the indices add up.
        size_t faces = 0;
        for (const tinyobj::shape_t& shape : shapes) {
            const tinyobj::mesh_t& mesh = shape.mesh;
            if (mesh.material_ids.size() != mesh.num_face_vertices.size())
                return mismatch("material ids");
            size_t indices = 0;
            for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f, ++faces) {
                if (faces >= face_sizes.size() ||
                    (face_sizes[faces] & 0xFF) != mesh.num_face_vertices[f])
                    return mismatch("face sizes");
                indices += face_sizes[faces];
            }
            if (indices != mesh.indices.size()) return mismatch("index counts");
        }
        if (faces != face_sizes.size()) return mismatch("face counts");

        std::vector<PrimitiveBuilder> builders;
        std::map<std::pair<int, bool>, size_t> builder_of;  // (tinyobj material, normals)
        std::map<int, int> material_of;                     // tinyobj material -> scene material
        std::vector<int> used_materials;                    // tinyobj ids, first-use order
        std::vector<uint32_t> corner;
        faces = 0;
        for (const tinyobj::shape_t& shape : shapes) {
            const tinyobj::mesh_t& mesh = shape.mesh;
            size_t offset = 0;
            for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f, ++faces) {
                const size_t n = face_sizes[faces];
                const tinyobj::index_t* idx = mesh.indices.data() + offset;
                offset += n;
                bool normals = true;
                for (size_t k = 0; k < n; ++k) {
                    const tinyobj::index_t& i = idx[k];
                    if (i.vertex_index < 0 || size_t(i.vertex_index) >= nv ||
                        i.texcoord_index < -1 ||
                        (i.texcoord_index >= 0 && size_t(i.texcoord_index) >= nt) ||
                        i.normal_index < -1 ||
                        (i.normal_index >= 0 && size_t(i.normal_index) >= nn))
                        return {ErrorCode::out_of_range,
                                path_ + ": face " + std::to_string(faces + 1) +
                                    " refers to a vertex, texcoord or normal that does not exist"};
                    if (i.normal_index < 0) normals = false;
                }
                const int m = mesh.material_ids[f];
                if (m < -1 || m >= int(materials.size()))
                    return {ErrorCode::bad_format, path_ + ": face " + std::to_string(faces + 1) +
                                                       " has material " + std::to_string(m) +
                                                       ", which does not exist"};
                if (m >= 0 && material_of.emplace(m, int(used_materials.size())).second)
                    used_materials.push_back(m);

                auto [it, added] = builder_of.emplace(std::make_pair(m, normals), builders.size());
                if (added) {
                    builders.emplace_back();
                    builders.back().primitive.material = m < 0 ? -1 : material_of[m];
                    builders.back().normals = normals;
                }
                PrimitiveBuilder& b = builders[it->second];
                corner.resize(n);
                for (size_t k = 0; k < n; ++k) {
                    if (Status s = vertex(b, attrib, idx[k], corner[k]); !s.ok()) return s;
                }
                for (size_t k = 1; k + 1 < n; ++k) {
                    b.primitive.indices.push_back(corner[0]);
                    b.primitive.indices.push_back(corner[k]);
                    b.primitive.indices.push_back(corner[k + 1]);
                }
            }
        }

        for (int m : used_materials) {
            if (Status s = add_material(materials[size_t(m)], material_dirs[size_t(m)]); !s.ok())
                return s;
        }
        if (builders.empty()) {
            scene_.warnings.push_back(path_ + ": no faces: the scene is empty");
            return Status::success();
        }
        Mesh mesh;
        mesh.name = fs::path(path_).stem().string();
        for (PrimitiveBuilder& b : builders) {
            if (!b.any_uv) b.primitive.uvs.clear();
            b.vertices.clear();
            mesh.primitives.push_back(std::move(b.primitive));
        }
        scene_.meshes.push_back(std::move(mesh));
        Instance instance;
        instance.mesh = 0;
        instance.name = scene_.meshes[0].name;
        scene_.instances.push_back(std::move(instance));
        return Status::success();
    }

    Status mismatch(const char* what) {
        return {ErrorCode::bad_format,
                path_ + ": tinyobjloader's faces do not match the file (" + what + ")"};
    }

    Status vertex(PrimitiveBuilder& b, const tinyobj::attrib_t& attrib, const tinyobj::index_t& i,
                  uint32_t& out) {
        const VertexKey key{i.vertex_index, i.texcoord_index, b.normals ? i.normal_index : -1};
        auto found = b.vertices.find(key);
        if (found != b.vertices.end()) {
            out = found->second;
            return Status::success();
        }
        Primitive& p = b.primitive;
        if (p.positions.size() >= UINT32_MAX)
            return {ErrorCode::bad_format, path_ + ": more than 2^32 vertices in one primitive"};
        out = uint32_t(p.positions.size());
        b.vertices.emplace(key, out);
        const auto* v = attrib.vertices.data() + 3 * size_t(key.v);
        p.positions.emplace_back(float(v[0]), float(v[1]), float(v[2]));
        if (b.normals) {
            const auto* n = attrib.normals.data() + 3 * size_t(key.vn);
            p.normals.emplace_back(float(n[0]), float(n[1]), float(n[2]));
        }
        if (key.vt >= 0) {
            const auto* t = attrib.texcoords.data() + 2 * size_t(key.vt);
            p.uvs.emplace_back(float(t[0]), float(1.0 - double(t[1])));
            b.any_uv = true;
        } else {
            p.uvs.emplace_back(0.0f, 0.0f);
        }
        return Status::success();
    }

    Status add_material(const tinyobj::material_t& m, const fs::path& mtl_dir) {
        Material out;
        out.name = m.name;
        for (int c = 0; c < 3; ++c)
            if (!float_range(double(m.diffuse[c])))
                return {ErrorCode::bad_format, path_ + ": material " + quoted(m.name) +
                                                   ": Kd is infinite, NaN or out of float range"};
        out.base_color_factor =
            vec4(float(m.diffuse[0]), float(m.diffuse[1]), float(m.diffuse[2]), 1.0f);
        out.wrap_u = out.wrap_v = Wrap::repeat;
        out.double_sided = false;
        if (!m.diffuse_texname.empty()) {
            Result<int> image = texture(with_forward_slashes(m.diffuse_texname), m.name, mtl_dir);
            if (!image.ok()) return image.status();
            out.base_color_image = *image;
        }
        scene_.materials.push_back(std::move(out));
        return Status::success();
    }

    Result<int> texture(const std::string& name, const std::string& material,
                        const fs::path& mtl_dir) {
        const fs::path relative(name);
        fs::path file = relative.is_absolute() ? relative : mtl_dir / relative;
        if (relative.is_relative() && mtl_dir != obj_dir_) {
            std::error_code ec;
            if (!fs::exists(file, ec) && fs::exists(obj_dir_ / relative, ec))
                file = obj_dir_ / relative;
        }
        const std::string key = file.lexically_normal().string();
        if (auto it = image_of_.find(key); it != image_of_.end()) return it->second;

        const std::string where =
            path_ + ": material " + quoted(material) + ": texture " + quoted(name) + ": ";
        std::string reason;
        if (!regular_file(file, reason))
            return Result<int>(ErrorCode::io_error, where + "cannot open " + quoted(file.string()) +
                                                        " (" + reason + ")");
        Result<std::vector<uint8_t>> bytes = io::read_file(file.string());
        if (!bytes.ok())
            return Result<int>(bytes.status().code(), where + bytes.status().message());
        Result<ColorImage> pixels =
            io::load_image_from_memory(bytes->data(), bytes->size(), file.string());
        if (!pixels.ok())
            return Result<int>(pixels.status().code(), where + pixels.status().message());
        SceneImage image;
        image.pixels = std::move(*pixels);
        if (is_png(*bytes)) {
            image.mime_type = "image/png";
            image.encoded = std::move(*bytes);
        } else if (is_jpeg(*bytes)) {
            image.mime_type = "image/jpeg";
            image.encoded = std::move(*bytes);
        }  // another format stb decodes: no encoded bytes, to be re-encoded when saved
        image.name = name;
        const int index = int(scene_.images.size());
        scene_.images.push_back(std::move(image));
        image_of_.emplace(key, index);
        return index;
    }

    std::string path_;
    fs::path obj_dir_;
    Scene scene_;
    std::map<std::string, int> image_of_;
};

}  // namespace

Result<Scene> load_obj(const std::string& path) {
    try {
        ObjLoader loader(path);
        return loader.load();
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory, path + ": out of memory"};
    } catch (const std::exception& e) {
        return {ErrorCode::bad_format, path + ": " + e.what()};
    } catch (...) {
        return {ErrorCode::bad_format, path + ": unexpected error while loading"};
    }
}

}  // namespace tessera::scene
