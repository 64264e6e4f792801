// tessera-render with hostile paths (issue 16): outputs that are devices, FIFOs, symbolic links,
// the scene's own files or each other; scenes and resources that are FIFOs, devices or
// directories; a stdout that cannot be written. A failed run changes no file. Device nodes and
// FIFOs are made in the scratch folder (mknod needs root; those cases skip without it).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_support.h"

namespace {

namespace fs = std::filesystem;
using cli_test::CommandResult;
using cli_test::run_command;

// Every run has a deadline, so a read that blocks fails the test instead of hanging it.
CommandResult run(const std::string& args) {
    return run_command("timeout 60 " + std::string(TESSERA_RENDER_PATH) + " " + args + " 2>&1");
}

fs::path scratch_dir(const std::string& name) {
    const fs::path dir = fs::path(TESSERA_TEST_TMPDIR) / "hostile" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

bool make_char_device(const fs::path& path, unsigned minor) {
    return ::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, minor)) == 0;
}

bool is_char_device(const fs::path& path) {
    struct stat st;
    return ::lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

// An OBJ triangle, its MTL and a texture beside it: the scene's own files.
void write_obj_scene(const fs::path& dir) {
    write_text(dir / "m.mtl", "newmtl A\nKd 1 0.5 0.25\n");
    write_text(dir / "scene.obj",
               "mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nusemtl A\nf 1 2 3\n");
}

const char* kSmall = " --size 16x16 --shadow-map 16 ";

TEST(RenderHostilePaths, OutputsThatAreTheScenesOwnFilesAreRefused) {
    const fs::path dir = scratch_dir("own_files");
    write_obj_scene(dir);
    const std::string obj = read_text(dir / "scene.obj"), mtl = read_text(dir / "m.mtl");
    for (const char* option : {"--out", "--stats", "--save-scene"}) {
        for (const char* victim : {"scene.obj", "m.mtl", "./scene.obj"}) {
            const CommandResult r =
                run((dir / "scene.obj").string() + kSmall + option + " " + (dir / victim).string());
            EXPECT_EQ(r.status, 1) << option << " " << victim << ": " << r.output;
            EXPECT_NE(r.output.find("a file of the scene"), std::string::npos) << r.output;
        }
    }
    EXPECT_EQ(read_text(dir / "scene.obj"), obj);
    EXPECT_EQ(read_text(dir / "m.mtl"), mtl);
}

TEST(RenderHostilePaths, TwoOutputsThatAreOneFileAreRefused) {
    const fs::path dir = scratch_dir("one_file");
    write_text(dir / "old.png", "old");
    const std::string png = (dir / "old.png").string(), twin = (dir / "." / "old.png").string();
    for (const std::string& args :
         {"--out " + png + " --stats " + twin, "--out " + png + " --save-scene " + twin,
          "--save-scene " + png + " --stats " + twin}) {
        const CommandResult r = run(kSmall + args);
        EXPECT_EQ(r.status, 1) << args << ": " << r.output;
        EXPECT_NE(r.output.find("is the same file as"), std::string::npos) << r.output;
    }
    EXPECT_EQ(read_text(dir / "old.png"), "old");
}

// When --stats cannot be written, the run fails and the PNG it would have replaced is as it was.
TEST(RenderHostilePaths, AFailedOutputLeavesEveryOtherOutputAlone) {
    const fs::path dir = scratch_dir("all_or_nothing");
    write_text(dir / "old.png", "old");
    const CommandResult r = run(std::string(kSmall) + "--out " + (dir / "old.png").string() +
                                " --stats " + (dir / "missing" / "stats.json").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_EQ(read_text(dir / "old.png"), "old");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(RenderHostilePaths, OutputDeviceIsWrittenThroughAndKept) {
    const fs::path dir = scratch_dir("device");
    if (!make_char_device(dir / "null", 3)) GTEST_SKIP() << "mknod needs root";
    const CommandResult r = run(std::string(kSmall) + "--out " + (dir / "null").string() +
                                " --stats " + (dir / "null2").string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(is_char_device(dir / "null"));
    ASSERT_TRUE(make_char_device(dir / "full", 7));
    const CommandResult full = run(std::string(kSmall) + "--out " + (dir / "full").string());
    EXPECT_EQ(full.status, 1) << full.output;
    EXPECT_NE(full.output.find("No space left on device"), std::string::npos) << full.output;
    EXPECT_TRUE(is_char_device(dir / "full"));
}

TEST(RenderHostilePaths, OutputThroughASymbolicLinkKeepsTheLink) {
    const fs::path dir = scratch_dir("symlink");
    fs::create_symlink("real.png", dir / "link.png");
    const CommandResult r = run(std::string(kSmall) + "--out " + (dir / "link.png").string());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::is_symlink(dir / "link.png"));
    EXPECT_TRUE(fs::is_regular_file(dir / "real.png"));
    EXPECT_FALSE(cli_test::load_png(dir / "real.png").empty());
}

// --stats prints its JSON on stdout; a stdout that cannot take it is a failed run.
TEST(RenderHostilePaths, AFailedWriteToStdoutIsExitOne) {
    const fs::path dir = scratch_dir("stdout");
    if (!make_char_device(dir / "full", 7)) GTEST_SKIP() << "mknod needs root";
    const CommandResult r =
        run_command("timeout 60 " + std::string(TESSERA_RENDER_PATH) + kSmall + "--stats " +
                    (dir / "stats.json").string() + " 2>&1 >" + (dir / "full").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write the statistics to standard output"), std::string::npos)
        << r.output;
}

TEST(RenderHostilePaths, NodesThatAreNotFilesAreRefusedWithoutWaiting) {
    const fs::path dir = scratch_dir("inputs");
    ASSERT_EQ(::mkfifo((dir / "fifo.gltf").c_str(), 0600), 0);
    CommandResult r = run((dir / "fifo.gltf").string() + kSmall);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("it is a FIFO, not a regular file"), std::string::npos) << r.output;

    // A glTF whose buffer URI is a FIFO, then a directory.
    ASSERT_EQ(::mkfifo((dir / "pipe.bin").c_str(), 0600), 0);
    fs::create_directory(dir / "dir.bin");
    for (const char* uri : {"pipe.bin", "dir.bin"}) {
        const fs::path gltf = dir / (std::string(uri) + ".gltf");
        write_text(gltf, std::string(R"({"asset": {"version": "2.0"},
          "buffers": [{"uri": ")") +
                             uri + R"(", "byteLength": 36}],
          "bufferViews": [{"buffer": 0, "byteLength": 36}],
          "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                         "min": [0, 0, 0], "max": [1, 1, 0]}],
          "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
          "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})");
        r = run(gltf.string() + kSmall);
        EXPECT_EQ(r.status, 1) << uri << ": " << r.output;
        const char* why = std::string(uri) == "pipe.bin" ? "it is a FIFO" : "it is a directory";
        EXPECT_NE(r.output.find(why), std::string::npos) << r.output;
        EXPECT_EQ(r.output.find("out of memory"), std::string::npos) << r.output;
    }

    // A scene that is a link to an endless device: refused at once.
    if (make_char_device(dir / "zero", 5)) {
        fs::create_symlink(dir / "zero", dir / "zero.glb");
        r = run((dir / "zero.glb").string() + kSmall);
        EXPECT_EQ(r.status, 1) << r.output;
        EXPECT_NE(r.output.find("it is a character device"), std::string::npos) << r.output;
    }
}

}  // namespace
