// glTF 2.0 in: the file is checked (gltf_checks.h), parsed by tinygltf, and then converted to
// the scene model with every index and byte range checked (gltf_accessors.h, gltf_nodes.h).
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <new>
#include <optional>
#include <span>
#include <sstream>

#include "scene/gltf_accessors.h"
#include "scene/gltf_checks.h"
#include "scene/gltf_nodes.h"
#include "scene/gltf_uris.h"
#include "scene/memory_budget.h"
#include "scene/parallel_for.h"
#include "scene/resource_paths.h"
#include "scene/scene_io.h"
#include "tessera/io/image_io.h"

namespace tessera::scene {
namespace {

using gltf::AttributeFormat;
using gltf::FloatAttribute;

// Encoded image bytes by glTF image index, as tinygltf hands them to the image loader.
using ImageStash = std::vector<std::vector<uint8_t>>;

// The image loader installed in tinygltf: it keeps the file's bytes and decodes nothing, so
// that only images a material uses are decoded (an unused broken image does not fail the
// load) and decoding goes through tessera::io. Images in a bufferView are skipped here:
// tinygltf passes a pointer into the buffer without checking the view's range, so they are
// read later through buffer_view_bytes.
bool stash_image(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                 const unsigned char* bytes, int size, void* user) {
    if (image->bufferView >= 0 || index < 0 || size <= 0) return true;
    try {
        ImageStash& stash = *static_cast<ImageStash*>(user);
        if (stash.size() <= size_t(index)) stash.resize(size_t(index) + 1);
        stash[size_t(index)].assign(bytes, bytes + size);
        return true;
    } catch (const std::bad_alloc&) {
        if (err) *err += "out of memory while reading image " + std::to_string(index) + "\n";
        return false;
    }
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
    return lines;
}

std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& line : lines) out += (out.empty() ? "" : "; ") + line;
    return out;
}

// What a glTF mode draws; nullopt for a mode outside 0-6.
std::optional<Topology> topology_of(int mode) {
    switch (mode) {
        case TINYGLTF_MODE_POINTS:
            return Topology::points;
        case TINYGLTF_MODE_LINE:
        case TINYGLTF_MODE_LINE_LOOP:
        case TINYGLTF_MODE_LINE_STRIP:
            return Topology::lines;
        case TINYGLTF_MODE_TRIANGLES:
        case TINYGLTF_MODE_TRIANGLE_STRIP:
        case TINYGLTF_MODE_TRIANGLE_FAN:
            return Topology::triangles;
        default:
            return std::nullopt;
    }
}

// Lists as OpenGL draws the modes: triangles three indices each, lines two, points one (an
// incomplete last element dropped); degenerate triangles and lines are kept (they are counted).
std::vector<uint32_t> expand_to_lists(int mode, const std::vector<uint32_t>& in) {
    std::vector<uint32_t> out;
    const size_t n = in.size();
    switch (mode) {
        case TINYGLTF_MODE_POINTS:
            return in;
        case TINYGLTF_MODE_LINE:
            out.assign(in.begin(), in.begin() + std::ptrdiff_t(n / 2 * 2));
            return out;
        case TINYGLTF_MODE_LINE_STRIP:
        case TINYGLTF_MODE_LINE_LOOP:
            if (n < 2) return out;
            out.reserve(n * 2);
            for (size_t i = 0; i + 1 < n; ++i) out.insert(out.end(), {in[i], in[i + 1]});
            if (mode == TINYGLTF_MODE_LINE_LOOP) out.insert(out.end(), {in[n - 1], in[0]});
            return out;
        case TINYGLTF_MODE_TRIANGLES:
            out.assign(in.begin(), in.begin() + std::ptrdiff_t(n / 3 * 3));
            return out;
        default:
            break;
    }
    if (n < 3) return out;
    out.reserve((n - 2) * 3);
    for (size_t i = 0; i + 2 < n; ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
            out.insert(out.end(), {in[0], in[i + 1], in[i + 2]});
        } else if (i % 2 == 0) {
            out.insert(out.end(), {in[i], in[i + 1], in[i + 2]});
        } else {
            out.insert(out.end(), {in[i + 1], in[i], in[i + 2]});
        }
    }
    return out;
}

