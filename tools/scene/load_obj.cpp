// Wavefront OBJ/MTL in, through Debian's tinyobjloader (2.0.0rc10).
//
// What the loader does (render-contract.md, "OBJ"), and the choices it makes where the contract
// is silent:
// - One Mesh and one Instance (identity world, named after the file). One Primitive per
//   (material, has-normals) pair, in the order of first use; faces keep their file order.
// - Faces are fanned (v0, vi, vi+1) in the file's vertex order; tinyobjloader's own
//   triangulation is off (it picks other diagonals). A face with fewer than 3 vertices is an error.
// - Vertices are the unique (v, vt, vn) index triples of a primitive, so shared corners stay
//   shared. Texture v is flipped (v' = 1 - v); a face vertex without vt gets uv (0,0) exactly;
//   a primitive in which no vertex has a vt has empty uvs (which reads as (0,0) too).
// - Normals: a face counts as having normals only if every one of its vertices has a vn. Faces
//   that do and faces that do not go to separate primitives; the latter get empty normals (flat
//   normals, computed by the renderer), and their vn indices are ignored.
// - Materials: tinyobjloader's MTL parser (LoadMtl), one call per newmtl block (see
//   MtlLibraryReader in mtl_library.h: this works around a bug that breaks "no Kd: 0, or 0.6
//   when map_Kd is given" for every material after the first one with a Kd). Base colour =
//   (Kd, 1); map_Kd is the base colour texture, its path relative to the MTL file's directory
//   (then the OBJ's), backslashes read as '/'. Wrap repeat, not double-sided. Only materials that
//   faces use are in Scene::materials (first-use order). usemtl of an unknown name, and faces
//   before any usemtl: the default material (-1, white).
// - A missing or unreadable MTL file is a warning, not an error: its materials are then unknown
//   and their faces get the default material (tinyobjloader's behaviour; such files are common
//   and their geometry is still worth drawing). A missing or undecodable texture is an error.
// - mtllib and map_Kd paths must stay inside the OBJ's folder unless LoadOptions allows more
//   (resource_paths.h); one that does not is an error, whether or not the file exists.
// - Lines ('l', a polyline of n vertices is n - 1 lines) and points ('p') are primitives of
//   their own, white (the default material: tinyobjloader keeps none for them), one per
//   (topology, has-normals) pair, after the faces' primitives; the scan reads them (obj_scan.h
//   says why). Vertex colours, skin weights ('vw') and tags ('t') are ignored.
// - Errors: the file cannot be opened (io_error); NUL bytes or UTF-16 text; a coordinate that is
//   missing, not a number, NaN, infinite or out of float range; an index that is 0, out of int
//   range, or refers to an element that does not exist (relative indices count the elements
//   defined before the face, as tinyobjloader does; absolute ones may refer forward). A file
//   without faces is an empty scene with a warning.
//
// tinyobjloader is checked line by line before it runs (scan_obj; obj_scan.h says why).
//
// The CMake target tinyobjloader::tinyobjloader is Debian's float build (the _double target is
// the one that defines TINYOBJLOADER_USE_DOUBLE); the header is used as the target configures
// it, and this code works with either real_t.
#include <tiny_obj_loader.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <istream>
#include <map>
#include <new>
#include <string>
#include <system_error>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "scene/memory_budget.h"
#include "scene/mtl_library.h"
#include "scene/obj_scan.h"
#include "scene/obj_text.h"
#include "scene/resource_paths.h"
#include "scene/scene_io.h"
#include "tessera/io/image_io.h"

namespace tessera::scene {
namespace {

namespace fs = std::filesystem;

using obj_detail::ElementVertex;
using obj_detail::MemoryBuffer;
using obj_detail::MtlLibraryReader;
using obj_detail::ObjScan;
using obj_detail::quoted;
using obj_detail::regular_file;
using obj_detail::scan_obj;
using obj_detail::with_forward_slashes;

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
    ObjLoader(const std::string& path, const LoadOptions& options)
        : path_(path),
          folder_(path, options.allow_outside_paths),
          budget_(options.memory_budget_bytes),
          keep_encoded_images_(options.keep_encoded_images) {}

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
        scene_.source_files.push_back(path_);
        obj_dir_ = fs::path(path_).parent_path();
        if (obj_dir_.empty()) obj_dir_ = ".";

