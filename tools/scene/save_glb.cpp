// Binary glTF out, built here rather than through tinygltf's writer, which cannot write a camera
// without a far plane and throws on a name that is not UTF-8 (docs/reliability.md,
// tests/scene/library_defects_test.cpp). Images keep their encoded bytes, and every float is
// written as the shortest decimal that reads back bit for bit.
#include <algorithm>
#include <charconv>
#include <cstring>
#include <limits>
#include <new>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scene/gltf_checks.h"
#include "scene/json_text.h"
#include "scene/scene_io.h"
#include "tessera/io/image_io.h"

namespace tessera::scene {
namespace {

constexpr int kComponentFloat = 5126;
constexpr int kComponentUnsignedInt = 5125;
constexpr int kTargetArrayBuffer = 34962;
constexpr int kTargetElementArrayBuffer = 34963;

// A JSON text written front to back; commas are placed by tracking each open container.
class JsonWriter {
  public:
    void begin_object() { open('{'); }
    void end_object() { close('}'); }
    void begin_array() { open('['); }
    void end_array() { close(']'); }

    JsonWriter& key(std::string_view name) {
        separate();
        append_json_string(out_, name);
        out_ += ':';
        after_key_ = true;
        return *this;
    }
    void value(std::string_view s) {
        separate();
        append_json_string(out_, s);
    }
    void value(const char* s) { value(std::string_view(s)); }
    void value(bool b) {
        separate();
        out_ += b ? "true" : "false";
    }
    void value(size_t n) {
        separate();
        out_ += std::to_string(n);
    }
    void value(int n) {
        separate();
        out_ += std::to_string(n);
    }
    // The shortest decimal of the float widened to double reads back as exactly that double,
    // and so narrows to exactly the float. A fraction or exponent is always written, so that
    // -0 stays a float (JSON "-0" would read as the integer 0).
    void value(float f) {
        separate();
        char buffer[64];
        const auto result = std::to_chars(buffer, buffer + sizeof buffer, double(f));
        const std::string_view text(buffer, size_t(result.ptr - buffer));
        out_ += text;
        if (text.find_first_of(".eE") == std::string_view::npos) out_ += ".0";
    }
    template <class T>
    void array(std::span<const T> values) {
        begin_array();
        for (const T& v : values) value(v);
        end_array();
    }

    const std::string& text() const { return out_; }

  private:
    void separate() {
        if (after_key_) {
            after_key_ = false;
            return;
        }
        if (!has_items_.empty()) {
            if (has_items_.back()) out_ += ',';
            has_items_.back() = true;
        }
    }
    void open(char bracket) {
        separate();
        out_ += bracket;
        has_items_.push_back(false);
    }
    void close(char bracket) {
        out_ += bracket;
        has_items_.pop_back();
    }

    std::string out_;
    std::vector<bool> has_items_;
    bool after_key_ = false;
};

void write_floats(JsonWriter& json, const float* values, size_t count) {
    json.array(std::span<const float>(values, count));
}

bool is_identity(const mat4& m) {
    // Bit for bit: an entry of -0 must be written, since identity has +0 there.
    const mat4 identity = mat4::identity();
    return std::memcmp(&m, &identity, sizeof m) == 0;
}

int wrap_code(Wrap wrap) {
    switch (wrap) {
        case Wrap::repeat:
            return 10497;
        case Wrap::clamp_to_edge:
            return 33071;
        case Wrap::mirrored_repeat:
            return 33648;
    }
    return 10497;
}

// The binary chunk and the bufferView and accessor objects that describe it.
class GlbBuilder {
  public:
    // A bufferView of `bytes` (4-byte aligned, as accessors of floats and u32 need); its index.
    size_t add_view(std::span<const uint8_t> bytes, int target) {
        bin_.resize((bin_.size() + 3) / 4 * 4, 0);
        views_.push_back({bin_.size(), bytes.size(), target});
        bin_.insert(bin_.end(), bytes.begin(), bytes.end());
        return views_.size() - 1;
    }

    template <class V>
    size_t add_float_accessor(const std::vector<V>& values, const char* type, bool bounds) {
        const auto bytes = std::as_bytes(std::span<const V>(values));
        const size_t view = add_view({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()},
                                     kTargetArrayBuffer);
        Accessor a{view, values.size(), kComponentFloat, type, {}, {}};
        if (bounds) {  // POSITION must have min and max
            a.min.assign(V::size, std::numeric_limits<float>::infinity());
            a.max.assign(V::size, -std::numeric_limits<float>::infinity());
            for (const V& v : values)
                for (int c = 0; c < V::size; ++c) {
                    a.min[size_t(c)] = std::min(a.min[size_t(c)], v[c]);
                    a.max[size_t(c)] = std::max(a.max[size_t(c)], v[c]);
                }
        }
        accessors_.push_back(std::move(a));
        return accessors_.size() - 1;
    }