template <class V>
std::vector<V> to_vectors(const FloatAttribute& a) {
    std::vector<V> out(a.count());
    for (size_t i = 0; i < out.size(); ++i)
        for (int c = 0; c < V::size; ++c)
            out[i][c] = c < a.components ? a.values[i * size_t(a.components) + size_t(c)] : 1.0f;
    return out;
}

std::optional<Wrap> wrap_mode(int gl_wrap) {
    switch (gl_wrap) {
        case TINYGLTF_TEXTURE_WRAP_REPEAT:
            return Wrap::repeat;
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
            return Wrap::clamp_to_edge;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
            return Wrap::mirrored_repeat;
        default:
            return std::nullopt;
    }
}

// Builds the Scene from a parsed model. Meshes, materials and images are converted only when
// the drawn scene uses them, each once, in glTF index order (so saving a scene and loading it
// again keeps every index).
class SceneBuilder {
  public:
    SceneBuilder(const std::string& path, const std::string& base_dir, const tinygltf::Model& model,
                 const ImageStash& stash, MemoryBudget& budget, const LoadOptions& options,
                 Scene& scene)
        : path_(path),
          base_dir_(base_dir),
          model_(model),
          stash_(stash),
          budget_(budget),
          threads_(options.threads),
          keep_encoded_images_(options.keep_encoded_images),
          scene_(scene) {}

    Status build() {
        check_buffer_views();
        if (model_.defaultScene >= 0 && model_.scenes.empty())
            warn("\"scene\" is set but there are no scenes; the root nodes are drawn");
        for (const std::string& extension : model_.extensionsUsed)
            if (extension != "KHR_texture_transform")
                warn("the extension " + extension + " is not supported and is ignored");
        // Drawn as they are stored: the bind pose, the base shape.
        if (!model_.skins.empty())
            warn(std::to_string(model_.skins.size()) +
                 " skin(s) ignored: skinned meshes are drawn in their bind pose");
        size_t morphed = 0;
        for (const tinygltf::Mesh& m : model_.meshes)
            for (const tinygltf::Primitive& p : m.primitives) morphed += !p.targets.empty();
        if (morphed)
            warn("morph targets ignored on " + std::to_string(morphed) +
                 " primitive(s): drawn with their base shape");
        Result<std::vector<gltf::VisitedNode>> nodes = gltf::walk_scene(model_);
        if (!nodes.ok()) return with_path(nodes.status());
        std::map<int, int> mesh_of_instance;  // glTF mesh -> Scene mesh
        for (const gltf::VisitedNode& visit : *nodes)
            if (Status s = add_node(visit, mesh_of_instance); !s.ok()) return s;
        if (Status s = convert_meshes(mesh_of_instance); !s.ok()) return s;
        for (Instance& instance : scene_.instances) instance.mesh = mesh_of_instance[instance.mesh];
        if (Status s = convert_materials(); !s.ok()) return s;
        if (Status s = convert_images(); !s.ok()) return s;
        return with_path(validate(scene_));
    }

  private:
    Status error(const std::string& what, ErrorCode code = ErrorCode::bad_format) const {
        return {code, path_ + ": " + what};
    }
    Status with_path(const Status& s) const {
        return s.ok() ? s : Status(s.code(), path_ + ": " + s.message());
    }
    void warn(const std::string& what) { scene_.warnings.push_back(path_ + ": " + what); }

    // Every view, used or not: one past the end of its buffer means a corrupt file.
    // A broken bufferView is an error only when something drawn reads it (every read goes
    // through gltf::buffer_view_bytes and checks its range then); an unused one is a warning.
    void check_buffer_views() {
        for (size_t i = 0; i < model_.bufferViews.size(); ++i) {
            const std::string name = "bufferView " + std::to_string(i);
            Result<std::span<const uint8_t>> bytes = gltf::buffer_view_bytes(model_, int(i), name);
            if (!bytes.ok())
                warn(bytes.status().message() + "; refused if anything drawn reads it");
        }
    }

