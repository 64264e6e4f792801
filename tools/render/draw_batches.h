// A scene flattened for drawing: every instance's primitives in world space, one draw call per
// material. Done once at load time, not per frame.
#pragma once

#include <cstdint>
#include <vector>

#include "render/camera.h"
#include "scene/scene.h"
#include "tessera/draw.h"

namespace tessera::render {

struct RenderVertex {
    vec3 position;  // render space: world space times SceneBounds::render_scale (usually 1)
    vec3 normal;    // world space, not normalised (the fragment shader normalises)
    vec2 uv;        // TEXCOORD_0, through the material's texture transform
    vec4 color;     // COLOR_0 (alpha 1 for a VEC3 one or none)
};

// Where one instance of an instanced batch puts the mesh: its world matrix, and the
// inverse-transpose of that matrix's linear part for normals.
struct InstanceTransform {
    mat4 world;
    mat4 normal;
};

struct DrawBatch {
    // In render space; in an instanced batch, in the mesh's own space instead.
    std::vector<RenderVertex> vertices;
    std::vector<uint32_t> indices;
    scene::Topology topology = scene::Topology::triangles;
    int material = -1;  // index into Scene::materials; -1: the default material
    bool double_sided = false;
    scene::AlphaMode alpha_mode = scene::AlphaMode::opaque;
    // Empty: drawn once. Otherwise an instanced draw, once per instance, in this order.
    std::vector<InstanceTransform> instances;
};

// A vertex shader's view of a batch's instances: the vertex of instance `i` in render space.
// Without instances the batch's vertices are in render space already, and a predictable branch
// a vertex is all the other batches pay.
struct InstancePlacement {
    const InstanceTransform* instances = nullptr;
    float render_scale = 1.0f;  // SceneBounds::render_scale

    RenderVertex operator()(const RenderVertex& v, uint32_t i) const {
        if (!instances) return v;
        const InstanceTransform& t = instances[i];
        const vec4 p = t.world * vec4(v.position, 1.0f);
        const vec4 n = t.normal * vec4(v.normal, 0.0f);
        return {vec3(p.x, p.y, p.z) * render_scale, {n.x, n.y, n.z}, v.uv, v.color};
    }
};

// The pipeline's primitive for a batch's topology.
inline Primitive primitive_of(scene::Topology topology) {
    switch (topology) {
        case scene::Topology::lines:
            return Primitive::lines;
        case scene::Topology::points:
            return Primitive::points;
        case scene::Topology::triangles:
            break;
    }
    return Primitive::triangles;
}

// The shaders of scene_shaders.h for a draw of `batch`: placing its instances, if it has them.
template <class S>
S placed_for(S shader, const DrawBatch& batch, float render_scale) {
    if (!batch.instances.empty()) shader.placement = {batch.instances.data(), render_scale};
    return shader;
}

// The Instances of a draw of `batch`: one, or one per instance.
inline Instances instances_of(const DrawBatch& batch) {
    return {batch.instances.empty() ? 1u : uint32_t(batch.instances.size()), 0u};
}

struct FlatScene {
    // Opaque and masked materials: one per (material, topology), in the order of first use,
    // and one instanced batch per triangle primitive of each instanced mesh (flatten_scene),
    // where that mesh is first drawn. Then blended ones, in scene order: one per run of
    // primitives of one material and topology.
    std::vector<DrawBatch> batches;
    SceneBounds bounds;  // of the triangles' vertices only, as the contract says
    uint64_t triangle_count = 0, line_count = 0, point_count = 0;
};

// Positions go through the instance's world matrix and normals through its inverse-transpose;
// a mirroring world matrix (negative determinant) reverses its triangles' winding; a primitive
// without normals gets flat normals of its world-space triangles (three vertices a triangle).
// Lines and points without normals get (0, 0, 1), the contract's default for them.
// All opaque and masked primitives of one material and topology share one batch, in scene order
// (instances, then primitives): only fragments at exactly equal depth from different materials
// can depend on this order, and every renderer that draws a FlatScene (the GL peer too) draws the
// same order. Blended primitives come after all of them in scene order, as the contract asks
// (each one blends over what is drawn before it), consecutive ones of one material and topology
// in one batch. UVs go through the material's texture transform.
//
// With `instancing`, a mesh that kMinInstances or more unmirrored instances draw, none of its
// primitives blended, is drawn with instanced draws instead: each of its triangle primitives of
// kMinInstancedTriangles or more becomes one batch of the mesh's own vertices and those
// instances' transforms (InstancePlacement then computes positions and normals exactly as
// flattening does; flat normals are the mesh's own faces' through the normal matrix, the same
// directions). Memory and load time then grow with the mesh, not with its copies. Its mirrored
// instances, its smaller primitives, and its lines and points are flattened as before: a draw
// per instance of a few triangles costs more than their copies.
inline constexpr size_t kMinInstances = 2;
inline constexpr size_t kMinInstancedTriangles = 256;
FlatScene flatten_scene(const scene::Scene& scene, bool instancing = true);

// What flatten_scene will allocate for `scene`, from its sizes alone (room for the vectors'
// growth included), and how many triangles that is: to refuse a scene before flattening it.
struct FlatSceneSize {
    uint64_t bytes = 0;
    uint64_t triangles = 0;
};
FlatSceneSize flat_scene_size(const scene::Scene& scene, bool instancing = true);

}  // namespace tessera::render
