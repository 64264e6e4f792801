// Files a scene refers to stay inside the scene file's folder unless LoadOptions allows more:
// glTF buffer and image URIs, OBJ mtllib and MTL map_Kd. Each way out (.., absolute paths,
// URI schemes, percent-encoding, symbolic links, tinygltf's look in the current directory) is
// refused with a message naming the reference, and the same file loads with the permission;
// paths into subfolders, and '..' that stays inside, load without it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "gltf_writer.h"
#include "scene/scene_io.h"

namespace tessera::scene {
namespace {

using namespace gltf_test;

// A triangle whose buffer is "@URI@" (44 bytes: 3 x VEC3 float, u16 indices, padding), with an
// unused image "@IMAGE@" when given.
const char* kJson = R"({"asset": {"version": "2.0"},
  "buffers": [{"uri": "@URI@", "byteLength": 44}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                  {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]@IMAGES@})";

std::vector<uint8_t> triangle_bin() {
    Bin bin;
    bin.floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
    bin.u16s({0, 1, 2});
    bin.align4();
    return bin.bytes;
}

std::string gltf_json(const std::string& buffer_uri, const std::string& image_uri = "") {
    const std::string images =
        image_uri.empty() ? "" : R"(, "images": [{"uri": ")" + image_uri + R"("}])";
    return substitute(substitute(kJson, "URI", buffer_uri), "IMAGES", images);
}

// dir/outside.* lie outside dir/scene, where the scenes are; dir/scene/sub is inside.
struct Layout {
    fs::path dir = scratch_dir();
    fs::path scene = dir / "scene";

