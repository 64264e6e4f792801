// The vertex stage (seed section 3.1) of one chunk of a batch: indices through a
// direct-mapped post-transform vertex cache to the user's vertex shader (the cache also keeps
// each vertex's outcode and window position, so a shared vertex is classified once); triangles
// whose corners are all inside the clip volume wait in a list and are culled and bounded a lane
// width at a time from their window positions alone (triangle_lanes.h), their varyings read in
// the cache; any other triangle goes through setup_primitive (NaN check, clip, snap, setup, cull)
// from copies of its corners, after the waiting ones, so faces keep the order of the draw. The
// faces to rasterize are appended to the worker's face buffer with the plane equations the
// fragment stage interpolates.
#pragma once

#include <array>
#include <new>
#include <span>

#include "tessera/kernel/face_shading.h"
#include "tessera/kernel/primitive_setup.h"
#include "tessera/kernel/stage_io.h"
#include "tessera/kernel/triangle_lanes.h"
#include "tessera/kernel/vertex_class.h"
#include "tessera/shader.h"

namespace tessera::detail {

// Compiled once per lane width (lanes.h): each width's kernels are distinct functions.
inline namespace TESSERA_KERNEL_NAMESPACE {

// Appends one face to the face buffer: the edges and box the rasterizer covers, the plane
// equations of `shading` for the fragment stage. `varyings[i]` are the varyings of
// shading.v[i].
//
// With several workers the records a few faces ahead are fetched for writing first: the
// buffer's memory was last read by the back end, often on another core, and taking each line
// over only when a store reaches it made the stores wait for that core (a million small
// triangles' vertex stage at two threads on cores that share no cache: 84.5 -> 70.9 ms a worker).
//
// The edges are copied word by word, straight into the buffer: the set-up code has just stored
// them a word at a time, and the wider loads of a plain struct copy cannot take their bytes from
// several stores (store-to-load forwarding), so they waited for the stores to reach the cache
// (a fifth of append_face's samples on a million small triangles).
template <int K>
void append_face(const EdgeFunction (&edge)[3], const PixelRect& box, const TriangleSetup& shading,
                 const float* const (&varyings)[3], FaceBuffer& faces) {
    constexpr size_t kAhead = 8;  // faces
    if (faces.shared && faces.raster.size() + kAhead < faces.raster.capacity()) {
        const auto* ahead =
            reinterpret_cast<const char*>(faces.raster.data() + faces.raster.size() + kAhead);
        simd::prefetch_for_write(ahead);
        simd::prefetch_for_write(ahead + sizeof(RasterFace) - 1);
    }
    if (faces.shared &&
        faces.shading.size() + (kAhead + 1) * faces.stride <= faces.shading.capacity()) {
        const auto* ahead = reinterpret_cast<const char*>(faces.shading.data()) +
                            faces.shading.size() + kAhead * faces.stride;
        for (size_t b = 0; b < faces.stride; b += 64) simd::prefetch_for_write(ahead + b);
        simd::prefetch_for_write(ahead + faces.stride - 1);
    }
    RasterFace& face = faces.raster.emplace_back();
    for (int e = 0; e < 3; ++e) {
        int64_t a = edge[e].a, b = edge[e].b, c = edge[e].c, bias = edge[e].bias;
        asm("" : "+r"(a), "+r"(b), "+r"(c), "+r"(bias));  // kept as words: no vector copy
        face.edge[e] = {a, b, c, bias};
    }
    face.min_x = box.min_x, face.min_y = box.min_y;
    face.max_x = box.max_x, face.max_y = box.max_y;
    const size_t offset = faces.shading.size();
    faces.shading.resize(offset + faces.stride);
    new (static_cast<void*>(faces.shading.data() + offset))
        FaceShading<K>(make_face_shading<K>(shading, varyings, box.min_x, box.min_y));
}

// A set-up triangle: its own edges, box and planes.
template <int K>
void append_face(const TriangleSetup& setup, const float* const (&varyings)[3], FaceBuffer& faces) {
    append_face<K>(setup.edge, PixelRect{setup.min_x, setup.min_y, setup.max_x, setup.max_y}, setup,
                   varyings, faces);
}

// The cache slot of `index`, its vertex shaded and classified on a miss (after `before_miss`
// of the slot, which may still be needed by what waits).
template <Shader S, class BeforeMiss>
[[gnu::always_inline]] inline uint32_t cached_vertex(const S& shader,
                                                     const typename S::Vertex* vertices,
                                                     VertexJob& job, uint32_t index,
                                                     BeforeMiss&& before_miss) {
    constexpr int K = S::varying_count;
    const uint32_t slot = index & (kVertexCacheSize - 1);
    ++job.cache_lookups;
    if (job.cache_tags[slot] == index) {
        ++job.cache_hits;
        return slot;
    }
    before_miss(slot);
    const VertexOutput<K> out = shade_vertex(shader, vertices[index], job.instance);
    float* entry = job.cache_data + slot * (4 + K);
    for (int c = 0; c < 4; ++c) entry[c] = out.position[c];
    for (int j = 0; j < K; ++j) entry[4 + j] = out.varyings[j];
    classify_vertex(out.position, job.shape, job.cache_class[slot]);
    job.cache_tags[slot] = index;
    return slot;
}

// A copy of the cached vertex in `slot`.
template <int K>
ClipVertex cached_corner(const VertexJob& job, uint32_t slot) {
    const float* entry = job.cache_data + slot * (4 + K);
    ClipVertex corner;
    corner.position = {entry[0], entry[1], entry[2], entry[3]};
    for (int j = 0; j < K; ++j) corner.varyings[j] = entry[4 + j];
    return corner;
}

// The vertex stage of a line or point draw (Primitive, draw.h): each primitive's ends through
// the cache, copied out (two ends in one slot would evict each other), then setup_line or
// setup_point. No lane-wide culling: lines are not culled by facing, and their setup is per
// end column.
template <Shader S>
void shade_line_vertices(const void* shader_ptr, VertexJob& job) {
    constexpr int K = S::varying_count;
    const S& shader = *static_cast<const S*>(shader_ptr);
    const auto* vertices = static_cast<const typename S::Vertex*>(job.vertices);
    const Indices& indices = *job.indices;
    std::array<ClipVertex, 2> clipped;
    SetUpLine line;
    auto nothing_waits = [](uint32_t) {};
    for (size_t p = job.begin; p < job.end; ++p) {
        size_t first = 0, second = 0;
        primitive_vertices(job.primitive, p, indices.size(), first, second);
        const uint32_t slot0 = cached_vertex(shader, vertices, job, indices[first], nothing_waits);
        ClipVertex end[2];
        end[0] = cached_corner<K>(job, slot0);
        const VertexClass class0 = job.cache_class[slot0];
        bool drawn = false;
        if (job.primitive == Primitive::points) {
            drawn = setup_point(end[0], class0, job.point_size, job.shape, *job.stats, line);
        } else {
            const uint32_t slot1 =
                cached_vertex(shader, vertices, job, indices[second], nothing_waits);
            end[1] = cached_corner<K>(job, slot1);
            const VertexClass* const end_class[2] = {&class0, &job.cache_class[slot1]};
            drawn = setup_line(end, end_class, K, job.shape, clipped, *job.stats, line);
        }
        if (!drawn) continue;
        const float* const varyings[3] = {line.v[0]->varyings.data(), line.v[1]->varyings.data(),
                                          line.v[2]->varyings.data()};
        append_face<K>(line.setup.edge, line.setup.pixels, line.setup.shading, varyings,
                       *job.faces);
    }
}

template <Shader S>
void shade_vertices(const void* shader_ptr, VertexJob& job) {
    constexpr int K = S::varying_count;
    constexpr size_t kEntry = 4 + K;  // floats per cached vertex: position, then varyings
    const S& shader = *static_cast<const S*>(shader_ptr);
    const auto* vertices = static_cast<const typename S::Vertex*>(job.vertices);
    const Indices& indices = *job.indices;
    FaceBuffer& faces = *job.faces;
    std::array<ClipVertex, kMaxClippedVertices> polygon;
    SetUpTriangle triangles[kMaxSetUpTriangles];
    PendingTriangles<simd::kWidth> pending;

    // Sets up the waiting inside triangles and appends the faces among them.
    auto set_up_pending = [&]() {
        pending.set_up(
            job.cache_class, job.cull, job.shape,
            *job.stats, [&](int l, const TriangleSetup& setup) __attribute__((always_inline)) {
                const uint32_t(&slot)[3] = pending.slot[l];
                const float* const varyings[3] = {
                    job.cache_data + slot[setup.order[0]] * kEntry + 4,
                    job.cache_data + slot[setup.order[1]] * kEntry + 4,
                    job.cache_data + slot[setup.order[2]] * kEntry + 4};
                append_face<K>(setup, varyings, faces);
            });
    };
    // The cache slot of `index`, shading and classifying the vertex on a miss (after setting up
    // the waiting triangles if one of them has a corner in that slot).
    auto look_up = [&](uint32_t index) __attribute__((always_inline)) {
        return cached_vertex(shader, vertices, job, index, [&](uint32_t slot) {
            if (pending.holds(slot)) set_up_pending();
        });
    };
    // A copy of the cached vertex in `slot`, for the clipper (the rare case: no hot loop).
    auto corner_at = [&](uint32_t slot) { return cached_corner<K>(job, slot); };
    auto append_set_up = [&](int count) __attribute__((always_inline)) {
        for (int k = 0; k < count; ++k) {
            const float* const varyings[3] = {triangles[k].v[0]->varyings.data(),
                                              triangles[k].v[1]->varyings.data(),
                                              triangles[k].v[2]->varyings.data()};
            append_face<K>(triangles[k].setup, varyings, faces);
        }
    };

    for (size_t t = job.begin; t < job.end; ++t) {
        const uint32_t index[3] = {indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]};
        const uint32_t slot_of[3] = {index[0] & (kVertexCacheSize - 1),
                                     index[1] & (kVertexCacheSize - 1),
                                     index[2] & (kVertexCacheSize - 1)};
        const bool own_slots = (slot_of[0] != slot_of[1] || index[0] == index[1]) &&
                               (slot_of[0] != slot_of[2] || index[0] == index[2]) &&
                               (slot_of[1] != slot_of[2] || index[1] == index[2]);
        if (own_slots) {
            // The usual case: the three corners stay in the cache while the triangle is set up.
            uint32_t slot[3];
            for (int i = 0; i < 3; ++i) slot[i] = look_up(index[i]);
            const VertexClass* const corner_class[3] = {
                &job.cache_class[slot[0]], &job.cache_class[slot[1]], &job.cache_class[slot[2]]};
            if (is_inside(*corner_class[0]) && is_inside(*corner_class[1]) &&
                is_inside(*corner_class[2])) {
                pending.add(slot, corner_class);
                if (pending.full()) set_up_pending();
                continue;
            }
            set_up_pending();
            ClipVertex corner[3];
            for (int i = 0; i < 3; ++i) corner[i] = corner_at(slot[i]);
            append_set_up(setup_primitive(corner, corner_class, K, job.cull, job.shape, polygon,
                                          *job.stats, triangles));
            continue;
        }
        // Corners 256 indices apart share a slot: each is copied out before the next one's miss
        // takes the slot, and a class the next miss would overwrite is moved aside first.
        set_up_pending();
        ClipVertex corner[3];
        const VertexClass* corner_class[3];
        VertexClass moved[3];
        for (int i = 0; i < 3; ++i) {
            for (int k = 0; k < i; ++k) {
                if (corner_class[k] == &job.cache_class[slot_of[i]] &&
                    job.cache_tags[slot_of[i]] != index[i]) {
                    moved[k] = job.cache_class[slot_of[i]];
                    corner_class[k] = &moved[k];
                }
            }
            const uint32_t slot = look_up(index[i]);
            corner_class[i] = &job.cache_class[slot];
            corner[i] = corner_at(slot);
        }
        append_set_up(setup_primitive(corner, corner_class, K, job.cull, job.shape, polygon,
                                      *job.stats, triangles));
    }
    set_up_pending();
}

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
