#include "scene/sdf_mesher.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace tessera::scene {
namespace {

// Cube corner c sits at offset (c & 1, (c >> 1) & 1, (c >> 2) & 1) from the cube's lowest corner.
constexpr int bit(int c, int axis) { return (c >> axis) & 1; }

// The six faces, each as its four corners in counter-clockwise order seen from outside the cube.
struct FaceTable {
    std::array<std::array<int, 4>, 6> corners;
    FaceTable() {
        for (int axis = 0; axis < 3; ++axis)
            for (int side = 0; side < 2; ++side) {
                const int u = (axis + 1) % 3, v = (axis + 2) % 3;
                const int uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
                std::array<int, 4> f{};
                for (int m = 0; m < 4; ++m)
                    f[m] = (side << axis) | (uv[m][0] << u) | (uv[m][1] << v);
                // (u, v) counter-clockwise has normal +axis: reverse it for the -axis face.
                if (side == 0) std::reverse(f.begin(), f.end());
                corners[axis * 2 + side] = f;
            }
    }
};

// A cube edge as a key in [0, 24): its lower corner and its axis.
int edge_key(int a, int b) {
    const int diff = a ^ b;
    const int axis = diff == 1 ? 0 : diff == 2 ? 1 : 2;
    return std::min(a, b) * 3 + axis;
}

class Mesher {
  public:
    Mesher(const std::function<float(const vec3&)>& field, const SdfGrid& grid)
        : f_(field), grid_(grid) {
        for (int a = 0; a < 3; ++a) {
            n_[a] = std::max(1, int(std::ceil((grid.hi[a] - grid.lo[a]) / grid.cell)));
            np_[a] = n_[a] + 1;
        }
    }

    SdfMesh run() {
        sample();
        // Vertices on the edges from grid points of slices k and k + 1, reused by the cubes of
        // slices k - 1, k and k + 1: two slices of slots, the older one cleared for reuse.
        const size_t slice = size_t(np_[0]) * size_t(np_[1]) * 3;
        edge_vertex_.assign(2 * slice, -1);
        for (int k = 0; k < n_[2]; ++k) {
            if (k > 0)
                std::fill(edge_vertex_.begin() + std::ptrdiff_t(((k + 1) % 2) * slice),
                          edge_vertex_.begin() + std::ptrdiff_t(((k + 1) % 2 + 1) * slice), -1);
            for (int j = 0; j < n_[1]; ++j)
                for (int i = 0; i < n_[0]; ++i)
                    if (near_block_[block_index(i / kLeaf, j / kLeaf, k / kLeaf)]) cube(i, j, k);
        }
        return std::move(mesh_);
    }

  private:
    static constexpr int kTop = 16, kLeaf = 2;  // block sizes in cubes, powers of two

    size_t point_index(int i, int j, int k) const {
        return size_t(i) + size_t(np_[0]) * (size_t(j) + size_t(np_[1]) * size_t(k));
    }
    vec3 point(int i, int j, int k) const {
        return grid_.lo + vec3(float(i), float(j), float(k)) * grid_.cell;
    }
    size_t block_index(int bi, int bj, int bk) const {
        return size_t(bi) + size_t(nb_[0]) * (size_t(bj) + size_t(nb_[1]) * size_t(bk));
    }

    // Samples the field where the surface may be: blocks of cubes are split in eight while
    // the field at their centre does not rule the surface out; the grid points of the
    // smallest blocks that remain are sampled, the others are never read.
    void sample() {
        const size_t count = size_t(np_[0]) * np_[1] * np_[2];
        values_.assign(count, 0.0f);
        sampled_.assign(count, 0);
        for (int a = 0; a < 3; ++a) nb_[a] = (n_[a] + kLeaf - 1) / kLeaf;
        near_block_.assign(size_t(nb_[0]) * nb_[1] * nb_[2], 0);
        for (int k = 0; k < n_[2]; k += kTop)
            for (int j = 0; j < n_[1]; j += kTop)
                for (int i = 0; i < n_[0]; i += kTop) visit(i, j, k, kTop);
    }