    size_t add_index_accessor(const std::vector<uint32_t>& indices) {
        const auto bytes = std::as_bytes(std::span<const uint32_t>(indices));
        const size_t view = add_view({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()},
                                     kTargetElementArrayBuffer);
        accessors_.push_back({view, indices.size(), kComponentUnsignedInt, "SCALAR", {}, {}});
        return accessors_.size() - 1;
    }

    void write_json(JsonWriter& json) const {
        if (bin_.empty()) return;
        json.key("accessors").begin_array();
        for (const Accessor& a : accessors_) {
            json.begin_object();
            json.key("bufferView").value(a.view);
            json.key("componentType").value(a.component_type);
            json.key("count").value(a.count);
            json.key("type").value(a.type);
            if (!a.min.empty()) {
                json.key("min").array(std::span<const float>(a.min));
                json.key("max").array(std::span<const float>(a.max));
            }
            json.end_object();
        }
        json.end_array();
        json.key("bufferViews").begin_array();
        for (const View& v : views_) {
            json.begin_object();
            json.key("buffer").value(0);
            json.key("byteOffset").value(v.offset);
            json.key("byteLength").value(v.length);
            if (v.target) json.key("target").value(v.target);
            json.end_object();
        }
        json.end_array();
        json.key("buffers").begin_array();
        json.begin_object();
        json.key("byteLength").value(bin_.size());
        json.end_object();
        json.end_array();
    }

    const std::vector<uint8_t>& bin() const { return bin_; }

  private:
    struct View {
        size_t offset, length;
        int target;
    };
    struct Accessor {
        size_t view, count;
        int component_type;
        const char* type;
        std::vector<float> min, max;
    };
    std::vector<uint8_t> bin_;
    std::vector<View> views_;
    std::vector<Accessor> accessors_;
};

class GlbWriter {
  public:
    GlbWriter(const Scene& scene, const std::string& path) : scene_(scene), path_(path) {}

    Result<std::vector<uint8_t>> write() {
        json_.begin_object();
        json_.key("asset").begin_object();
        json_.key("version").value("2.0");
        json_.key("generator").value("tessera");
        json_.end_object();
        bool transforms = false;
        for (const Material& m : scene_.materials)
            transforms = transforms || (m.base_color_image >= 0 && m.uv_transform);
        if (transforms) {
            json_.key("extensionsUsed").begin_array();
            json_.value("KHR_texture_transform");
            json_.end_array();
        }
        if (Status s = write_images_and_materials(); !s.ok()) return s;
        write_meshes();
        write_nodes();
        builder_.write_json(json_);
        json_.end_object();
        return assemble(json_.text(), builder_.bin());
    }

  private:
    Status error(ErrorCode code, const std::string& what) const {
        return {code, path_ + ": " + what};
    }

    // Only images that a material uses are written: an unused one may have no pixels.
    Status write_images_and_materials() {
        struct WrittenImage {
            const SceneImage* image;
            size_t view;
            const char* mime;
        };
        std::vector<int> image_index(scene_.images.size(), -1);
        std::vector<WrittenImage> written;
        for (const Material& m : scene_.materials) {
            const int i = m.base_color_image;
            if (i < 0 || image_index[size_t(i)] >= 0) continue;
            const SceneImage& image = scene_.images[size_t(i)];
            size_t view = 0;
            Result<const char*> mime = add_image(image, view);
            if (!mime.ok()) return mime.status();
            image_index[size_t(i)] = int(written.size());
            written.push_back({&image, view, *mime});
        }
        if (!written.empty()) {
            json_.key("images").begin_array();
            for (const WrittenImage& w : written) {
                json_.begin_object();
                if (!w.image->name.empty()) json_.key("name").value(w.image->name);
                json_.key("bufferView").value(w.view);
                json_.key("mimeType").value(w.mime);
                json_.end_object();
            }
            json_.end_array();
        }
        write_textures(image_index);
        write_materials();
        return Status::success();
    }

    Result<const char*> add_image(const SceneImage& image, size_t& view) {
        if (const char* mime = io::image_mime_type(image.encoded)) {
            view = builder_.add_view(image.encoded, 0);
            return mime;
        }
        // No PNG or JPEG file kept (a generated texture): encode the pixels.
        Result<std::vector<uint8_t>> png = io::encode_png(image.pixels);
        if (!png.ok())
            return error(png.status().code(),
                         "image '" + image.name + "': " + png.status().message());
        view = builder_.add_view(*png, 0);
        return "image/png";
    }

