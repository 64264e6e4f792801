#include "scene/gltf_nodes.h"

#include <tiny_gltf.h>

#include <cmath>
#include <limits>
#include <string>

namespace tessera::scene::gltf {
namespace {

Status bad(const std::string& what) { return {ErrorCode::bad_format, what}; }

std::string node_name(size_t index) { return "node " + std::to_string(index); }

// Converting a double beyond the float range to float is undefined behaviour, so the range is
// checked first.
Result<float> to_float(double value, const std::string& what) {
    if (!std::isfinite(value)) return bad(what + " is not a finite number");
    if (std::fabs(value) > double(std::numeric_limits<float>::max()))
        return bad(what + " (" + std::to_string(value) + ") is out of the float range");
    return float(value);
}

Status read_floats(const std::vector<double>& values, size_t expected, const std::string& what,
                   float* out) {
    if (values.size() != expected)
        return bad(what + " has " + std::to_string(values.size()) + " numbers, not " +
                   std::to_string(expected));
    for (size_t i = 0; i < expected; ++i) {
        Result<float> f = to_float(values[i], what + "[" + std::to_string(i) + "]");
        if (!f.ok()) return f.status();
        out[i] = *f;
    }
    return Status::success();
}

// glTF rotation (x, y, z, w), normalised, as the upper 3x3 of a column-major matrix.
Status rotation_matrix(const std::vector<double>& q, const std::string& what, mat4& m) {
    float xyzw[4];
    if (Status s = read_floats(q, 4, what, xyzw); !s.ok()) return s;
    const double length = std::sqrt(double(xyzw[0]) * xyzw[0] + double(xyzw[1]) * xyzw[1] +
                                    double(xyzw[2]) * xyzw[2] + double(xyzw[3]) * xyzw[3]);
    if (!(length > 0.0) || !std::isfinite(length))
        return bad(what + " is the zero quaternion (or too close to it to normalise)");
    const double x = xyzw[0] / length, y = xyzw[1] / length, z = xyzw[2] / length,
                 w = xyzw[3] / length;
    m.col[0] = vec4(float(1 - 2 * (y * y + z * z)), float(2 * (x * y + z * w)),
                    float(2 * (x * z - y * w)), 0.0f);
    m.col[1] = vec4(float(2 * (x * y - z * w)), float(1 - 2 * (x * x + z * z)),
                    float(2 * (y * z + x * w)), 0.0f);
    m.col[2] = vec4(float(2 * (x * z + y * w)), float(2 * (y * z - x * w)),
                    float(1 - 2 * (x * x + y * y)), 0.0f);
    return Status::success();
}

Result<mat4> local_matrix(const tinygltf::Node& node, const std::string& where) {
    mat4 m = mat4::identity();
    if (!node.matrix.empty()) {
        float values[16];
        if (Status s = read_floats(node.matrix, 16, where + " matrix", values); !s.ok()) return s;
        for (int i = 0; i < 16; ++i) m.col[i / 4][i % 4] = values[i];  // both column-major
        return m;
    }
    if (!node.rotation.empty())
        if (Status s = rotation_matrix(node.rotation, where + " rotation", m); !s.ok()) return s;
    if (!node.scale.empty()) {
        float s[3];
        if (Status st = read_floats(node.scale, 3, where + " scale", s); !st.ok()) return st;
        for (int c = 0; c < 3; ++c) m.col[c] = m.col[c] * s[c];  // T * R * S: S scales columns
    }
    if (!node.translation.empty()) {
        float t[3];
        if (Status s = read_floats(node.translation, 3, where + " translation", t); !s.ok())
            return s;
        m.col[3] = vec4(t[0], t[1], t[2], 1.0f);
    }
    return m;
}

// parent[i]: the node that lists i as a child, or -1. glTF nodes form disjoint trees, so
// every node has at most one parent and none lies on a cycle; both are checked here because
// the walk relies on them to end.
Result<std::vector<int>> find_parents(const tinygltf::Model& model) {
    const size_t n = model.nodes.size();
    std::vector<int> parent(n, -1);
    for (size_t i = 0; i < n; ++i) {
        for (int child : model.nodes[i].children) {
            if (child < 0 || size_t(child) >= n)
                return bad(node_name(i) + " has child " + std::to_string(child) +
                           ", which does not exist (the file has " + std::to_string(n) + " nodes)");
            if (size_t(child) == i)
                return bad(node_name(i) + " is its own child (a cycle in the node hierarchy)");
            if (parent[size_t(child)] >= 0)
                return bad(node_name(size_t(child)) + " has two parents (nodes " +
                           std::to_string(parent[size_t(child)]) + " and " + std::to_string(i) +
                           "); glTF nodes must form trees");
            parent[size_t(child)] = int(i);
        }
    }
    return parent;
}

// With at most one parent per node, a node that no parentless node reaches is on a cycle or
// below one; following parents from it must come back to a node of the cycle.
Status check_acyclic(const tinygltf::Model& model, const std::vector<int>& parent) {
    const size_t n = model.nodes.size();
    std::vector<char> reached(n, 0);
    std::vector<int> stack;
    for (size_t i = 0; i < n; ++i)
        if (parent[i] < 0) stack.push_back(int(i));
    while (!stack.empty()) {
        const size_t node = size_t(stack.back());
        stack.pop_back();
        reached[node] = 1;
        for (int child : model.nodes[node].children) stack.push_back(child);
    }
    for (size_t i = 0; i < n; ++i) {
        if (reached[i]) continue;
        std::vector<char> seen(n, 0);
        size_t node = i;
        while (!seen[node]) {
            seen[node] = 1;
            node = size_t(parent[node]);
        }
        return bad(node_name(node) + " is its own ancestor (a cycle in the node hierarchy)");
    }
    return Status::success();
}

Result<std::vector<int>> scene_roots(const tinygltf::Model& model, const std::vector<int>& parent) {
    std::vector<int> roots;
    int scene = -1;
    // A "scene" without "scenes" is invalid but harmless (load_gltf warns): root nodes then.
    if (model.defaultScene >= 0 && !model.scenes.empty()) {
        if (size_t(model.defaultScene) >= model.scenes.size())
            return bad("the default scene " + std::to_string(model.defaultScene) +
                       " does not exist (the file has " + std::to_string(model.scenes.size()) +
                       " scenes)");
        scene = model.defaultScene;
    } else if (!model.scenes.empty()) {
        scene = 0;
    } else {
        for (size_t i = 0; i < parent.size(); ++i)
            if (parent[i] < 0) roots.push_back(int(i));
        return roots;
    }
    const std::string where = "scene " + std::to_string(scene);
    std::vector<char> listed(parent.size(), 0);
    for (int node : model.scenes[size_t(scene)].nodes) {
        if (node < 0 || size_t(node) >= parent.size())
            return bad(where + " lists node " + std::to_string(node) +
                       ", which does not exist (the file has " + std::to_string(parent.size()) +
                       " nodes)");
        if (parent[size_t(node)] >= 0)
            return bad(where + " lists " + node_name(size_t(node)) + ", which is a child of node " +
                       std::to_string(parent[size_t(node)]));
        if (listed[size_t(node)])
            return bad(where + " lists " + node_name(size_t(node)) + " twice");
        listed[size_t(node)] = 1;
        roots.push_back(node);
    }
    return roots;
}

}  // namespace

Result<std::vector<VisitedNode>> walk_scene(const tinygltf::Model& model) {
    Result<std::vector<int>> parent = find_parents(model);
    if (!parent.ok()) return parent.status();
    if (Status s = check_acyclic(model, *parent); !s.ok()) return s;
    Result<std::vector<int>> roots = scene_roots(model, *parent);
    if (!roots.ok()) return roots.status();

    struct Pending {
        int node;
        bool root;
        mat4 parent_world;
    };
    std::vector<Pending> stack;
    for (auto it = roots->rbegin(); it != roots->rend(); ++it)
        stack.push_back({*it, true, mat4::identity()});
    std::vector<VisitedNode> visited;
    while (!stack.empty()) {
        const Pending pending = stack.back();
        stack.pop_back();
        const tinygltf::Node& node = model.nodes[size_t(pending.node)];
        Result<mat4> local = local_matrix(node, node_name(size_t(pending.node)));
        if (!local.ok()) return local.status();
        // A root keeps its matrix bit for bit (identity * M would turn -0 into +0).
        const mat4 world = pending.root ? *local : pending.parent_world * *local;
        visited.push_back({pending.node, world});
        for (auto it = node.children.rbegin(); it != node.children.rend(); ++it)
            stack.push_back({*it, false, world});
    }
    return visited;
}

}  // namespace tessera::scene::gltf
