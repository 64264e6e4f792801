#include "render/draw_batches.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

vec3 rgb_or_white(const std::vector<vec4>& colors, uint32_t i) {
    if (colors.empty()) return {1.0f, 1.0f, 1.0f};
    return {colors[i].x, colors[i].y, colors[i].z};
}

vec2 uv_or_zero(const std::vector<vec2>& uvs, uint32_t i) {
    return uvs.empty() ? vec2(0.0f, 0.0f) : uvs[i];
}

// Appends one primitive of one instance to `batch`.
void append_primitive(const scene::Primitive& p, const mat4& world, DrawBatch& batch) {
    const bool mirrored = determinant(world) < 0.0f;
    const uint32_t base = uint32_t(batch.vertices.size());
    if (p.normals.empty()) {
        // Flat normals: each triangle its own three vertices.
        for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
            uint32_t idx[3] = {p.indices[t], p.indices[t + 1], p.indices[t + 2]};
            if (mirrored) std::swap(idx[1], idx[2]);
            vec3 w[3];
            for (int k = 0; k < 3; ++k) w[k] = transform_point(world, p.positions[idx[k]]);
            const vec3 n = cross(w[1] - w[0], w[2] - w[0]);
            const uint32_t first = uint32_t(batch.vertices.size());
            for (int k = 0; k < 3; ++k) {
                batch.vertices.push_back(
                    {w[k], n, uv_or_zero(p.uvs, idx[k]), rgb_or_white(p.colors, idx[k])});
                batch.indices.push_back(first + uint32_t(k));
            }
        }
        return;
    }
    const mat4 normal_matrix = transpose(inverse(world));
    for (size_t i = 0; i < p.positions.size(); ++i) {
        const uint32_t v = uint32_t(i);
        batch.vertices.push_back({transform_point(world, p.positions[i]),
                                  transform_direction(normal_matrix, p.normals[i]),
                                  uv_or_zero(p.uvs, v), rgb_or_white(p.colors, v)});
    }
    for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        batch.indices.push_back(base + p.indices[t]);
        batch.indices.push_back(base + p.indices[t + (mirrored ? 2 : 1)]);
        batch.indices.push_back(base + p.indices[t + (mirrored ? 1 : 2)]);
    }
}

// The contract's bounds: only vertices that a drawn triangle uses.
SceneBounds bounds_of(const std::vector<DrawBatch>& batches) {
    constexpr float inf = std::numeric_limits<float>::infinity();
    vec3 lo(inf, inf, inf), hi(-inf, -inf, -inf);
    bool any = false;
    for (const DrawBatch& b : batches)
        for (uint32_t i : b.indices) {
            const vec3& p = b.vertices[i].position;
            lo = vec3(std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z));
            hi = vec3(std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z));
            any = true;
        }
    SceneBounds bounds;
    if (!any) return bounds;
    bounds.center = (lo + hi) * 0.5f;
    bounds.radius = length(hi - lo) * 0.5f;
    // A scene that is a single point has no size to frame: treat it as the empty scene's.
    if (!(bounds.radius > 0.0f)) bounds.radius = 1.0f;
    return bounds;
}

}  // namespace

FlatScene flatten_scene(const scene::Scene& scene) {
    FlatScene flat;
    // One batch per material, in the order of first use: a draw call costs the fast pipeline
    // a few barriers, so a scene of many small instances should not become many small draws.
    std::vector<int> batch_of_material(scene.materials.size() + 1, -1);  // [0]: material -1
    for (const scene::Instance& inst : scene.instances) {
        for (const scene::Primitive& p : scene.meshes[size_t(inst.mesh)].primitives) {
            if (p.indices.empty()) continue;
            int& slot = batch_of_material[size_t(p.material + 1)];
            if (slot < 0) {
                slot = int(flat.batches.size());
                flat.batches.emplace_back();
                flat.batches.back().material = p.material;
                flat.batches.back().double_sided =
                    p.material >= 0 && scene.materials[size_t(p.material)].double_sided;
            }
            append_primitive(p, inst.world, flat.batches[size_t(slot)]);
            flat.triangle_count += p.indices.size() / 3;
        }
    }
    flat.bounds = bounds_of(flat.batches);
    return flat;
}

FlatSceneSize flat_scene_size(const scene::Scene& scene) {
    FlatSceneSize size;
    for (const scene::Instance& instance : scene.instances) {
        for (const scene::Primitive& p : scene.meshes[size_t(instance.mesh)].primitives) {
            // append_primitive: flat-shaded triangles get three vertices each.
            const uint64_t vertices = p.normals.empty() ? p.indices.size() : p.positions.size();
            size.bytes += vertices * sizeof(RenderVertex) + p.indices.size() * sizeof(uint32_t);
            size.triangles += p.indices.size() / 3;
        }
    }
    size.bytes += size.bytes / 2;  // push_back's doubling leaves up to half again unused
    return size;
}

}  // namespace tessera::render