    // One texture and one sampler for each material with an image, in material order.
    void write_textures(const std::vector<int>& image_index) {
        bool any = false;
        for (const Material& m : scene_.materials) any = any || m.base_color_image >= 0;
        if (!any) return;
        json_.key("samplers").begin_array();
        for (const Material& m : scene_.materials) {
            if (m.base_color_image < 0) continue;
            json_.begin_object();
            json_.key("wrapS").value(wrap_code(m.wrap_u));
            json_.key("wrapT").value(wrap_code(m.wrap_v));
            json_.end_object();
        }
        json_.end_array();
        json_.key("textures").begin_array();
        int texture = 0;
        for (const Material& m : scene_.materials) {
            if (m.base_color_image < 0) continue;
            json_.begin_object();
            json_.key("sampler").value(texture++);
            json_.key("source").value(image_index[size_t(m.base_color_image)]);
            json_.end_object();
        }
        json_.end_array();
    }

    void write_materials() {
        if (scene_.materials.empty()) return;
        json_.key("materials").begin_array();
        int texture = 0;
        for (const Material& m : scene_.materials) {
            json_.begin_object();
            if (!m.name.empty()) json_.key("name").value(m.name);
            json_.key("pbrMetallicRoughness").begin_object();
            json_.key("baseColorFactor");
            write_floats(json_, &m.base_color_factor.x, 4);
            if (m.base_color_image >= 0) {
                json_.key("baseColorTexture").begin_object();
                json_.key("index").value(texture++);
                if (const std::optional<TextureTransform>& t = m.uv_transform) {
                    json_.key("extensions").begin_object();
                    json_.key("KHR_texture_transform").begin_object();
                    json_.key("offset");
                    write_floats(json_, &t->offset.x, 2);
                    json_.key("rotation").value(t->rotation);
                    json_.key("scale");
                    write_floats(json_, &t->scale.x, 2);
                    json_.end_object();
                    json_.end_object();
                }
                json_.end_object();
            }
            // Non-metallic and fully rough, so that PBR viewers show the base colour.
            json_.key("metallicFactor").value(0.0f);
            json_.key("roughnessFactor").value(1.0f);
            json_.end_object();
            if (m.double_sided) json_.key("doubleSided").value(true);
            if (m.alpha_mode == AlphaMode::mask) json_.key("alphaMode").value("MASK");
            if (m.alpha_mode == AlphaMode::blend) json_.key("alphaMode").value("BLEND");
            if (m.alpha_cutoff != 0.5f) json_.key("alphaCutoff").value(m.alpha_cutoff);
            json_.end_object();
        }
        json_.end_array();
    }

    static bool drawable(const Primitive& p) { return !p.positions.empty() && !p.indices.empty(); }

    // glTF meshes need at least one primitive, so meshes with nothing to draw are left out
    // (with the instances that use them); mesh_index_ maps Scene meshes to written ones.
    void write_meshes() {
        mesh_index_.assign(scene_.meshes.size(), -1);
        int written = 0;
        for (size_t i = 0; i < scene_.meshes.size(); ++i) {
            for (const Primitive& p : scene_.meshes[i].primitives)
                if (drawable(p)) mesh_index_[i] = written;
            if (mesh_index_[i] >= 0) ++written;
        }
        if (written == 0) return;
        json_.key("meshes").begin_array();
        for (size_t i = 0; i < scene_.meshes.size(); ++i) {
            if (mesh_index_[i] < 0) continue;
            const Mesh& mesh = scene_.meshes[i];
            json_.begin_object();
            if (!mesh.name.empty()) json_.key("name").value(mesh.name);
            json_.key("primitives").begin_array();
            for (const Primitive& p : mesh.primitives)
                if (drawable(p)) write_primitive(p);
            json_.end_array();
            json_.end_object();
        }
        json_.end_array();
    }

    void write_primitive(const Primitive& p) {
        json_.begin_object();
        json_.key("attributes").begin_object();
        json_.key("POSITION").value(builder_.add_float_accessor(p.positions, "VEC3", true));
        if (!p.normals.empty())
            json_.key("NORMAL").value(builder_.add_float_accessor(p.normals, "VEC3", false));
        if (!p.uvs.empty())
            json_.key("TEXCOORD_0").value(builder_.add_float_accessor(p.uvs, "VEC2", false));
        if (!p.colors.empty())
            json_.key("COLOR_0").value(builder_.add_float_accessor(p.colors, "VEC4", false));
        json_.end_object();
        json_.key("indices").value(builder_.add_index_accessor(p.indices));
        json_.key("mode").value(p.topology == Topology::points  ? 0
                                : p.topology == Topology::lines ? 1
                                                                : 4);
        if (p.material >= 0) json_.key("material").value(p.material);
        json_.end_object();
    }

