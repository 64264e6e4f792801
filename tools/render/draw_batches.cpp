#include "render/draw_batches.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace tessera::render {
namespace {

vec3 transform_point(const mat4& m, const vec3& p) {
    const vec4 r = m * vec4(p, 1.0f);
    return {r.x, r.y, r.z};
}

vec3 transform_direction(const mat4& m, const vec3& d) {
    const vec4 r = m * vec4(d, 0.0f);
    return {r.x, r.y, r.z};
}

vec4 rgba_or_white(const std::vector<vec4>& colors, uint32_t i) {
    return colors.empty() ? vec4(1.0f, 1.0f, 1.0f, 1.0f) : colors[i];
}

// A vertex's UV as the base colour texture reads it: (0, 0) when there are none, then the
// material's texture transform.
struct UvSource {
    const std::vector<vec2>& uvs;
    const std::optional<scene::TextureTransform>& transform;

    vec2 operator()(uint32_t i) const {
        const vec2 uv = uvs.empty() ? vec2(0.0f, 0.0f) : uvs[i];
        return transform ? transform->apply(uv) : uv;
    }
};

// The fragment shader normalises normals, squaring them in float: one whose largest component is
// beyond 2^+-60 would overflow or underflow there. Such a normal (of a world matrix scaled by
// 1e30 or 1e-30, or of a triangle 1e20 wide) is brought near 1 by a power of two, which keeps its
// direction exactly; an ordinary one is kept as it is.
bool normal_in_range(const vec3& n) {
    const float m = std::max({std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)});
    return m >= 0x1p-60f && m <= 0x1p60f;
}

vec3 to_float_normal(double x, double y, double z) {
    const double m = std::max({std::fabs(x), std::fabs(y), std::fabs(z)});
    if (!(m > 0.0) || !std::isfinite(m)) return {float(x), float(y), float(z)};
    const int e = std::ilogb(m);
    return {float(std::ldexp(x, -e)), float(std::ldexp(y, -e)), float(std::ldexp(z, -e))};
}

// The face normal of a world-space triangle (not normalised).
vec3 face_normal(const vec3 w[3]) {
    const vec3 n = cross(w[1] - w[0], w[2] - w[0]);
    if (normal_in_range(n)) return n;
    const double ax = double(w[1].x) - w[0].x, ay = double(w[1].y) - w[0].y,
                 az = double(w[1].z) - w[0].z;
    const double bx = double(w[2].x) - w[0].x, by = double(w[2].y) - w[0].y,
                 bz = double(w[2].z) - w[0].z;
    return to_float_normal(ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx);
}

// The inverse-transpose of the world matrix's linear part, for normals. Float's inverse is kept
// where it holds; a world matrix scaled far from 1 (its 4x4 determinant overflows or falls below
// inverse's threshold) gets the same matrix from cofactors in double, scaled near 1.
mat4 normal_matrix_of(const mat4& world) {
    const mat4 n = transpose(inverse(world));
    bool usable = true;
    for (int c = 0; c < 3; ++c) usable = usable && normal_in_range(vec3(n(0, c), n(1, c), n(2, c)));
    if (usable) return n;
    double a[3][3], m = 0.0;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m = std::max(m, std::fabs(double(world(r, c))));
    if (!(m > 0.0) || !std::isfinite(m)) return n;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) a[r][c] = double(world(r, c)) / m;
    // cof[r][c] is the cofactor of a[r][c]; inverse-transpose = cof / det.
    double cof[3][3];
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
            cof[r][c] = a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1];
        }
    const double det = a[0][0] * cof[0][0] + a[0][1] * cof[0][1] + a[0][2] * cof[0][2];
    if (!(std::fabs(det) > 1e-300)) return n;
    double big = 0.0;
    for (auto& row : cof)
        for (double& v : row) big = std::max(big, std::fabs(v /= det));
    const int e = std::ilogb(big);
    mat4 out = mat4::identity();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out(r, c) = float(std::ldexp(cof[r][c], -e));
    return out;
}