    void visit(int i0, int j0, int k0, int size) {
        if (i0 >= n_[0] || j0 >= n_[1] || k0 >= n_[2]) return;
        const int i1 = std::min(i0 + size, n_[0]), j1 = std::min(j0 + size, n_[1]),
                  k1 = std::min(k0 + size, n_[2]);
        const vec3 lo = point(i0, j0, k0), hi = point(i1, j1, k1);
        const float centre = f_((lo + hi) * 0.5f);
        if (std::fabs(centre) > grid_.lipschitz * length(hi - lo) * 0.5f) return;
        if (size > kLeaf) {
            const int h = size / 2;
            for (int c = 0; c < 8; ++c)
                visit(i0 + bit(c, 0) * h, j0 + bit(c, 1) * h, k0 + bit(c, 2) * h, h);
            return;
        }
        near_block_[block_index(i0 / kLeaf, j0 / kLeaf, k0 / kLeaf)] = 1;
        for (int k = k0; k <= k1; ++k)
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i) {
                    const size_t p = point_index(i, j, k);
                    if (sampled_[p]) continue;
                    values_[p] = f_(point(i, j, k));
                    sampled_[p] = 1;
                }
    }

    // The field's gradient (up to a positive factor) from four samples on a tetrahedron.
    vec3 gradient(const vec3& p) const {
        const float e = grid_.cell * 0.25f;
        const vec3 k[4] = {{1, -1, -1}, {-1, -1, 1}, {-1, 1, -1}, {1, 1, 1}};
        vec3 g(0.0f);
        for (const vec3& d : k) g += d * f_(p + d * e);
        return g;
    }

    uint32_t add_vertex(const vec3& p) {
        vec3 g = gradient(p);
        const float len = length(g);
        g = len > 0.0f ? g / len : vec3(0, 1, 0);
        mesh_.positions.push_back(p);
        mesh_.normals.push_back(g);
        return uint32_t(mesh_.positions.size() - 1);
    }

    // The vertex where the surface crosses the grid edge from point (i,j,k) along `axis`:
    // linear interpolation refined by a step of regula falsi on the field itself.
    uint32_t edge_vertex(int i, int j, int k, int axis) {
        const size_t in_slice = (size_t(i) + size_t(np_[0]) * size_t(j)) * 3 + size_t(axis);
        int32_t& slot =
            edge_vertex_[size_t(k % 2) * size_t(np_[0]) * size_t(np_[1]) * 3 + in_slice];
        if (slot >= 0) return uint32_t(slot);
        int d[3] = {0, 0, 0};
        d[axis] = 1;
        vec3 a = point(i, j, k), b = point(i + d[0], j + d[1], k + d[2]);
        float fa = values_[point_index(i, j, k)],
              fb = values_[point_index(i + d[0], j + d[1], k + d[2])];
        vec3 p = a;
        for (int step = 0; step < 2; ++step) {
            const float t = std::clamp(fa / (fa - fb), 0.0f, 1.0f);
            p = a + (b - a) * t;
            if (step == 1) break;
            const float fp = f_(p);
            if ((fp < 0.0f) == (fa < 0.0f)) {
                a = p;
                fa = fp;
            } else {
                b = p;
                fb = fp;
            }
        }
        slot = int32_t(add_vertex(p));
        return uint32_t(slot);
    }

    void triangle(uint32_t a, uint32_t b, uint32_t c) {
        // Loops run clockwise seen from outside (see cube()): emit them reversed.
        mesh_.indices.insert(mesh_.indices.end(), {a, c, b});
    }

