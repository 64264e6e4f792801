// save_glb: the file's structure as tinygltf itself reads it, and the exact round trip
// through load_gltf.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "gltf_writer.h"
#include "scene/scene_io.h"

namespace tessera::scene {
namespace {

using namespace gltf_test;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class V>
void expect_same_vectors(const std::vector<V>& got, const std::vector<V>& want, const char* what) {
    ASSERT_EQ(got.size(), want.size()) << what;
    for (size_t i = 0; i < got.size(); ++i)
        for (int c = 0; c < V::size; ++c)
            EXPECT_TRUE(same_bits(got[i][c], want[i][c]))
                << what << "[" << i << "][" << c << "]: " << got[i][c] << " vs " << want[i][c];
}

void expect_same_matrix(const mat4& got, const mat4& want, const char* what) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_TRUE(same_bits(got.col[c][r], want.col[c][r]))
                << what << " col " << c << " row " << r << ": " << got.col[c][r] << " vs "
                << want.col[c][r];
}

void expect_same_pixels(const ColorImage& got, const ColorImage& want) {
    ASSERT_EQ(got.width(), want.width());
    ASSERT_EQ(got.height(), want.height());
    for (int y = 0; y < want.height(); ++y)
        for (int x = 0; x < want.width(); ++x)
            EXPECT_EQ(got.at(x, y), want.at(x, y)) << x << "," << y;
}

mat4 matrix_from(const float (&m)[16]) {
    mat4 out;
    for (int i = 0; i < 16; ++i) out.col[i / 4][i % 4] = m[i];
    return out;
}

// Floats chosen to catch any loss: not exactly decimal, -0, tiny, huge, subnormal.
Scene make_test_scene() {
    Scene scene;
    SceneImage checker;
    checker.pixels = test_pixels(3, 2);
    checker.encoded = test_png(3, 2);
    checker.mime_type = "image/png";
    checker.name = "checker";
    scene.images.push_back(checker);
    SceneImage generated;  // pixels only: saved as a PNG of them
    generated.pixels = test_pixels(2, 4);
    generated.name = "generated";
    scene.images.push_back(generated);

    Material red;
    red.name = "red";
    red.base_color_factor = {0.1f, 0.25f, 1.0f / 3.0f, 0.75f};
    red.base_color_image = 0;
    red.wrap_u = Wrap::clamp_to_edge;
    red.wrap_v = Wrap::mirrored_repeat;
    red.double_sided = true;
    red.alpha_mode = AlphaMode::mask;
    red.alpha_cutoff = 0.3f;
    red.uv_transform = TextureTransform{{0.1f, -0.0f}, 1e-30f, {1.0f / 3.0f, -2.5f}};
    scene.materials.push_back(red);
    Material textured;
    textured.base_color_image = 1;
    textured.wrap_v = Wrap::clamp_to_edge;
    textured.alpha_mode = AlphaMode::blend;
    scene.materials.push_back(textured);
    Material plain;
    plain.name = "plain";
    plain.base_color_factor = {-0.0f, 1e-40f, 0.3f, 1.0f};
    scene.materials.push_back(plain);

    Primitive full;
    full.positions = {{0.1f, -0.0f, 3.4e38f}, {1e-30f, 2.0f, -7.25f}, {1e-40f, 0.7f, 1.0f / 7.0f}};
    full.normals = {{0, 0, 1}, {0.6f, 0.8f, 0}, {-0.0f, -1, 0}};
    full.uvs = {{0, 0}, {1.5f, -0.25f}, {0.333f, 1e-20f}};
    full.colors = {{1, 0, 0, 1}, {0.2f, 0.4f, 0.6f, 0.8f}, {0, 0, 0, 0}};
    full.indices = {0, 1, 2, 2, 1, 0};
    full.material = 0;
    Primitive bare;
    bare.positions = {{-1, -2, -3}, {4, 5, 6}, {7, 8, 9}, {1, 1, 1}};
    bare.indices = {0, 1, 2, 0, 2, 3};
    Mesh mesh0;
    mesh0.name = "full";
    mesh0.primitives = {full, bare};

    Primitive lit = bare;
    lit.normals = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5f, 0.5f, 0.70710678f}};
    lit.material = 1;
    lit.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    Primitive coloured = bare;
    coloured.colors = {
        {1, 1, 1, 1}, {0.5f, 0.5f, 0.5f, 0.5f}, {0.1f, 0.2f, 0.3f, 0.4f}, {0, 1, 0, 1}};
    coloured.material = 2;
    Mesh mesh1;
    mesh1.name = "two";
    mesh1.primitives = {lit, coloured};
    scene.meshes = {mesh0, mesh1};

    scene.instances.push_back({0, mat4::identity(), "identity"});
    const float awkward[16] = {0.1f, -0.0f, 0,    0,     0,    0.2f,    1e-30f, 0,
                               0,    0,     3.0f, -0.0f, 5.5f, -6.125f, 1e10f,  1};
    scene.instances.push_back({1, matrix_from(awkward), "awkward"});
    const float mirrored[16] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 2, 0, 0, 1};
    scene.instances.push_back({0, matrix_from(mirrored), ""});

    Camera camera;
    const float view[16] = {0.8f, 0, -0.6f, 0, 0, 1, 0, 0, 0.6f, 0, 0.8f, 0, 3.3f, 1.1f, 4.4f, 1};
    camera.world = matrix_from(view);
    camera.yfov_radians = 0.7f;
    camera.znear = 0.05f;
    camera.zfar = 123.456f;
    scene.camera = camera;
    return scene;
}