// Appends one primitive of one instance to `batch`.
void append_primitive(const scene::Primitive& p, const mat4& world,
                      const std::optional<scene::TextureTransform>& uv_transform,
                      DrawBatch& batch) {
    const UvSource uv_of{p.uvs, uv_transform};
    const bool triangles = p.topology == scene::Topology::triangles;
    const bool mirrored = triangles && determinant(world) < 0.0f;
    const uint32_t base = uint32_t(batch.vertices.size());
    if (!triangles) {
        // Lines and points: no winding to keep, and (0, 0, 1) for a missing normal.
        const mat4 normal_matrix = normal_matrix_of(world);
        for (size_t i = 0; i < p.positions.size(); ++i) {
            const uint32_t v = uint32_t(i);
            const vec3 normal = p.normals.empty()
                                    ? vec3(0.0f, 0.0f, 1.0f)
                                    : transform_direction(normal_matrix, p.normals[i]);
            batch.vertices.push_back({transform_point(world, p.positions[i]), normal, uv_of(v),
                                      rgba_or_white(p.colors, v)});
        }
        for (uint32_t i : p.indices) batch.indices.push_back(base + i);
        return;
    }
    if (p.normals.empty()) {
        // Flat normals: each triangle its own three vertices.
        for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
            uint32_t idx[3] = {p.indices[t], p.indices[t + 1], p.indices[t + 2]};
            if (mirrored) std::swap(idx[1], idx[2]);
            vec3 w[3];
            for (int k = 0; k < 3; ++k) w[k] = transform_point(world, p.positions[idx[k]]);
            const vec3 n = face_normal(w);
            const uint32_t first = uint32_t(batch.vertices.size());
            for (int k = 0; k < 3; ++k) {
                batch.vertices.push_back({w[k], n, uv_of(idx[k]), rgba_or_white(p.colors, idx[k])});
                batch.indices.push_back(first + uint32_t(k));
            }
        }
        return;
    }
    const mat4 normal_matrix = normal_matrix_of(world);
    for (size_t i = 0; i < p.positions.size(); ++i) {
        const uint32_t v = uint32_t(i);
        batch.vertices.push_back({transform_point(world, p.positions[i]),
                                  transform_direction(normal_matrix, p.normals[i]), uv_of(v),
                                  rgba_or_white(p.colors, v)});
    }
    for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        batch.indices.push_back(base + p.indices[t]);
        batch.indices.push_back(base + p.indices[t + (mirrored ? 2 : 1)]);
        batch.indices.push_back(base + p.indices[t + (mirrored ? 1 : 2)]);
    }
}

// Which meshes flatten_scene draws instanced (see kMinInstances), and which of their primitives.
// A mirrored instance (negative determinant) turns its triangles' winding: it is flattened, its
// vertices placed and its triangles turned back (append_primitive).
bool keeps_winding(const scene::Instance& inst) { return determinant(inst.world) > 0.0f; }

std::vector<bool> instanced_meshes(const scene::Scene& scene, bool instancing) {
    std::vector<bool> instanced(scene.meshes.size(), false);
    if (!instancing) return instanced;
    std::vector<size_t> uses(scene.meshes.size(), 0);
    for (const scene::Instance& inst : scene.instances)
        if (keeps_winding(inst)) ++uses[size_t(inst.mesh)];
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
        if (uses[m] < kMinInstances) continue;
        instanced[m] = std::none_of(
            scene.meshes[m].primitives.begin(), scene.meshes[m].primitives.end(),
            [&](const scene::Primitive& p) {
                return !p.indices.empty() && p.material >= 0 &&
                       scene.materials[size_t(p.material)].alpha_mode == scene::AlphaMode::blend;
            });
    }
    return instanced;
}

bool instanced_primitive(const scene::Primitive& p) {
    return p.topology == scene::Topology::triangles &&
           p.indices.size() / 3 >= kMinInstancedTriangles;
}

