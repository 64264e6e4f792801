// The node hierarchy of a glTF scene multiplied out into world matrices.
#pragma once

#include <vector>

#include "tessera/math/mat4.h"
#include "tessera/status.h"

namespace tinygltf {
class Model;
}

namespace tessera::scene::gltf {

struct VisitedNode {
    int node = 0;
    mat4 world = mat4::identity();
};

// The nodes of the scene to draw (model.defaultScene, else scene 0, else every node that is
// nobody's child, also when "scene" is set but there are no scenes), depth first in file order,
// each with world = parent world * local, where local is the node's matrix or T * R * S (a root's
// world is its local matrix exactly). Errors (bad_format, messages without the file name): a child
// or root index out of range, a node with two parents or on a cycle, a root listed twice or that is
// someone's child, a matrix / TRS of the wrong length, not finite or out of float range, a zero
// quaternion. Each node is visited at most once, so the walk is linear in the number of nodes.
Result<std::vector<VisitedNode>> walk_scene(const tinygltf::Model& model);

}  // namespace tessera::scene::gltf