    // Instances keep the glTF mesh index until the meshes are converted.
    Status add_node(const gltf::VisitedNode& visit, std::map<int, int>& used_meshes) {
        const tinygltf::Node& node = model_.nodes[size_t(visit.node)];
        const std::string where = "node " + std::to_string(visit.node);
        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= model_.meshes.size())
                return error(where + " refers to mesh " + std::to_string(node.mesh) +
                             ", which does not exist (the file has " +
                             std::to_string(model_.meshes.size()) + " meshes)");
            scene_.instances.push_back({node.mesh, visit.world, node.name});
            used_meshes[node.mesh] = -1;
        }
        if (node.camera >= 0) {
            if (size_t(node.camera) >= model_.cameras.size())
                return error(where + " refers to camera " + std::to_string(node.camera) +
                             ", which does not exist (the file has " +
                             std::to_string(model_.cameras.size()) + " cameras)");
            if (!scene_.camera) return add_camera(model_.cameras[size_t(node.camera)], visit.world);
        }
        return Status::success();
    }

    Result<float> to_float(double value, const std::string& what) const {
        if (!std::isfinite(value) || std::fabs(value) > double(std::numeric_limits<float>::max()))
            return error(what + " is not a finite float");
        return float(value);
    }

    Status add_camera(const tinygltf::Camera& camera, const mat4& world) {
        if (camera.type != "perspective") return Status::success();
        Result<float> yfov = to_float(camera.perspective.yfov, "camera yfov");
        Result<float> znear = to_float(camera.perspective.znear, "camera znear");
        Result<float> zfar = to_float(camera.perspective.zfar, "camera zfar");
        for (const Result<float>* r : {&yfov, &znear, &zfar})
            if (!r->ok()) return r->status();
        Camera out;
        out.world = world;
        out.yfov_radians = *yfov;
        out.znear = *znear;
        if (*zfar != 0.0f) out.zfar = *zfar;  // 0: absent in the file
        scene_.camera = out;
        return Status::success();
    }

    Status convert_meshes(std::map<int, int>& mesh_map) {
        for (auto& [gltf_mesh, scene_mesh] : mesh_map) {
            Result<Mesh> mesh = convert_mesh(gltf_mesh);
            if (!mesh.ok()) return mesh.status();
            scene_mesh = int(scene_.meshes.size());
            scene_.meshes.push_back(std::move(*mesh));
        }
        return Status::success();
    }

    Result<Mesh> convert_mesh(int index) {
        const tinygltf::Mesh& gltf_mesh = model_.meshes[size_t(index)];
        Mesh mesh;
        mesh.name = gltf_mesh.name;
        for (size_t j = 0; j < gltf_mesh.primitives.size(); ++j) {
            const std::string where =
                "mesh " + std::to_string(index) + " primitive " + std::to_string(j);
            std::optional<Primitive> primitive;
            if (Status s = convert_primitive(gltf_mesh.primitives[j], where, primitive); !s.ok())
                return with_path(s);
            if (primitive) mesh.primitives.push_back(std::move(*primitive));
        }
        return mesh;
    }

    // An optional attribute: nullopt when absent, else read and checked against the count.
    Status read_attribute(const tinygltf::Primitive& p, const char* name,
                          const AttributeFormat& format, const std::string& where,
                          size_t vertex_count, std::optional<FloatAttribute>& out) {
        const auto it = p.attributes.find(name);
        if (it == p.attributes.end()) return Status::success();
        Result<FloatAttribute> a = gltf::read_float_accessor(model_, it->second, format,
                                                             std::string(name) + " of " + where);
        if (!a.ok()) return a.status();
        if (a->count() != vertex_count)
            return {ErrorCode::bad_format,
                    "accessor " + std::to_string(it->second) + " (" + name + " of " + where +
                        ") has " + std::to_string(a->count()) + " elements, but POSITION has " +
                        std::to_string(vertex_count)};
        out = std::move(*a);
        return Status::success();
    }

    Result<std::vector<uint32_t>> read_indices(const tinygltf::Primitive& p,
                                               const std::string& where, size_t vertex_count) {
        if (p.indices < 0) {
            std::vector<uint32_t> all(vertex_count);
            for (size_t i = 0; i < vertex_count; ++i) all[i] = uint32_t(i);
            return all;
        }
        Result<std::vector<uint32_t>> indices =
            gltf::read_index_accessor(model_, p.indices, "indices of " + where);
        if (!indices.ok()) return indices.status();
        for (size_t k = 0; k < indices->size(); ++k)
            if ((*indices)[k] >= vertex_count)
                return Status(ErrorCode::bad_format,
                              "accessor " + std::to_string(p.indices) + " (indices of " + where +
                                  ") holds index " + std::to_string((*indices)[k]) +
                                  " at position " + std::to_string(k) + ", but POSITION has " +
                                  std::to_string(vertex_count) + " vertices");
        return indices;
    }

    // Leaves `out` empty for a primitive that is not drawn (other modes, no POSITION).
    Status convert_primitive(const tinygltf::Primitive& p, const std::string& where,
                             std::optional<Primitive>& out) {
        const std::optional<Topology> topology = topology_of(p.mode);
        if (!topology) {
            warn(where + ": mode " + std::to_string(p.mode) + " is not a glTF mode; skipped");
            return Status::success();
        }
        const auto position = p.attributes.find("POSITION");
        if (position == p.attributes.end()) {
            warn(where + ": no POSITION attribute; skipped");
            return Status::success();
        }
        if (p.material >= 0 && size_t(p.material) >= model_.materials.size())
            return {ErrorCode::bad_format,
                    where + " refers to material " + std::to_string(p.material) +
                        ", which does not exist (the file has " +
                        std::to_string(model_.materials.size()) + " materials)"};
        Result<FloatAttribute> positions = gltf::read_float_accessor(
            model_, position->second, {3, 3, false}, "POSITION of " + where);
        if (!positions.ok()) return positions.status();
        const size_t n = positions->count();
        std::optional<FloatAttribute> normals, uvs, colors;
        if (Status s = read_attribute(p, "NORMAL", {3, 3, false}, where, n, normals); !s.ok())
            return s;
        if (Status s = read_attribute(p, "TEXCOORD_0", {2, 2, true}, where, n, uvs); !s.ok())
            return s;
        if (Status s = read_attribute(p, "COLOR_0", {3, 4, true}, where, n, colors); !s.ok())
            return s;
        Result<std::vector<uint32_t>> indices = read_indices(p, where, n);
        if (!indices.ok()) return indices.status();
        if ((p.mode == TINYGLTF_MODE_TRIANGLES && indices->size() % 3 != 0) ||
            (p.mode == TINYGLTF_MODE_LINE && indices->size() % 2 != 0)) {
            const size_t per = p.mode == TINYGLTF_MODE_LINE ? 2 : 3;
            warn(where + ": " + std::to_string(indices->size()) +
                 " vertices is not a multiple of " + std::to_string(per) + "; the last " +
                 std::to_string(indices->size() % per) +
                 (indices->size() % per == 1 ? " is" : " are") + " ignored");
        }

        Primitive& prim = out.emplace();
        prim.positions = to_vectors<vec3>(*positions);
        if (normals) prim.normals = to_vectors<vec3>(*normals);
        if (uvs) prim.uvs = to_vectors<vec2>(*uvs);
        if (colors) prim.colors = to_vectors<vec4>(*colors);  // VEC3 gets alpha 1
        prim.topology = *topology;
        prim.indices = expand_to_lists(p.mode, *indices);
        prim.material = p.material;  // the glTF index until convert_materials
        return Status::success();
    }

    Status convert_materials() {
        std::map<int, int> material_map;  // glTF material -> Scene material
        for (const Mesh& mesh : scene_.meshes)
            for (const Primitive& p : mesh.primitives)
                if (p.material >= 0) material_map[p.material] = -1;
        for (auto& [gltf_material, scene_material] : material_map) {
            Result<Material> material = convert_material(gltf_material);
            if (!material.ok()) return material.status();
            scene_material = int(scene_.materials.size());
            scene_.materials.push_back(std::move(*material));
        }
        for (Mesh& mesh : scene_.meshes)
            for (Primitive& p : mesh.primitives)
                if (p.material >= 0) p.material = material_map[p.material];
        return Status::success();
    }

    // base_color_image holds the glTF image index until convert_images.
    Result<Material> convert_material(int index) {
        const tinygltf::Material& m = model_.materials[size_t(index)];
        const std::string where = "material " + std::to_string(index);
        Material out;
        out.name = m.name;
        out.double_sided = m.doubleSided;
        const std::vector<double>& factor = m.pbrMetallicRoughness.baseColorFactor;
        if (factor.size() != 4) return error(where + ": baseColorFactor must have 4 numbers");
        for (int c = 0; c < 4; ++c) {
            Result<float> f = to_float(factor[size_t(c)], where + " baseColorFactor");
            if (!f.ok()) return f.status();
            out.base_color_factor[c] = *f;
        }
        if (Status s = convert_alpha_mode(m, where, out); !s.ok()) return s;
        const tinygltf::TextureInfo& info = m.pbrMetallicRoughness.baseColorTexture;
        if (info.index < 0) return out;
        if (Status s = convert_texture_transform(info, where, out); !s.ok()) return s;
        if (size_t(info.index) >= model_.textures.size())
            return error(where + ": baseColorTexture refers to texture " +
                         std::to_string(info.index) + ", which does not exist (the file has " +
                         std::to_string(model_.textures.size()) + " textures)");
        if (info.texCoord != 0)
            warn(where + ": baseColorTexture uses TEXCOORD_" + std::to_string(info.texCoord) +
                 "; TEXCOORD_0 is used instead");
        const tinygltf::Texture& texture = model_.textures[size_t(info.index)];
        const std::string texture_name = "texture " + std::to_string(info.index);
        if (texture.source < 0) {
            warn(texture_name + " has no source image; " + where + " is drawn without it");
            return out;
        }
        if (size_t(texture.source) >= model_.images.size())
            return error(texture_name + " refers to image " + std::to_string(texture.source) +
                         ", which does not exist (the file has " +
                         std::to_string(model_.images.size()) + " images)");
        out.base_color_image = texture.source;
        if (texture.sampler >= 0) {
            if (size_t(texture.sampler) >= model_.samplers.size())
                return error(texture_name + " refers to sampler " +
                             std::to_string(texture.sampler) + ", which does not exist");
            const tinygltf::Sampler& sampler = model_.samplers[size_t(texture.sampler)];
            const std::optional<Wrap> u = wrap_mode(sampler.wrapS), v = wrap_mode(sampler.wrapT);
            if (!u || !v)
                return error("sampler " + std::to_string(texture.sampler) + ": wrap mode " +
                             std::to_string(u ? sampler.wrapT : sampler.wrapS) +
                             " is not REPEAT, CLAMP_TO_EDGE or MIRRORED_REPEAT");
            out.wrap_u = *u;
            out.wrap_v = *v;
        }
        return out;
    }

    Status convert_alpha_mode(const tinygltf::Material& m, const std::string& where,
                              Material& out) {
        if (m.alphaMode == "MASK") {
            out.alpha_mode = AlphaMode::mask;
        } else if (m.alphaMode == "BLEND") {
            out.alpha_mode = AlphaMode::blend;
        } else if (m.alphaMode != "OPAQUE") {
            warn(where + ": alphaMode '" + m.alphaMode +
                 "' is not OPAQUE, MASK or BLEND; drawn as OPAQUE");
        }
        Result<float> cutoff = to_float(m.alphaCutoff, where + " alphaCutoff");
        if (!cutoff.ok()) return cutoff.status();
        out.alpha_cutoff = *cutoff;
        return Status::success();
    }

    // KHR_texture_transform on the base colour texture: offset, rotation and scale, each
    // optional; its texCoord override is not followed (TEXCOORD_0 is the only set drawn).
    Status convert_texture_transform(const tinygltf::TextureInfo& info, const std::string& where,
                                     Material& out) {
        const auto found = info.extensions.find("KHR_texture_transform");
        if (found == info.extensions.end()) return Status::success();
        const tinygltf::Value& ext = found->second;
        const std::string name = where + " KHR_texture_transform";
        if (!ext.IsObject()) return error(name + " must be an object");
        TextureTransform t;
        const auto number = [&](const tinygltf::Value& v, const std::string& what,
                                float& to) -> Status {
            if (!v.IsNumber()) return error(name + ": " + what + " must be a number");
            Result<float> f = to_float(v.GetNumberAsDouble(), name + " " + what);
            if (!f.ok()) return f.status();
            to = *f;
            return Status::success();
        };
        const auto pair = [&](const char* key, vec2& to) -> Status {
            if (!ext.Has(key)) return Status::success();
            const tinygltf::Value& v = ext.Get(key);
            if (!v.IsArray() || v.ArrayLen() != 2)
                return error(name + ": " + key + " must be an array of 2 numbers");
            if (Status s = number(v.Get(0), key, to.x); !s.ok()) return s;
            return number(v.Get(1), key, to.y);
        };
        if (Status s = pair("offset", t.offset); !s.ok()) return s;
        if (Status s = pair("scale", t.scale); !s.ok()) return s;
        if (ext.Has("rotation"))
            if (Status s = number(ext.Get("rotation"), "rotation", t.rotation); !s.ok()) return s;
        if (ext.Has("texCoord") &&
            !(ext.Get("texCoord").IsNumber() && ext.Get("texCoord").GetNumberAsDouble() == 0.0))
            warn(name + ": texCoord other than 0 is ignored; TEXCOORD_0 is used");
        out.uv_transform = t;
        return Status::success();
    }

    Status convert_images() {
        std::map<int, int> image_map;  // glTF image -> Scene image
        for (const Material& m : scene_.materials)
            if (m.base_color_image >= 0) image_map[m.base_color_image] = -1;
        // Every image's size from its header first: nothing is decoded when they will not fit.
        for (const auto& [gltf_image, unused] : image_map) {
            const std::string label = image_label(gltf_image);
            Result<std::span<const uint8_t>> bytes = encoded_image(gltf_image, label);
            if (!bytes.ok()) return bytes.status();
            Result<io::ImageSize> size = io::read_image_size(bytes->data(), bytes->size(), label);
            if (!size.ok()) return with_path(size.status());
            const std::string what = path_ + ": " + label + ", " + std::to_string(size->width) +
                                     "x" + std::to_string(size->height) + ",";
            if (Status s = budget_.charge(
                    loaded_image_bytes(size->width, size->height, bytes->size()), what);
                !s.ok())
                return s;
        }
        // Decoded on several threads, one image each at a time (the budget above already holds
        // all of them), then added in glTF index order, so the scene and the first error
        // reported do not depend on the thread count.
        std::vector<int> order;
        for (const auto& [gltf_image, unused] : image_map) order.push_back(gltf_image);
        std::vector<std::optional<Result<SceneImage>>> decoded(order.size());
        parallel_for(order.size(), threads_, [&](size_t i) {
            try {
                decoded[i] = convert_image(order[i]);
            } catch (const std::bad_alloc&) {
                decoded[i].reset();  // reported below
            }
        });
        for (size_t i = 0; i < order.size(); ++i) {
            if (!decoded[i])
                return error("out of memory decoding " + image_label(order[i]),
                             ErrorCode::out_of_memory);
            Result<SceneImage>& image = *decoded[i];
            if (!image.ok()) return image.status();
            image_map[order[i]] = int(scene_.images.size());
            scene_.images.push_back(std::move(*image));
        }
        for (Material& m : scene_.materials)
            if (m.base_color_image >= 0) m.base_color_image = image_map[m.base_color_image];
        return Status::success();
    }

    Result<std::span<const uint8_t>> encoded_image(int index, const std::string& label) const {
        const tinygltf::Image& image = model_.images[size_t(index)];
        if (image.bufferView >= 0) {
            Result<std::span<const uint8_t>> bytes =
                gltf::buffer_view_bytes(model_, image.bufferView, label);
            return bytes.ok() ? bytes : Result<std::span<const uint8_t>>(with_path(bytes.status()));
        }
        if (size_t(index) < stash_.size() && !stash_[size_t(index)].empty())
            return std::span<const uint8_t>(stash_[size_t(index)]);
        // tinygltf only warns about an image file it cannot read or that is empty; that
        // matters once the image is used.
        const std::filesystem::path file = std::filesystem::path(base_dir_) / image.uri;
        std::error_code ec;
        if (std::filesystem::is_regular_file(file, ec) && std::filesystem::file_size(file, ec) == 0)
            return error(label + ": the image file '" + file.string() + "' is empty");
        return error(label + ": cannot read the image file '" + file.string() + "'",
                     ErrorCode::io_error);
    }

    std::string image_label(int index) const {
        const tinygltf::Image& image = model_.images[size_t(index)];
        const std::string name = image.name.empty() ? image.uri : image.name;
        return "image " + std::to_string(index) + (name.empty() ? "" : " (" + name + ")");
    }

    Result<SceneImage> convert_image(int index) {
        const tinygltf::Image& image = model_.images[size_t(index)];
        const std::string name = image.name.empty() ? image.uri : image.name;
        const std::string label = image_label(index);
        Result<std::span<const uint8_t>> bytes = encoded_image(index, label);
        if (!bytes.ok()) return bytes.status();
        const char* mime = io::image_mime_type(*bytes);
        if (!mime) return error(label + " is not a PNG or JPEG image");
        Result<ColorImage> pixels = io::load_image_from_memory(bytes->data(), bytes->size(), label);
        if (!pixels.ok()) return with_path(pixels.status());
        SceneImage out;
        out.pixels = std::move(*pixels);
        if (keep_encoded_images_) out.encoded.assign(bytes->begin(), bytes->end());
        out.mime_type = mime;
        out.name = name;
        return out;
    }

    const std::string& path_;
    const std::string& base_dir_;
    const tinygltf::Model& model_;
    const ImageStash& stash_;
    MemoryBudget& budget_;
    int threads_;
    bool keep_encoded_images_;
    Scene& scene_;
};