void expect_same_scene(const Scene& got, const Scene& want) {
    ASSERT_EQ(got.images.size(), want.images.size());
    for (size_t i = 0; i < want.images.size(); ++i) {
        expect_same_pixels(got.images[i].pixels, want.images[i].pixels);
        EXPECT_EQ(got.images[i].name, want.images[i].name);
        EXPECT_EQ(got.images[i].mime_type, "image/png");
        if (!want.images[i].encoded.empty()) {
            EXPECT_EQ(got.images[i].encoded, want.images[i].encoded);
        }
    }
    ASSERT_EQ(got.materials.size(), want.materials.size());
    for (size_t i = 0; i < want.materials.size(); ++i) {
        const Material &g = got.materials[i], &w = want.materials[i];
        EXPECT_EQ(g.name, w.name);
        expect_same_vectors(std::vector<vec4>{g.base_color_factor},
                            std::vector<vec4>{w.base_color_factor}, "baseColorFactor");
        EXPECT_EQ(g.base_color_image, w.base_color_image);
        EXPECT_EQ(g.wrap_u, w.wrap_u);
        EXPECT_EQ(g.wrap_v, w.wrap_v);
        EXPECT_EQ(g.double_sided, w.double_sided);
        EXPECT_EQ(g.alpha_mode, w.alpha_mode);
        EXPECT_TRUE(same_bits(g.alpha_cutoff, w.alpha_cutoff));
        ASSERT_EQ(g.uv_transform.has_value(), w.uv_transform.has_value());
        if (w.uv_transform) {
            const TextureTransform &gt = *g.uv_transform, &wt = *w.uv_transform;
            expect_same_vectors(std::vector<vec2>{gt.offset, gt.scale},
                                std::vector<vec2>{wt.offset, wt.scale}, "texture transform");
            EXPECT_TRUE(same_bits(gt.rotation, wt.rotation));
        }
    }
    ASSERT_EQ(got.meshes.size(), want.meshes.size());
    for (size_t m = 0; m < want.meshes.size(); ++m) {
        EXPECT_EQ(got.meshes[m].name, want.meshes[m].name);
        ASSERT_EQ(got.meshes[m].primitives.size(), want.meshes[m].primitives.size());
        for (size_t p = 0; p < want.meshes[m].primitives.size(); ++p) {
            const Primitive &g = got.meshes[m].primitives[p], &w = want.meshes[m].primitives[p];
            expect_same_vectors(g.positions, w.positions, "positions");
            expect_same_vectors(g.normals, w.normals, "normals");
            expect_same_vectors(g.uvs, w.uvs, "uvs");
            expect_same_vectors(g.colors, w.colors, "colors");
            EXPECT_EQ(g.indices, w.indices);
            EXPECT_EQ(g.material, w.material);
        }
    }
    ASSERT_EQ(got.instances.size(), want.instances.size());
    for (size_t i = 0; i < want.instances.size(); ++i) {
        EXPECT_EQ(got.instances[i].mesh, want.instances[i].mesh);
        EXPECT_EQ(got.instances[i].name, want.instances[i].name);
        expect_same_matrix(got.instances[i].world, want.instances[i].world, "instance");
    }
    ASSERT_EQ(got.camera.has_value(), want.camera.has_value());
    if (want.camera) {
        expect_same_matrix(got.camera->world, want.camera->world, "camera");
        EXPECT_TRUE(same_bits(got.camera->yfov_radians, want.camera->yfov_radians));
        EXPECT_TRUE(same_bits(got.camera->znear, want.camera->znear));
        ASSERT_EQ(got.camera->zfar.has_value(), want.camera->zfar.has_value());
        if (want.camera->zfar) {
            EXPECT_TRUE(same_bits(*got.camera->zfar, *want.camera->zfar));
        }
    }
}

