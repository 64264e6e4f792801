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

struct DrawBatch {
    std::vector<RenderVertex> vertices;
    std::vector<uint32_t> indices;
    scene::Topology topology = scene::Topology::triangles;
    int material = -1;  // index into Scene::materials; -1: the default material
    bool double_sided = false;
    scene::AlphaMode alpha_mode = scene::AlphaMode::opaque;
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

struct FlatScene {
    // Opaque and masked materials: one per (material, topology), in the order of first use.
    // Then blended ones, in scene order: one per run of primitives of one material and
    // topology.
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
FlatScene flatten_scene(const scene::Scene& scene);

// What flatten_scene will allocate for `scene`, from its sizes alone (room for the vectors'
// growth included), and how many triangles that is: to refuse a scene before flattening it.
struct FlatSceneSize {
    uint64_t bytes = 0;
    uint64_t triangles = 0;
};
FlatSceneSize flat_scene_size(const scene::Scene& scene);

}  // namespace tessera::render