bool has_extension(const std::string& path, const char* ext) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return e == ext;
}

// A byte order mark, or (JSON starting with an ASCII character) a zero byte beside the first.
bool looks_like_utf16(std::string_view text) {
    if (text.size() < 2) return false;
    const uint8_t a = uint8_t(text[0]), b = uint8_t(text[1]);
    return (a == 0xFF && b == 0xFE) || (a == 0xFE && b == 0xFF) || ((a == 0) != (b == 0));
}

// The JSON checks run on their own parse, freed before tinygltf parses the text again.
// Messages do not name the file.
Status check_json(std::string_view json, const ResourceFolder& folder) {
    if (looks_like_utf16(json))
        return {ErrorCode::bad_format, "UTF-16 text is not supported (glTF JSON must be UTF-8)"};
    Result<gltf::JsonValue> root = gltf::parse_json(json, gltf::kMaxJsonDepth);
    if (!root.ok()) return root.status();
    if (Status s = gltf::check_gltf_json(*root); !s.ok()) return s;
    return gltf::check_resource_uris(*root, folder);
}

Status parse_with_tinygltf(const std::string& path, const ResourceFolder& folder,
                           const std::vector<uint8_t>& file, bool binary, tinygltf::Model& model,
                           ImageStash& stash, MemoryBudget& budget, Scene& scene) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(stash_image, &stash);
    gltf::FileAccess access{folder, {}, &budget, {}};
    loader.SetFsCallbacks(gltf::folder_file_callbacks(access));
    const std::string base_dir = folder.path().string();
    std::string err, warn;
    const unsigned size = unsigned(file.size());  // read_file stops at 2 GiB
    const bool ok =
        binary
            ? loader.LoadBinaryFromMemory(&model, &err, &warn, file.data(), size, base_dir)
            : loader.LoadASCIIFromString(
                  &model, &err, &warn, reinterpret_cast<const char*>(file.data()), size, base_dir);
    for (const std::string& line : lines_of(warn)) scene.warnings.push_back(path + ": " + line);
    scene.source_files.insert(scene.source_files.end(), access.files_read.begin(),
                              access.files_read.end());
    if (ok) {
        for (const std::string& line : lines_of(err)) scene.warnings.push_back(path + ": " + line);
        return Status::success();
    }
    if (!access.refused.ok())
        return {access.refused.code(), path + ": " + access.refused.message()};
    const bool missing_file = err.find("File not found") != std::string::npos ||
                              err.find("File read error") != std::string::npos;
    // Some failures (an empty image file) come with a warning only.
    const std::string message = joined(lines_of(err.empty() ? warn : err));
    return {missing_file ? ErrorCode::io_error : ErrorCode::bad_format,
            path + ": " + (message.empty() ? "tinygltf could not load the file" : message)};
}