    void write_matrix(const mat4& m) {
        if (is_identity(m)) return;
        json_.key("matrix");
        write_floats(json_, &m.col[0].x, 16);  // column-major, as glTF
    }

    // One root node per instance, then one for the camera.
    void write_nodes() {
        size_t count = 0;
        if (!scene_.instances.empty() || scene_.camera) json_.key("nodes").begin_array();
        for (const Instance& instance : scene_.instances) {
            if (mesh_index_[size_t(instance.mesh)] < 0) continue;
            json_.begin_object();
            if (!instance.name.empty()) json_.key("name").value(instance.name);
            json_.key("mesh").value(mesh_index_[size_t(instance.mesh)]);
            write_matrix(instance.world);
            json_.end_object();
            ++count;
        }
        if (scene_.camera) {
            json_.begin_object();
            json_.key("name").value("camera");
            json_.key("camera").value(0);
            write_matrix(scene_.camera->world);
            json_.end_object();
            ++count;
        }
        if (!scene_.instances.empty() || scene_.camera) json_.end_array();
        json_.key("scene").value(0);
        json_.key("scenes").begin_array();
        json_.begin_object();
        if (count > 0) {  // glTF arrays may not be empty
            json_.key("nodes").begin_array();
            for (size_t i = 0; i < count; ++i) json_.value(i);
            json_.end_array();
        }
        json_.end_object();
        json_.end_array();
        if (scene_.camera) write_camera(*scene_.camera);
    }

    void write_camera(const Camera& camera) {
        json_.key("cameras").begin_array();
        json_.begin_object();
        json_.key("type").value("perspective");
        json_.key("perspective").begin_object();
        json_.key("yfov").value(camera.yfov_radians);
        json_.key("znear").value(camera.znear);
        if (camera.zfar) json_.key("zfar").value(*camera.zfar);
        json_.end_object();
        json_.end_object();
        json_.end_array();
    }

    static void append_u32(std::vector<uint8_t>& out, uint32_t v) {
        for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
    }

    // GLB: 12-byte header, the JSON chunk padded with spaces, the BIN chunk padded with zeros.
    Result<std::vector<uint8_t>> assemble(const std::string& json,
                                          const std::vector<uint8_t>& bin) {
        const size_t json_length = (json.size() + 3) / 4 * 4;
        const size_t bin_length = (bin.size() + 3) / 4 * 4;
        const size_t total = 12 + 8 + json_length + (bin.empty() ? 0 : 8 + bin_length);
        if (total > std::numeric_limits<uint32_t>::max())
            return error(ErrorCode::invalid_argument,
                         "the scene needs " + std::to_string(total) +
                             " bytes, more than a GLB file can hold (4 GiB)");
        std::vector<uint8_t> out;
        out.reserve(total);
        append_u32(out, 0x46546C67);  // "glTF"
        append_u32(out, 2);
        append_u32(out, uint32_t(total));
        append_u32(out, uint32_t(json_length));
        append_u32(out, 0x4E4F534A);  // "JSON"
        out.insert(out.end(), json.begin(), json.end());
        out.resize(out.size() + json_length - json.size(), ' ');
        if (!bin.empty()) {
            append_u32(out, uint32_t(bin_length));
            append_u32(out, 0x004E4942);  // "BIN\0"
            out.insert(out.end(), bin.begin(), bin.end());
            out.resize(out.size() + bin_length - bin.size(), 0);
        }
        return out;
    }

    const Scene& scene_;
    const std::string& path_;
    JsonWriter json_;
    GlbBuilder builder_;
    std::vector<int> mesh_index_;
};

}  // namespace

Result<std::vector<uint8_t>> encode_glb(const Scene& scene, const std::string& path) {
    try {
        if (Status s = validate(scene); !s.ok())
            return Status{ErrorCode::invalid_argument,
                          path + ": cannot save an invalid scene: " + s.message()};
        return GlbWriter(scene, path).write();
    } catch (const std::bad_alloc&) {
        return Status{ErrorCode::out_of_memory, path + ": out of memory while writing the scene"};
    } catch (const std::exception& e) {
        return Status{ErrorCode::io_error, path + ": " + e.what()};
    }
}

Status save_glb(const Scene& scene, const std::string& path) {
    Result<std::vector<uint8_t>> bytes = encode_glb(scene, path);
    if (!bytes.ok()) return bytes.status();
    if (Status s = io::write_file(path, *bytes); !s.ok())
        return {s.code(), path + ": " + s.message()};
    return Status::success();
}

}  // namespace tessera::scene