        ObjScan scan;
        if (Status s = scan_obj(text, path_, scan); !s.ok()) return s;

        tinyobj::attrib_t attrib;
        std::vector<tinyobj::shape_t> shapes;
        std::vector<tinyobj::material_t> materials;
        std::string warn, err;
        MtlLibraryReader reader(obj_dir_, folder_);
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
        if (!reader.refused.ok())
            return {reader.refused.code(), path_ + ": " + reader.refused.message()};
        add_tinyobj_warnings(warn);
        add_tinyobj_warnings(err);
        for (const std::string& w : reader.warnings) scene_.warnings.push_back(path_ + ": " + w);
        scene_.source_files.insert(scene_.source_files.end(), reader.files_read.begin(),
                                   reader.files_read.end());
        for (std::string& w : scan.warnings) scene_.warnings.push_back(std::move(w));
        if (reader.dirs.size() != materials.size()) reader.dirs.resize(materials.size(), obj_dir_);

        if (Status s = check_attributes(attrib); !s.ok()) return s;
        if (Status s = build(attrib, shapes, materials, reader.dirs, scan); !s.ok()) return s;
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

    // (Faces of fewer than 3 vertices, which tinyobjloader warns about, are errors of the scan.)
    void add_tinyobj_warnings(const std::string& warn) {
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
                 const std::vector<fs::path>& material_dirs, const ObjScan& scan) {
        const std::vector<uint32_t>& face_sizes = scan.face_sizes;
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
        // (tinyobj material, normals, topology)
        std::map<std::tuple<int, bool, Topology>, size_t> builder_of;
        std::map<int, int> material_of;   // tinyobj material -> scene material
        std::vector<int> used_materials;  // tinyobj ids, first-use order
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

                auto [it, added] = builder_of.emplace(
                    std::make_tuple(m, normals, Topology::triangles), builders.size());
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

        if (Status s = add_lines_and_points(attrib, scan, builders, builder_of); !s.ok()) return s;
        for (int m : used_materials) {
            if (Status s = add_material(materials[size_t(m)], material_dirs[size_t(m)]); !s.ok())
                return s;
        }
        if (builders.empty()) {
            scene_.warnings.push_back(path_ + ": no faces, lines or points: the scene is empty");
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

    // The scan's 'l' and 'p' elements, white (tinyobjloader keeps no material for them): a
    // polyline of n vertices is n - 1 lines; a vertex counts as having a normal only if every
    // vertex of its element has one, as for faces.
    Status add_lines_and_points(const tinyobj::attrib_t& attrib, const ObjScan& scan,
                                std::vector<PrimitiveBuilder>& builders,
                                std::map<std::tuple<int, bool, Topology>, size_t>& builder_of) {
        const size_t nv = attrib.vertices.size() / 3, nt = attrib.texcoords.size() / 2,
                     nn = attrib.normals.size() / 3;
        std::vector<uint32_t> corner;
        auto element = [&](const ElementVertex* ev, size_t n, Topology topology) -> Status {
            bool normals = n > 0;
            for (size_t k = 0; k < n; ++k) {
                if (ev[k].v < 0 || size_t(ev[k].v) >= nv || ev[k].vt < -1 ||
                    (ev[k].vt >= 0 && size_t(ev[k].vt) >= nt) || ev[k].vn < -1 ||
                    (ev[k].vn >= 0 && size_t(ev[k].vn) >= nn))
                    return {ErrorCode::out_of_range,
                            path_ +
                                ": a line or point refers to a vertex, texcoord or normal "
                                "that does not exist"};
                if (ev[k].vn < 0) normals = false;
            }
            auto [it, added] =
                builder_of.emplace(std::make_tuple(-1, normals, topology), builders.size());
            if (added) {
                builders.emplace_back();
                builders.back().primitive.topology = topology;
                builders.back().normals = normals;
            }
            PrimitiveBuilder& b = builders[it->second];
            corner.resize(n);
            for (size_t k = 0; k < n; ++k) {
                const tinyobj::index_t i{ev[k].v, ev[k].vn, ev[k].vt};
                if (Status s = vertex(b, attrib, i, corner[k]); !s.ok()) return s;
            }
            if (topology == Topology::points) {
                b.primitive.indices.insert(b.primitive.indices.end(), corner.begin(), corner.end());
            } else {
                for (size_t k = 0; k + 1 < n; ++k)
                    b.primitive.indices.insert(b.primitive.indices.end(),
                                               {corner[k], corner[k + 1]});
            }
            return Status::success();
        };
        size_t offset = 0;
        for (uint32_t n : scan.line_sizes) {
            if (Status s = element(scan.line_vertices.data() + offset, n, Topology::lines); !s.ok())
                return s;
            offset += n;
        }
        for (const ElementVertex& ev : scan.point_vertices)
            if (Status s = element(&ev, 1, Topology::points); !s.ok()) return s;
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
        fs::path from = mtl_dir;
        if (relative.is_relative() && mtl_dir != obj_dir_) {
            std::error_code ec;
            if (!fs::exists(file, ec) && fs::exists(obj_dir_ / relative, ec)) {
                file = obj_dir_ / relative;
                from = obj_dir_;
            }
        }
        if (Status s = folder_.check(name, from); !s.ok())
            return Result<int>(s.code(), path_ + ": material " + quoted(material) + ": texture " +
                                             quoted(name) + " is refused: " + s.message());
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
        Result<io::ImageSize> size =
            io::read_image_size(bytes->data(), bytes->size(), file.string());
        if (!size.ok()) return Result<int>(size.status().code(), where + size.status().message());
        if (Status s = budget_.charge(loaded_image_bytes(size->width, size->height, bytes->size()),
                                      where.substr(0, where.size() - 2) + ", " +
                                          std::to_string(size->width) + "x" +
                                          std::to_string(size->height) + ",");
            !s.ok())
            return Result<int>(s);
        Result<ColorImage> pixels =
            io::load_image_from_memory(bytes->data(), bytes->size(), file.string());
        if (!pixels.ok())
            return Result<int>(pixels.status().code(), where + pixels.status().message());
        scene_.source_files.push_back(file.string());
        SceneImage image;
        image.pixels = std::move(*pixels);
        image.mime_type = io::image_mime_type(*bytes);  // load_image reads nothing else
        if (keep_encoded_images_) image.encoded = std::move(*bytes);
        image.name = name;
        const int index = int(scene_.images.size());
        scene_.images.push_back(std::move(image));
        image_of_.emplace(key, index);
        return index;
    }

    std::string path_;
    ResourceFolder folder_;
    MemoryBudget budget_;
    bool keep_encoded_images_;
    fs::path obj_dir_;
    Scene scene_;
    std::map<std::string, int> image_of_;
};

}  // namespace

Result<Scene> load_obj(const std::string& path) { return load_obj(path, LoadOptions{}); }

Result<Scene> load_obj(const std::string& path, const LoadOptions& options) {
    try {
        ObjLoader loader(path, options);
        Result<Scene> scene = loader.load();
        if (scene.ok()) tidy_warnings(scene->warnings);
        return scene;
    } catch (const std::bad_alloc&) {
        return {ErrorCode::out_of_memory, path + ": out of memory"};
    } catch (const std::exception& e) {
        return {ErrorCode::bad_format, path + ": " + e.what()};
    } catch (...) {
        return {ErrorCode::bad_format, path + ": unexpected error while loading"};
    }
}

}  // namespace tessera::scene