    void cube(int i, int j, int k) {
        static const FaceTable faces;
        float v[8];
        bool inside[8];
        int inside_count = 0;
        size_t corner_point[8];
        for (int c = 0; c < 8; ++c) {
            corner_point[c] = point_index(i + bit(c, 0), j + bit(c, 1), k + bit(c, 2));
            v[c] = values_[corner_point[c]];
            inside[c] = v[c] < 0.0f;
            inside_count += inside[c];
        }
        if (inside_count == 0 || inside_count == 8) return;

        // Each face's crossings, in counter-clockwise order seen from outside, are exits (inside
        // -> outside) and entries; a segment runs from an exit to an entry with the inside on
        // its left. Every crossed edge is an exit on one of its faces and an entry on the
        // other, so following the segments traces closed loops.
        int next[24];
        std::fill(std::begin(next), std::end(next), -1);
        bool ambiguous = false;
        for (const auto& f : faces.corners) {
            int key[4], count = 0;
            bool exit[4];
            for (int m = 0; m < 4; ++m) {
                const int a = f[m], b = f[(m + 1) % 4];
                if (inside[a] == inside[b]) continue;
                key[count] = edge_key(a, b);
                exit[count] = inside[a];
                ++count;
            }
            if (count == 2) {
                if (exit[0])
                    next[key[0]] = key[1];
                else
                    next[key[1]] = key[0];
            } else if (count == 4) {
                ambiguous = true;
                // The insides join across the face when the corners' mean is negative; the
                // mean is summed in grid order so that both cubes sharing the face agree.
                size_t order[4] = {corner_point[f[0]], corner_point[f[1]], corner_point[f[2]],
                                   corner_point[f[3]]};
                std::sort(std::begin(order), std::end(order));
                const float mean = ((values_[order[0]] + values_[order[1]]) + values_[order[2]]) +
                                   values_[order[3]];
                const bool joined = mean < 0.0f;
                for (int m = 0; m < 4; ++m)
                    if (exit[m]) next[key[m]] = key[joined ? (m + 1) % 4 : (m + 3) % 4];
            }
        }

        bool visited[24] = {};
        for (int start = 0; start < 24; ++start) {
            if (next[start] < 0 || visited[start]) continue;
            int loop[12], n = 0;
            for (int e = start; !visited[e]; e = next[e]) {
                visited[e] = true;
                loop[n++] = e;
            }
            uint32_t id[12];
            for (int m = 0; m < n; ++m) {
                const int corner = loop[m] / 3, axis = loop[m] % 3;
                id[m] =
                    edge_vertex(i + bit(corner, 0), j + bit(corner, 1), k + bit(corner, 2), axis);
            }
            emit_loop(id, n, ambiguous);
        }
    }

    void emit_loop(const uint32_t* id, int n, bool ambiguous) {
        const auto& P = mesh_.positions;
        if (n == 3) {
            triangle(id[0], id[1], id[2]);
        } else if (ambiguous) {
            // A fan's diagonal could join two vertices of an ambiguous face that the
            // neighbouring cube also joins: a centre vertex keeps every edge to two triangles.
            vec3 c(0.0f);
            for (int m = 0; m < n; ++m) c += P[id[m]];
            c = c / float(n);
            const vec3 g = gradient(c) / (4 * grid_.cell * 0.25f);
            const float g2 = dot(g, g);
            if (g2 > 1e-12f) c = c - g * (f_(c) / g2);
            const uint32_t centre = add_vertex(c);
            for (int m = 0; m < n; ++m) triangle(centre, id[m], id[(m + 1) % n]);
        } else if (n == 4) {
            const vec3 d02 = P[id[2]] - P[id[0]], d13 = P[id[3]] - P[id[1]];
            if (dot(d02, d02) <= dot(d13, d13)) {
                triangle(id[0], id[1], id[2]);
                triangle(id[0], id[2], id[3]);
            } else {
                triangle(id[1], id[2], id[3]);
                triangle(id[1], id[3], id[0]);
            }
        } else {
            for (int m = 1; m + 1 < n; ++m) triangle(id[0], id[m], id[m + 1]);
        }
    }

    const std::function<float(const vec3&)>& f_;
    SdfGrid grid_;
    int n_[3], np_[3], nb_[3];
    std::vector<float> values_;
    std::vector<uint8_t> near_block_, sampled_;
    std::vector<int32_t> edge_vertex_;
    SdfMesh mesh_;
};

}  // namespace

SdfMesh polygonize_sdf(const std::function<float(const vec3&)>& field, const SdfGrid& grid) {
    return Mesher(field, grid).run();
}

}  // namespace tessera::scene
