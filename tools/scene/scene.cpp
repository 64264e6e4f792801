#include "scene/scene.h"

#include <cmath>
#include <cstdint>
#include <string>

namespace tessera::scene {
namespace {

bool finite(const vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }
bool finite(const vec3& v) { return finite(vec2(v.x, v.y)) && std::isfinite(v.z); }
bool finite(const vec4& v) { return finite(vec3(v.x, v.y, v.z)) && std::isfinite(v.w); }
bool finite(const mat4& m) {
    for (int c = 0; c < 4; ++c)
        if (!finite(m.col[c])) return false;
    return true;
}

template <class T>
bool all_finite(const std::vector<T>& values) {
    for (const T& v : values)
        if (!finite(v)) return false;
    return true;
}

Status invalid(const std::string& what) { return {ErrorCode::bad_format, what}; }

Status validate_primitive(const Scene& scene, const Primitive& p, const std::string& where) {
    const size_t n = p.positions.size();
    if (!p.normals.empty() && p.normals.size() != n)
        return invalid(where + ": " + std::to_string(p.normals.size()) + " normals for " +
                       std::to_string(n) + " positions");
    if (!p.uvs.empty() && p.uvs.size() != n)
        return invalid(where + ": " + std::to_string(p.uvs.size()) + " texcoords for " +
                       std::to_string(n) + " positions");
    if (!p.colors.empty() && p.colors.size() != n)
        return invalid(where + ": " + std::to_string(p.colors.size()) + " colours for " +
                       std::to_string(n) + " positions");
    if (p.topology != Topology::triangles && p.topology != Topology::lines &&
        p.topology != Topology::points)
        return invalid(where + ": unknown topology " + std::to_string(int(p.topology)));
    const size_t per = indices_per_element(p.topology);
    if (p.indices.size() % per != 0)
        return invalid(where + ": index count " + std::to_string(p.indices.size()) +
                       " is not a multiple of " + std::to_string(per));
    for (uint32_t i : p.indices)
        if (i >= n)
            return invalid(where + ": index " + std::to_string(i) + " is out of range (" +
                           std::to_string(n) + " vertices)");
    if (!all_finite(p.positions) || !all_finite(p.normals) || !all_finite(p.uvs) ||
        !all_finite(p.colors))
        return invalid(where + ": a vertex attribute holds NaN or infinity");
    if (p.material < -1 || p.material >= int(scene.materials.size()))
        return invalid(where + ": material " + std::to_string(p.material) + " does not exist");
    return Status::success();
}

}  // namespace

vec2 TextureTransform::apply(const vec2& uv) const {
    const float c = std::cos(rotation), s = std::sin(rotation);
    return {c * scale.x * uv.x + s * scale.y * uv.y + offset.x,
            -s * scale.x * uv.x + c * scale.y * uv.y + offset.y};
}

Status validate(const Scene& scene) {
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        const std::string where = "material " + std::to_string(i);
        if (!finite(m.base_color_factor))
            return invalid(where + ": baseColorFactor holds NaN or infinity");
        if (m.base_color_image < -1 || m.base_color_image >= int(scene.images.size()))
            return invalid(where + ": image " + std::to_string(m.base_color_image) +
                           " does not exist");
        if (m.base_color_image >= 0 && scene.images[size_t(m.base_color_image)].pixels.empty())
            return invalid(where + ": its base colour image has no pixels");
        if (!std::isfinite(m.alpha_cutoff)) return invalid(where + ": alphaCutoff is not finite");
        if (m.alpha_mode != AlphaMode::opaque && m.alpha_mode != AlphaMode::mask &&
            m.alpha_mode != AlphaMode::blend)
            return invalid(where + ": unknown alpha mode");
        if (const std::optional<TextureTransform>& t = m.uv_transform;
            t && (!finite(t->offset) || !std::isfinite(t->rotation) || !finite(t->scale)))
            return invalid(where + ": its texture transform holds NaN or infinity");
    }
    for (size_t i = 0; i < scene.meshes.size(); ++i)
        for (size_t j = 0; j < scene.meshes[i].primitives.size(); ++j)
            if (Status s = validate_primitive(
                    scene, scene.meshes[i].primitives[j],
                    "mesh " + std::to_string(i) + " primitive " + std::to_string(j));
                !s.ok())
                return s;
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& inst = scene.instances[i];
        const std::string where = "node instance " + std::to_string(i);
        if (inst.mesh < 0 || inst.mesh >= int(scene.meshes.size()))
            return invalid(where + ": mesh " + std::to_string(inst.mesh) + " does not exist");
        if (!finite(inst.world)) return invalid(where + ": its matrix holds NaN or infinity");
    }
    if (scene.camera) {
        const Camera& c = *scene.camera;
        if (!finite(c.world)) return invalid("camera: its matrix holds NaN or infinity");
        if (!(c.yfov_radians > 0.0f && c.yfov_radians < 3.14159f))
            return invalid("camera: yfov must be in (0, pi)");
        if (!(c.znear > 0.0f) || !std::isfinite(c.znear))
            return invalid("camera: znear must be a positive number");
        if (c.zfar && (!std::isfinite(*c.zfar) || !(*c.zfar > c.znear)))
            return invalid("camera: zfar must be a number greater than znear");
    }
    return Status::success();
}

void tidy_warnings(std::vector<std::string>& warnings) {
    constexpr size_t kMaxBytes = 512, kMaxLines = 100;
    for (std::string& w : warnings) {
        for (char& c : w)
            if (c == '\n' || c == '\r') c = ' ';
        if (w.size() <= kMaxBytes) continue;
        const size_t length = w.size();
        size_t cut = kMaxBytes - 40;
        while (cut > 0 && (uint8_t(w[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
        w.resize(cut);
        w += "... (" + std::to_string(length) + " bytes in all)";
    }
    if (warnings.size() > kMaxLines) {
        const size_t more = warnings.size() - (kMaxLines - 1);
        warnings.resize(kMaxLines - 1);
        warnings.push_back("... and " + std::to_string(more) + " more warnings");
    }
}

}  // namespace tessera::scene