TEST(GltfSave, RoundTripIsExact) {
    const fs::path dir = scratch_dir();
    const Scene scene = make_test_scene();
    ASSERT_TRUE(validate(scene).ok()) << validate(scene).message();
    const std::string path = (dir / "round.glb").string();
    const Status saved = save_glb(scene, path);
    ASSERT_TRUE(saved.ok()) << saved.message();
    const Result<Scene> loaded = load_gltf(path);
    ASSERT_TRUE(loaded.ok()) << loaded.status().message();
    EXPECT_TRUE(loaded->warnings.empty());
    expect_same_scene(*loaded, scene);

    // Saving what was loaded gives the same file again.
    const std::string again = (dir / "again.glb").string();
    ASSERT_TRUE(save_glb(*loaded, again).ok());
    EXPECT_EQ(read_bytes(again), read_bytes(path));
}

TEST(GltfSave, CameraWithoutFarPlaneAndEmptyScene) {
    const fs::path dir = scratch_dir();
    Scene scene;
    scene.camera = Camera{};
    ASSERT_TRUE(save_glb(scene, (dir / "cam.glb").string()).ok());
    const Result<Scene> loaded = load_gltf((dir / "cam.glb").string());
    ASSERT_TRUE(loaded.ok()) << loaded.status().message();
    expect_same_scene(*loaded, scene);

    ASSERT_TRUE(save_glb(Scene{}, (dir / "empty.glb").string()).ok());
    const Result<Scene> empty = load_gltf((dir / "empty.glb").string());
    ASSERT_TRUE(empty.ok()) << empty.status().message();
    EXPECT_TRUE(empty->meshes.empty());
    EXPECT_FALSE(empty->camera.has_value());
}