// Whether `inst` draws its mesh's shared vertices (its large triangle primitives, instanced).
bool shares_mesh(const std::vector<bool>& instanced_mesh, const scene::Instance& inst) {
    return instanced_mesh[size_t(inst.mesh)] && keeps_winding(inst);
}

bool instanced_here(const std::vector<bool>& instanced_mesh, const scene::Instance& inst,
                    const scene::Primitive& p) {
    return shares_mesh(instanced_mesh, inst) && instanced_primitive(p);
}

void count_elements(const scene::Primitive& p, FlatScene& flat) {
    const uint64_t elements = p.indices.size() / indices_per_element(p.topology);
    switch (p.topology) {
        case scene::Topology::triangles:
            flat.triangle_count += elements;
            break;
        case scene::Topology::lines:
            flat.line_count += elements;
            break;
        case scene::Topology::points:
            flat.point_count += elements;
            break;
    }
}

// The contract's bounds: only vertices that a drawn triangle uses; an instanced batch's, where
// each instance puts them (as flattening would have computed them).
SceneBounds bounds_of(const std::vector<DrawBatch>& batches) {
    constexpr float inf = std::numeric_limits<float>::infinity();
    vec3 lo(inf, inf, inf), hi(-inf, -inf, -inf);
    bool any = false;
    const auto include = [&](const vec3& p) {
        lo = vec3(std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z));
        hi = vec3(std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z));
        any = true;
    };
    for (const DrawBatch& b : batches) {
        if (b.topology != scene::Topology::triangles) continue;
        if (b.instances.empty()) {
            for (uint32_t i : b.indices) include(b.vertices[i].position);
            continue;
        }
        for (const InstanceTransform& t : b.instances)
            for (uint32_t i : b.indices) include(transform_point(t.world, b.vertices[i].position));
    }
    SceneBounds bounds;
    if (!any) return bounds;
    bounds.center = (lo + hi) * 0.5f;
    bounds.radius = length(hi - lo) * 0.5f;
    if (!(bounds.radius >= 0x1p-50f && bounds.radius <= 0x1p50f) ||
        !std::isfinite(bounds.center.x) || !std::isfinite(bounds.center.y) ||
        !std::isfinite(bounds.center.z)) {
        // In double: the box of a scene around 1e30 (or 1e-30) has a squared diagonal beyond
        // (or below) float's range.
        double radius2 = 0.0, center[3];
        for (int i = 0; i < 3; ++i) {
            const double l = (&lo.x)[i], h = (&hi.x)[i];
            center[i] = 0.5 * (l + h);
            radius2 += 0.25 * (h - l) * (h - l);
        }
        bounds.center = vec3(float(center[0]), float(center[1]), float(center[2]));
        bounds.radius = float(std::sqrt(radius2));
    }
    // A scene that is a single point has no size to frame: treat it as the empty scene's.
    if (!(bounds.radius > 0.0f)) bounds.radius = 1.0f;
    bounds.render_scale = render_scale_for_radius(bounds.radius);
    return bounds;
}

// Positions into render space (SceneBounds::render_scale); normals are directions.
void scale_to_render_space(std::vector<DrawBatch>& batches, float scale) {
    if (scale == 1.0f) return;
    for (DrawBatch& b : batches)
        if (b.instances.empty())  // an instanced batch's placement scales
            for (RenderVertex& v : b.vertices) v.position = v.position * scale;
}

}  // namespace