    Layout() {
        fs::create_directories(scene / "sub");
        write_bytes(dir / "outside.bin", triangle_bin());
        write_bytes(dir / "outside.png", test_png(2, 2));
        write_text(dir / "outside.mtl", "newmtl A\nKd 0.25 0.5 0.75\n");
        write_bytes(scene / "inside.bin", triangle_bin());
        write_bytes(scene / "sub" / "inside.bin", triangle_bin());
        write_bytes(scene / "inside.png", test_png(2, 2));
    }
};

Result<Scene> load_with(const fs::path& path, bool allow) {
    LoadOptions options;
    options.allow_outside_paths = allow;
    return load_scene(path.string(), options);
}

// Refused without the permission, naming `reference` and the option; loaded with it.
void expect_refused_unless_allowed(const fs::path& path, const std::string& reference,
                                   bool loads_when_allowed = true) {
    SCOPED_TRACE(path.filename().string() + " refers to " + reference);
    const Result<Scene> refused = load_with(path, false);
    ASSERT_FALSE(refused.ok()) << "loaded";
    const std::string& m = refused.status().message();
    EXPECT_EQ(m.rfind(path.string() + ": ", 0), 0u) << m;
    EXPECT_NE(m.find("'" + reference + "'"), std::string::npos) << m;
    EXPECT_NE(m.find("refused"), std::string::npos) << m;
    EXPECT_NE(m.find("--allow-outside-paths"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    // The default (no options) is the same refusal.
    const Result<Scene> by_default = load_scene(path.string());
    EXPECT_FALSE(by_default.ok());
    if (!loads_when_allowed) return;
    const Result<Scene> allowed = load_with(path, true);
    ASSERT_TRUE(allowed.ok()) << allowed.status().message();
    ASSERT_EQ(allowed->meshes.size(), 1u);
    EXPECT_EQ(allowed->meshes[0].primitives[0].indices.size(), 3u);
}

void expect_loads(const fs::path& path) {
    SCOPED_TRACE(path.filename().string());
    const Result<Scene> scene = load_with(path, false);
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    ASSERT_EQ(scene->meshes.size(), 1u);
    EXPECT_EQ(scene->meshes[0].primitives[0].indices.size(), 3u);
}

TEST(ResourcePaths, GltfBufferUrisThatLeaveTheFolderAreRefused) {
    const Layout l;
    const std::string outside = (l.dir / "outside.bin").string();
    struct Case {
        const char* file;
        std::string uri;
        // Absolute paths and schemes: with the permission tinygltf reads them as it always has,
        // as a path below the scene's folder (it joins the two), which is not there; they still
        // fail, but not as refused.
        bool loads_when_allowed = true;
    };
    const Case cases[] = {
        {"dotdot.gltf", "../outside.bin"},
        {"dotdot_after_sub.gltf", "sub/../../outside.bin"},
        {"dotdot_dot.gltf", "./sub/./../.././outside.bin"},
        {"percent_dots.gltf", "%2e%2e/outside.bin"},
        {"percent_upper.gltf", "%2E%2E%2Foutside.bin"},
        {"percent_slash.gltf", "sub%2f..%2f..%2foutside.bin"},
        {"absolute.gltf", outside, false},
        {"double_slash.gltf", "/" + outside, false},
        {"percent_absolute.gltf", "%2f" + outside.substr(1), false},
        {"file_uri.gltf", "file://" + outside, false},
        {"file_uri_short.gltf", "file:" + outside, false},
        {"file_uri_upper.gltf", "FILE:///etc/passwd", false},
        {"https.gltf", "https://example.com/x.bin", false},
        {"drive.gltf", "C:/x.bin", false},
        {"text_data_uri.gltf", "data:text/plain,abc", false},
    };
    for (const Case& c : cases) {
        write_text(l.scene / c.file, gltf_json(c.uri));
        expect_refused_unless_allowed(l.scene / c.file, c.uri, c.loads_when_allowed);
        if (c.loads_when_allowed) continue;
        const Result<Scene> allowed = load_with(l.scene / c.file, true);
        EXPECT_FALSE(allowed.ok()) << c.uri;
        EXPECT_EQ(allowed.status().message().find("refused"), std::string::npos)
            << allowed.status().message();
    }
}

TEST(ResourcePaths, GltfPathsInsideTheFolderLoad) {
    const Layout l;
    for (const std::string uri :
         {"inside.bin", "./inside.bin", "sub/inside.bin", "sub/../inside.bin", "sub//inside.bin",
          "sub/%69nside.bin", "sub%2finside.bin"}) {
        write_text(l.scene / "ok.gltf", gltf_json(uri));
        SCOPED_TRACE(uri);
        expect_loads(l.scene / "ok.gltf");
    }
    // A scene in a subfolder may not climb to its parent, though that is inside `scene`.
    write_text(l.scene / "sub" / "up.gltf", gltf_json("../inside.bin"));
    expect_refused_unless_allowed(l.scene / "sub" / "up.gltf", "../inside.bin");
    // data: URIs are read from memory.
    write_text(l.scene / "data.gltf", gltf_json(data_uri(triangle_bin())));
    expect_loads(l.scene / "data.gltf");
}

TEST(ResourcePaths, GltfImageUrisAreCheckedLikeBuffers) {
    // Also an unused image: tinygltf reads every image file.
    const Layout l;
    write_text(l.scene / "image_out.gltf", gltf_json("inside.bin", "../outside.png"));
    expect_refused_unless_allowed(l.scene / "image_out.gltf", "../outside.png");
    const std::string absolute = (l.dir / "outside.png").string();
    write_text(l.scene / "image_abs.gltf", gltf_json("inside.bin", absolute));
    expect_refused_unless_allowed(l.scene / "image_abs.gltf", absolute);
    write_text(l.scene / "image_in.gltf", gltf_json("inside.bin", "inside.png"));
    expect_loads(l.scene / "image_in.gltf");
}

TEST(ResourcePaths, GlbExternalBufferIsCheckedToo) {
    const Layout l;
    write_bytes(l.scene / "external.glb", make_glb(gltf_json("../outside.bin"), {}));
    expect_refused_unless_allowed(l.scene / "external.glb", "../outside.bin");
}

TEST(ResourcePaths, SymbolicLinksOutOfTheFolderAreRefused) {
    const Layout l;
    fs::create_symlink(l.dir / "outside.bin", l.scene / "link.bin");
    fs::create_directory_symlink(l.dir, l.scene / "linkdir");
    fs::create_symlink(l.scene / "inside.bin", l.scene / "inner_link.bin");
    write_text(l.scene / "file_link.gltf", gltf_json("link.bin"));
    expect_refused_unless_allowed(l.scene / "file_link.gltf", "link.bin");
    write_text(l.scene / "dir_link.gltf", gltf_json("linkdir/outside.bin"));
    expect_refused_unless_allowed(l.scene / "dir_link.gltf", "linkdir/outside.bin");
    // '..' after a linked folder: lexically inside, but the link's parent is outside.
    write_text(l.scene / "dir_link_up.gltf", gltf_json("linkdir/scene/../outside.bin"));
    expect_refused_unless_allowed(l.scene / "dir_link_up.gltf", "linkdir/scene/../outside.bin");
    // A link that stays inside is fine, and so is a scene folder reached through a link.
    write_text(l.scene / "inner_link.gltf", gltf_json("inner_link.bin"));
    expect_loads(l.scene / "inner_link.gltf");
    fs::create_directory_symlink(l.scene, l.dir / "scene_link");
    expect_loads(l.dir / "scene_link" / "inner_link.gltf");
}

TEST(ResourcePaths, TinygltfDoesNotFallBackToTheCurrentDirectory) {
    // tinygltf looks for a file it cannot find next to the scene in the current directory.
    const Layout l;
    fs::create_directories(l.dir / "cwd");
    write_bytes(l.dir / "cwd" / "only_here.bin", triangle_bin());
    write_text(l.scene / "cwd.gltf", gltf_json("only_here.bin"));
    const fs::path old = fs::current_path();
    fs::current_path(l.dir / "cwd");
    const Result<Scene> scene = load_with(l.scene / "cwd.gltf", false);
    const Result<Scene> allowed = load_with(l.scene / "cwd.gltf", true);
    fs::current_path(old);
    ASSERT_FALSE(scene.ok());
    EXPECT_NE(scene.status().message().find("only_here.bin"), std::string::npos)
        << scene.status().message();
    EXPECT_TRUE(allowed.ok()) << "tinygltf's own lookup, allowed";
}

// ---- OBJ and MTL ------------------------------------------------------------------------

const std::string kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n";

std::string obj_with(const std::string& mtllib) {
    return "mtllib " + mtllib + "\n" + kTri + "usemtl A\nf 1/1 2/1 3/1\n";
}

TEST(ResourcePaths, ObjMaterialLibrariesOutsideAreRefused) {
    const Layout l;
    const std::string absolute = (l.dir / "outside.mtl").string();
    struct Case {
        const char* file;
        std::string mtllib;
        std::string shown;  // as the message quotes it (backslashes read as '/')
    };
    for (const Case& c :
         {Case{"dotdot.obj", "../outside.mtl", "../outside.mtl"},
          Case{"dotdot_after_sub.obj", "sub/../../outside.mtl", "sub/../../outside.mtl"},
          Case{"backslashes.obj", "sub\\..\\..\\outside.mtl", "sub/../../outside.mtl"},
          Case{"absolute.obj", absolute, absolute}}) {
        write_text(l.scene / c.file, obj_with(c.mtllib));
        expect_refused_unless_allowed(l.scene / c.file, c.shown);
        // With the permission the library is read: its Kd is the material's colour.
        const Result<Scene> allowed = load_with(l.scene / c.file, true);
        ASSERT_TRUE(allowed.ok());
        ASSERT_EQ(allowed->materials.size(), 1u);
        const vec4 kd = allowed->materials[0].base_color_factor;
        EXPECT_EQ(kd.x, 0.25f);
        EXPECT_EQ(kd.y, 0.5f);
        EXPECT_EQ(kd.z, 0.75f);
    }
    for (const std::string& mtllib : std::vector<std::string>{"file://" + absolute, "C:/x.mtl"}) {
        write_text(l.scene / "scheme.obj", obj_with(mtllib));
        expect_refused_unless_allowed(l.scene / "scheme.obj", mtllib);
    }
    fs::create_symlink(l.dir / "outside.mtl", l.scene / "link.mtl");
    write_text(l.scene / "link.obj", obj_with("link.mtl"));
    expect_refused_unless_allowed(l.scene / "link.obj", "link.mtl");
}

TEST(ResourcePaths, MtlTextureMapsOutsideAreRefused) {
    const Layout l;
    const std::string absolute = (l.dir / "outside.png").string();
    write_text(l.scene / "m.obj", obj_with("sub/m.mtl"));
    fs::create_symlink(l.dir / "outside.png", l.scene / "link.png");
    // The MTL is in sub/: '..' once is still in the OBJ's folder, twice is not.
    for (const std::string& map :
         std::vector<std::string>{"../../outside.png", absolute, "..\\..\\outside.png",
                                  "file://" + absolute, "../link.png"}) {
        write_text(l.scene / "sub" / "m.mtl", "newmtl A\nmap_Kd " + map + "\n");
        const std::string written = map.find('\\') == std::string::npos ? map : "../../outside.png";
        expect_refused_unless_allowed(l.scene / "m.obj", written, map.rfind("file:", 0) != 0);
    }
    for (const std::string map : {"../inside.png", "../sub/../inside.png"}) {
        write_text(l.scene / "sub" / "m.mtl", "newmtl A\nmap_Kd " + map + "\n");
        SCOPED_TRACE(map);
        const Result<Scene> scene = load_with(l.scene / "m.obj", false);
        ASSERT_TRUE(scene.ok()) << scene.status().message();
        ASSERT_EQ(scene->images.size(), 1u);
        EXPECT_EQ(scene->images[0].encoded, read_bytes(l.scene / "inside.png"));
    }
}

}  // namespace
}  // namespace tessera::scene