// The file as tinygltf reads it, independently of load_gltf.
TEST(GltfSave, FileStructureAsTinygltfReadsIt) {
    const fs::path dir = scratch_dir();
    const std::string path = (dir / "structure.glb").string();
    ASSERT_TRUE(save_glb(make_test_scene(), path).ok());
    const std::vector<uint8_t> bytes = read_bytes(path);
    ASSERT_GE(bytes.size(), 28u);
    EXPECT_EQ(std::memcmp(bytes.data(), "glTF", 4), 0);
    EXPECT_EQ(bytes.size() % 4, 0u);

    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
    EXPECT_TRUE(err.empty()) << err;  // also: no alignment complaints
    EXPECT_EQ(model.asset.version, "2.0");
    EXPECT_EQ(model.asset.generator, "tessera");
    EXPECT_EQ(model.defaultScene, 0);
    ASSERT_EQ(model.scenes.size(), 1u);
    EXPECT_EQ(model.scenes[0].nodes, (std::vector<int>{0, 1, 2, 3}));
    ASSERT_EQ(model.buffers.size(), 1u);
    EXPECT_TRUE(model.buffers[0].uri.empty());
    ASSERT_EQ(model.nodes.size(), 4u);
    EXPECT_TRUE(model.nodes[0].matrix.empty());  // identity: omitted
    EXPECT_EQ(model.nodes[1].matrix.size(), 16u);
    EXPECT_EQ(model.nodes[3].camera, 0);
    ASSERT_EQ(model.cameras.size(), 1u);
    EXPECT_EQ(model.cameras[0].type, "perspective");
    EXPECT_EQ(model.cameras[0].perspective.aspectRatio, 0.0);  // omitted
    EXPECT_EQ(model.cameras[0].perspective.yfov, double(0.7f));

    ASSERT_EQ(model.meshes.size(), 2u);
    const tinygltf::Primitive& full = model.meshes[0].primitives.at(0);
    EXPECT_EQ(full.mode, TINYGLTF_MODE_TRIANGLES);
    EXPECT_EQ(full.material, 0);
    EXPECT_EQ(model.meshes[0].primitives.at(1).material, -1);
    EXPECT_EQ(model.meshes[0].primitives.at(1).attributes.count("NORMAL"), 0u);
    const tinygltf::Accessor& position = model.accessors.at(size_t(full.attributes.at("POSITION")));
    EXPECT_EQ(position.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    EXPECT_EQ(position.type, TINYGLTF_TYPE_VEC3);
    EXPECT_EQ(position.minValues, (std::vector<double>{1e-40f, -0.0f, -7.25f}));
    EXPECT_EQ(position.maxValues, (std::vector<double>{0.1f, 2.0f, 3.4e38f}));
    const tinygltf::Accessor& colour = model.accessors.at(size_t(full.attributes.at("COLOR_0")));
    EXPECT_EQ(colour.type, TINYGLTF_TYPE_VEC4);
    EXPECT_EQ(colour.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    const tinygltf::Accessor& indices = model.accessors.at(size_t(full.indices));
    EXPECT_EQ(indices.type, TINYGLTF_TYPE_SCALAR);
    EXPECT_TRUE(indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT ||
                indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    for (const tinygltf::BufferView& view : model.bufferViews) EXPECT_EQ(view.byteOffset % 4, 0u);

    ASSERT_EQ(model.materials.size(), 3u);
    const tinygltf::Material& red = model.materials[0];
    EXPECT_EQ(red.pbrMetallicRoughness.metallicFactor, 0.0);
    EXPECT_EQ(red.pbrMetallicRoughness.roughnessFactor, 1.0);
    EXPECT_TRUE(red.doubleSided);
    EXPECT_FALSE(model.materials[1].doubleSided);
    EXPECT_EQ(model.materials[2].pbrMetallicRoughness.baseColorTexture.index, -1);
    const tinygltf::Texture& texture =
        model.textures.at(size_t(red.pbrMetallicRoughness.baseColorTexture.index));
    const tinygltf::Sampler& sampler = model.samplers.at(size_t(texture.sampler));
    EXPECT_EQ(sampler.wrapS, TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE);
    EXPECT_EQ(sampler.wrapT, TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT);
    ASSERT_EQ(model.images.size(), 2u);
    for (const tinygltf::Image& image : model.images) {
        EXPECT_GE(image.bufferView, 0);
        EXPECT_EQ(image.mimeType, "image/png");
    }
    // The kept PNG is stored byte for byte.
    const tinygltf::BufferView& view = model.bufferViews.at(size_t(model.images[0].bufferView));
    const std::vector<uint8_t> png = test_png(3, 2);
    ASSERT_EQ(view.byteLength, png.size());
    EXPECT_EQ(std::memcmp(model.buffers[0].data.data() + view.byteOffset, png.data(), png.size()),
              0);
}

TEST(GltfSave, InvalidUtf8NamesAreReplacedSoTheFileStillLoads) {
    const fs::path dir = scratch_dir();
    Scene scene = make_test_scene();
    scene.materials[2].name = "caf\xe9 \"quoted\" \\ tab\t";  // Latin-1 from an OBJ file
    const std::string path = (dir / "names.glb").string();
    ASSERT_TRUE(save_glb(scene, path).ok());
    const Result<Scene> loaded = load_gltf(path);
    ASSERT_TRUE(loaded.ok()) << loaded.status().message();
    EXPECT_EQ(loaded->materials.at(2).name, "caf\xef\xbf\xbd \"quoted\" \\ tab\t");
}

TEST(GltfSave, MeshesWithNothingToDrawAreLeftOut) {
    const fs::path dir = scratch_dir();
    Scene scene = make_test_scene();
    scene.meshes.push_back(Mesh{"empty", {Primitive{}}});
    scene.instances.push_back({2, mat4::identity(), "of the empty mesh"});
    const std::string path = (dir / "skip.glb").string();
    ASSERT_TRUE(save_glb(scene, path).ok());
    const Result<Scene> loaded = load_gltf(path);
    ASSERT_TRUE(loaded.ok()) << loaded.status().message();
    expect_same_scene(*loaded, make_test_scene());
}

TEST(GltfSave, BadPathIsAnIoErrorNamingIt) {
    const Status s = save_glb(make_test_scene(), "/nonexistent-dir/x.glb");
    EXPECT_EQ(s.code(), ErrorCode::io_error) << s.message();
    EXPECT_NE(s.message().find("/nonexistent-dir/x.glb"), std::string::npos) << s.message();
}

TEST(GltfSave, AFailedSaveLeavesAnExistingFileUntouched) {
    const fs::path dir = scratch_dir();
    const fs::path path = dir / "keep.glb";
    write_text(path, "the old contents");
    Scene invalid = make_test_scene();
    invalid.meshes[0].primitives[0].indices.push_back(99);  // out of range
    invalid.meshes[0].primitives[0].indices.push_back(0);
    invalid.meshes[0].primitives[0].indices.push_back(0);
    const Status s = save_glb(invalid, path.string());
    EXPECT_FALSE(s.ok());
    EXPECT_NE(s.message().find("keep.glb"), std::string::npos) << s.message();
    EXPECT_EQ(read_bytes(path), (std::vector<uint8_t>{'t', 'h', 'e', ' ', 'o', 'l', 'd', ' ', 'c',
                                                      'o', 'n', 't', 'e', 'n', 't', 's'}));

    // A directory in the way: the rename fails and the directory stays as it was.
    const fs::path in_the_way = dir / "dir.glb";
    fs::create_directories(in_the_way / "inside");
    const Status blocked = save_glb(make_test_scene(), in_the_way.string());
    EXPECT_EQ(blocked.code(), ErrorCode::io_error) << blocked.message();
    EXPECT_TRUE(fs::is_directory(in_the_way / "inside"));
}

TEST(GltfSave, AWriteFailureLeavesAnExistingFileUntouched) {
    const fs::path dir = scratch_dir();
    const fs::path path = dir / "keep.glb";
    write_text(path, "the old contents");
    if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
    ASSERT_EQ(::chmod(dir.c_str(), 0555), 0);
    const Status denied = save_glb(make_test_scene(), path.string());
    ::chmod(dir.c_str(), 0755);
    EXPECT_EQ(denied.code(), ErrorCode::io_error) << denied.message();
    EXPECT_EQ(read_bytes(path).size(), 16u);
}

}  // namespace
}  // namespace tessera::scene
