// The defects of Debian's tinyobjloader (2.0.0~rc10) and tinygltf (2.7.0) that tools/scene
// guards against, pinned here by calling the libraries directly: when an upgrade fixes one,
// its test fails and says which guard can go.
//
// - tinyobjloader misreads some OBJ input silently, so load_obj checks every line first
//   (scene/obj_scan.h): that check is the smallest guard that catches these, since each one
//   comes out of tinyobjloader as a plausible value, not an error.
// - tinygltf's writer cannot write a camera without a far plane and throws on a name that is not
//   UTF-8, so save_glb writes GLB itself (docs/reliability.md).
#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <tiny_obj_loader.h>

#include <sstream>
#include <string>
#include <vector>

namespace {

struct ObjRead {
    bool ok = false;
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
};

ObjRead read_obj(const std::string& text, bool triangulate = false) {
    ObjRead r;
    std::istringstream in(text);
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    r.ok =
        tinyobj::LoadObj(&r.attrib, &r.shapes, &materials, &warn, &err, &in, nullptr, triangulate);
    return r;
}

const char* const kObjGuard =
    "tinyobjloader no longer shows this defect: scene/obj_scan.cpp may stop guarding it";

TEST(TinyobjloaderDefects, AnUnreadableNumberReadsAsZero) {
    const ObjRead r = read_obj("v nan 1e99999999999 inf\nv 0 0 0\nv 0 1 0\nf 1 2 3\n");
    ASSERT_TRUE(r.ok);
    ASSERT_GE(r.attrib.vertices.size(), 3u);
    EXPECT_EQ(r.attrib.vertices[0], 0.0f) << kObjGuard;
    EXPECT_EQ(r.attrib.vertices[1], 0.0f) << kObjGuard;
    EXPECT_EQ(r.attrib.vertices[2], 0.0f) << kObjGuard;
}

TEST(TinyobjloaderDefects, AFaceOfMoreThan255VerticesHasItsCountCutToAByte) {
    std::string text;
    for (int i = 0; i < 300; ++i) text += "v " + std::to_string(i) + " 0 0\n";
    text += "f";
    for (int i = 1; i <= 300; ++i) text += " " + std::to_string(i);
    text += "\n";
    const ObjRead r = read_obj(text);
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(r.shapes.size(), 1u);
    ASSERT_EQ(r.shapes[0].mesh.num_face_vertices.size(), 1u);
    EXPECT_EQ(int(r.shapes[0].mesh.num_face_vertices[0]), 300 % 256) << kObjGuard;
    EXPECT_EQ(r.shapes[0].mesh.indices.size(), 300u);
}

TEST(TinyobjloaderDefects, ARelativeIndexOneBeforeTheFirstVertexReadsAsAbsent) {
    // Three vertices: -4 is one before the first, and comes back as -1, "no vertex".
    const ObjRead r = read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-2 2/1 3/1\n");
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(r.shapes.size(), 1u);
    ASSERT_EQ(r.shapes[0].mesh.indices.size(), 3u);
    EXPECT_EQ(r.shapes[0].mesh.indices[0].texcoord_index, -1) << kObjGuard;
}

const char* const kGltfGuard =
    "tinygltf's writer no longer shows this defect: save_glb could use it (issue 15)";

std::string write_glb(const tinygltf::Model& model) {
    tinygltf::TinyGLTF writer;
    std::ostringstream out;
    EXPECT_TRUE(writer.WriteGltfSceneToStream(&model, out, false, true));
    return out.str();
}

tinygltf::Model one_node_model() {
    tinygltf::Model m;
    m.asset.version = "2.0";
    tinygltf::Node n;
    n.name = "node";
    m.nodes.push_back(n);
    tinygltf::Scene s;
    s.nodes = {0};
    m.scenes.push_back(s);
    m.defaultScene = 0;
    return m;
}

TEST(TinygltfWriterDefects, ACameraWithoutAFarPlaneGetsAFarPlaneOfZero) {
    tinygltf::Model m = one_node_model();
    tinygltf::Camera camera;
    camera.type = "perspective";
    camera.perspective.yfov = 0.8;
    camera.perspective.znear = 0.1;  // zfar 0: none, an infinite projection
    m.cameras.push_back(camera);
    m.nodes[0].camera = 0;
    const std::string glb = write_glb(m);
    // glTF says an absent zfar is infinite and a present one is greater than znear.
    EXPECT_NE(glb.find("\"zfar\":0.0"), std::string::npos) << kGltfGuard;
}

TEST(TinygltfWriterDefects, ANameThatIsNotUtf8Throws) {
    tinygltf::Model m = one_node_model();
    m.nodes[0].name = "caf\xe9";  // Latin-1, as an OBJ group name may be
    bool threw = false;
    try {
        (void)write_glb(m);
    } catch (const std::exception&) {
        threw = true;
    }
    EXPECT_TRUE(threw) << kGltfGuard;
}

}  // namespace