FlatScene flatten_scene(const scene::Scene& scene, bool instancing) {
    FlatScene flat;
    std::vector<DrawBatch> blended;
    const std::vector<bool> instanced_mesh = instanced_meshes(scene, instancing);
    // [mesh][primitive]: the instanced batch, once made.
    std::vector<std::vector<int>> instanced_batch(scene.meshes.size());
    // One batch per material and topology, in the order of first use: a draw call costs the
    // fast pipeline a few barriers, so a scene of many small instances should not become many
    // small draws. [3 * (material + 1) + topology]: material -1 first.
    std::vector<int> batch_of(3 * (scene.materials.size() + 1), -1);
    const scene::Material no_material;
    for (const scene::Instance& inst : scene.instances) {
        const scene::Mesh& mesh = scene.meshes[size_t(inst.mesh)];
        for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const scene::Primitive& p = mesh.primitives[pi];
            if (p.indices.empty()) continue;
            const scene::Material& m =
                p.material >= 0 ? scene.materials[size_t(p.material)] : no_material;
            count_elements(p, flat);
            if (instanced_here(instanced_mesh, inst, p)) {
                std::vector<int>& slots = instanced_batch[size_t(inst.mesh)];
                if (slots.empty()) slots.assign(mesh.primitives.size(), -1);
                if (slots[pi] < 0) {
                    // The mesh's own vertices, once: through the identity, which keeps them.
                    slots[pi] = int(flat.batches.size());
                    DrawBatch& b = flat.batches.emplace_back();
                    b.topology = p.topology;
                    b.material = p.material;
                    b.double_sided = m.double_sided;
                    b.alpha_mode = m.alpha_mode;
                    append_primitive(p, mat4::identity(), m.uv_transform, b);
                }
                flat.batches[size_t(slots[pi])].instances.push_back(
                    {inst.world, normal_matrix_of(inst.world)});
                continue;
            }
            const auto matches = [&](const DrawBatch& b) {
                return b.material == p.material && b.topology == p.topology;
            };
            DrawBatch* batch = nullptr;
            if (m.alpha_mode == scene::AlphaMode::blend) {
                // Blended over what comes before: a batch only for a run in scene order.
                if (blended.empty() || !matches(blended.back())) blended.emplace_back();
                batch = &blended.back();
            } else {
                int& slot = batch_of[3 * size_t(p.material + 1) + size_t(p.topology)];
                if (slot < 0) {
                    slot = int(flat.batches.size());
                    flat.batches.emplace_back();
                }
                batch = &flat.batches[size_t(slot)];
            }
            batch->topology = p.topology;
            batch->material = p.material;
            batch->double_sided = m.double_sided;
            batch->alpha_mode = m.alpha_mode;
            append_primitive(p, inst.world, m.uv_transform, *batch);
        }
    }
    for (DrawBatch& b : blended) flat.batches.push_back(std::move(b));
    flat.bounds = bounds_of(flat.batches);
    scale_to_render_space(flat.batches, flat.bounds.render_scale);
    return flat;
}

FlatSceneSize flat_scene_size(const scene::Scene& scene, bool instancing) {
    FlatSceneSize size;
    const std::vector<bool> instanced_mesh = instanced_meshes(scene, instancing);
    // An instanced primitive's vertices are counted once, for the mesh's first instance.
    std::vector<bool> mesh_counted(scene.meshes.size(), false);
    for (const scene::Instance& instance : scene.instances) {
        for (const scene::Primitive& p : scene.meshes[size_t(instance.mesh)].primitives) {
            const bool triangles = p.topology == scene::Topology::triangles;
            if (triangles) size.triangles += p.indices.size() / 3;
            const bool instanced = instanced_here(instanced_mesh, instance, p);
            if (instanced) size.bytes += sizeof(InstanceTransform);
            if (instanced && mesh_counted[size_t(instance.mesh)]) continue;
            // append_primitive: flat-shaded triangles get three vertices each.
            const uint64_t vertices =
                triangles && p.normals.empty() ? p.indices.size() : p.positions.size();
            size.bytes += vertices * sizeof(RenderVertex) + p.indices.size() * sizeof(uint32_t);
        }
        if (shares_mesh(instanced_mesh, instance)) mesh_counted[size_t(instance.mesh)] = true;
    }
    size.bytes += size.bytes / 2;  // push_back's doubling leaves up to half again unused
    return size;
}

}  // namespace tessera::render