Result<Scene> load_gltf_file(const std::string& path, const LoadOptions& options) {
    Result<std::vector<uint8_t>> file = io::read_file(path);
    if (!file.ok()) return Status(file.status().code(), path + ": " + file.status().message());
    // The content decides, not the extension: a .gltf may hold a GLB and a .glb JSON.
    const bool binary = gltf::has_glb_magic(*file);
    std::string_view json(reinterpret_cast<const char*>(file->data()), file->size());
    if (binary) {
        Result<gltf::GlbChunks> chunks = gltf::split_glb(*file);
        if (!chunks.ok())
            return Status(chunks.status().code(), path + ": " + chunks.status().message());
        json = chunks->json;
    }
    const ResourceFolder folder(path, options.allow_outside_paths);
    if (Status s = check_json(json, folder); !s.ok()) {
        const bool looks_binary = !binary && has_extension(path, ".glb");
        return Status(s.code(), path + ": " +
                                    (looks_binary ? "neither binary glTF (no \"glTF\" magic) nor "
                                                    "glTF JSON: "
                                                  : "") +
                                    s.message());
    }

    const std::string base_dir = folder.path().string();
    Scene scene;
    scene.source_files.push_back(path);
    tinygltf::Model model;
    ImageStash stash;
    MemoryBudget budget(options.memory_budget_bytes);
    if (Status s = parse_with_tinygltf(path, folder, *file, binary, model, stash, budget, scene);
        !s.ok())
        return s;
    file->clear();
    file->shrink_to_fit();
    if (Status s = SceneBuilder(path, base_dir, model, stash, budget, options, scene).build();
        !s.ok())
        return s;
    return scene;
}

}  // namespace

Result<Scene> load_gltf(const std::string& path) { return load_gltf(path, LoadOptions{}); }

Result<Scene> load_gltf(const std::string& path, const LoadOptions& options) {
    // tinygltf and the standard library report some failures by throwing (std::vector::at on
    // an empty data URI, allocation failures); none may leave this function.
    try {
        Result<Scene> scene = load_gltf_file(path, options);
        if (scene.ok()) tidy_warnings(scene->warnings);
        return scene;
    } catch (const std::bad_alloc&) {
        return Status(ErrorCode::out_of_memory, path + ": out of memory");
    } catch (const std::exception& e) {
        return Status(ErrorCode::bad_format, path + ": " + e.what());
    } catch (...) {
        return Status(ErrorCode::bad_format, path + ": unexpected error");
    }
}

}  // namespace tessera::scene
