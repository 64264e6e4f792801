// Polygonizes a signed distance field (negative inside) into a closed, welded triangle mesh:
// marching cubes whose polygons are traced from each cube's face segments instead of a case
// table, so neighbouring cubes always agree (an ambiguous face is decided by the mean of its
// four corners, the same for both cubes) and the result is a closed 2-manifold: every edge is
// shared by exactly two triangles. Triangles wind counter-clockwise seen from outside; normals
// are the field's normalised gradient.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "tessera/math/vec.h"

namespace tessera::scene {

struct SdfMesh {
    std::vector<vec3> positions;
    std::vector<vec3> normals;
    std::vector<uint32_t> indices;
};

struct SdfGrid {
    vec3 lo, hi;  // the box sampled; the surface must lie strictly inside it
    float cell;   // cube edge length
    // Bound on |grad f| used to skip blocks of cubes far from the surface: a block is skipped
    // when |f(centre)| exceeds lipschitz * its half diagonal.
    float lipschitz = 2.0f;
};

SdfMesh polygonize_sdf(const std::function<float(const vec3&)>& field, const SdfGrid& grid);

}  // namespace tessera::scene
