// The vertex stage (seed section 3.1) of one worker's slice of a batch: indices through a
// direct-mapped post-transform vertex cache to the user's vertex shader (the cache also keeps
// each vertex's outcode and window position, so a shared vertex is classified once), every
// triangle set up
// (setup_primitive: NaN check, clip, snap, setup, cull), and the faces to rasterize appended to
// the worker's face buffer with the plane equations the fragment stage interpolates.
#pragma once

#include <array>
#include <new>
#include <span>

#include "tessera/kernel/face_shading.h"
#include "tessera/kernel/primitive_setup.h"
#include "tessera/kernel/stage_io.h"
#include "tessera/shader.h"

namespace tessera::detail {

// Compiled once per lane width (lanes.h): each width's kernels are distinct functions.
inline namespace TESSERA_KERNEL_NAMESPACE {

template <Shader S>
void shade_vertices(const void* shader_ptr, VertexJob& job) {
    constexpr int K = S::varying_count;
    constexpr size_t kEntry = 4 + K;  // floats per cached vertex
    const S& shader = *static_cast<const S*>(shader_ptr);
    const auto* vertices = static_cast<const typename S::Vertex*>(job.vertices);
    const Indices& indices = *job.indices;
    FaceBuffer& faces = *job.faces;
    std::array<ClipVertex, kMaxClippedVertices> polygon;
    SetUpTriangle triangles[kMaxSetUpTriangles];

    for (size_t t = job.begin; t < job.end; ++t) {
        ClipVertex corner[3];
        // The corners' classes stay in the cache; a corner that maps to the slot of an earlier
        // corner of the same triangle (indices 256 apart) first moves that one's class aside.
        const VertexClass* corner_class[3];
        VertexClass moved[3];
        for (int i = 0; i < 3; ++i) {
            const uint32_t index = indices[3 * t + size_t(i)];
            const uint32_t slot = index & (kVertexCacheSize - 1);
            float* entry = job.cache_data + slot * kEntry;
            ++job.cache_lookups;
            if (job.cache_tags[slot] == index) {
                ++job.cache_hits;
            } else {
                for (int k = 0; k < i; ++k) {
                    if (corner_class[k] == &job.cache_class[slot]) {
                        moved[k] = job.cache_class[slot];
                        corner_class[k] = &moved[k];
                    }
                }
                const VertexOutput<K> out = shader.vertex(vertices[index]);
                for (int c = 0; c < 4; ++c) entry[c] = out.position[c];
                for (int j = 0; j < K; ++j) entry[4 + j] = out.varyings[j];
                classify_vertex(out.position, job.shape, job.cache_class[slot]);
                job.cache_tags[slot] = index;
            }
            corner_class[i] = &job.cache_class[slot];
            corner[i].position = {entry[0], entry[1], entry[2], entry[3]};
            for (int j = 0; j < K; ++j) corner[i].varyings[j] = entry[4 + j];
        }
        const int count = setup_primitive(corner, corner_class, K, job.cull, job.shape, polygon,
                                          *job.stats, triangles);
        for (int k = 0; k < count; ++k) {
            const TriangleSetup& setup = triangles[k].setup;
            RasterFace face;
            for (int e = 0; e < 3; ++e) face.edge[e] = setup.edge[e];
            face.min_x = setup.min_x, face.min_y = setup.min_y;
            face.max_x = setup.max_x, face.max_y = setup.max_y;
            faces.raster.push_back(face);
            const size_t offset = faces.shading.size();
            faces.shading.resize(offset + faces.stride);
            new (faces.shading.data() + offset) FaceShading<K>(
                make_face_shading<K>(setup, triangles[k].v, setup.min_x, setup.min_y));
        }
    }
}

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
