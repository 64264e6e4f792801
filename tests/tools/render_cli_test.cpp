// tessera-render as a user runs it: options, exit statuses, the PNG, --stats, --save-scene and
// scene files written here, end to end.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_support.h"
#include "tessera/io/image_io.h"

namespace {

namespace fs = std::filesystem;
using cli_test::CommandResult;
using cli_test::count_differences;
using cli_test::run_command;
const auto load = cli_test::load_png;

CommandResult run(const std::string& args) {
    return run_command(std::string(TESSERA_RENDER_PATH) + " " + args + " 2>&1");
}

// Only stdout.
CommandResult run_stdout(const std::string& args) {
    return run_command(std::string(TESSERA_RENDER_PATH) + " " + args + " 2>/dev/null");
}

fs::path scratch(const std::string& name) { return cli_test::scratch_path("cli", name); }

void write_text(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

TEST(RenderCli, WritesTheDemoAtTheAskedSize) {
    const std::string out = scratch("demo_small.png").string();
    const CommandResult r = run("--size 96x54 --shadow-map 128 --frames 3 --out " + out);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("wrote " + out), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("median"), std::string::npos) << r.output;
    const tessera::ColorImage image = load(out);
    EXPECT_EQ(image.width(), 96);
    EXPECT_EQ(image.height(), 54);
    // Not just the background: the scene is in the picture.
    int bright = 0;
    for (const tessera::Rgba8& p : image.pixels()) bright += p.r > 100;
    EXPECT_GT(bright, 96 * 54 / 10);
}

// --msaa 4: the demo's picture, antialiased: the same size, and different from --msaa 1 only
// along edges (most pixels equal).
TEST(RenderCli, MsaaFourWritesTheResolvedPicture) {
    const std::string one = scratch("demo_msaa1.png").string();
    const std::string four = scratch("demo_msaa4.png").string();
    ASSERT_EQ(run("--size 96x54 --shadow-map 128 --msaa 1 --out " + one).status, 0);
    const CommandResult r = run("--size 96x54 --shadow-map 128 --msaa 4 --out " + four);
    ASSERT_EQ(r.status, 0) << r.output;
    const tessera::ColorImage a = load(one), b = load(four);
    ASSERT_EQ(b.width(), 96);
    ASSERT_EQ(b.height(), 54);
    int differ = 0;
    for (size_t i = 0; i < a.pixels().size(); ++i) differ += a.pixels()[i] != b.pixels()[i];
    EXPECT_GT(differ, 20);
    EXPECT_LT(differ, 96 * 54 / 2);
}

TEST(RenderCli, HelpListsEveryOptionOfTheContract) {
    const CommandResult r = run("--help");
    ASSERT_EQ(r.status, 0);
    for (const char* option :
         {"--size",      "--out",     "--eye",       "--target",     "--up",         "--fov",
          "--near",      "--far",     "--shading",   "--light-dir",  "--shadow-map", "--background",
          "--cull",      "--filter",  "--threads",   "--frames",     "--save-scene", "--stats",
          "--png-level", "1920x1080", "--turntable", "-0.4,-1,-0.3", "0.1,0.1,0.12", "trilinear",
          "1024",        "--msaa"})
        EXPECT_NE(r.output.find(option), std::string::npos) << option;
}

TEST(RenderCli, BadOptionsAreUsageErrors) {
    for (const char* args : {"--size 0x10",
                             "--size 10",
                             "--size 10x",
                             "--frames -1",
                             "--frames 0",
                             "--bogus",
                             "--shadow-map 99999",
                             "--msaa 2",
                             "--msaa 0",
                             "--out",
                             "--eye 1,2",
                             "--eye 1,2,x",
                             "--fov 0",
                             "--fov 180",
                             "--near -1",
                             "--near 2 --far 1",
                             "--shading shiny",
                             "--cull front",
                             "--filter cubic",
                             "--light-dir 0,0,0",
                             "--background 2,0,0",
                             "--threads 0",
                             "--up 0,0,0",
                             "a.obj b.obj",
                             "--eye nan,0,0"}) {
        const CommandResult r = run(args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.output;
        EXPECT_NE(r.output.find("tessera-render:"), std::string::npos) << args;
    }
}

// The message says what is wrong: an unknown option last on the line is unknown (it used to be
// "needs a value"), a known one there needs its value, and an empty scene name is refused (it
// used to render the demo).
TEST(RenderCli, UsageMessagesNameTheRealMistake) {
    struct Case {
        const char* args;
        const char* message;
    };
    for (const Case& c : {Case{"--size 8x8 --bogus", "unknown option '--bogus'"},
                          Case{"--bogus --size 8x8", "unknown option '--bogus'"},
                          Case{"--size 8x8 --eye", "--eye needs a value"},
                          Case{"--size 8x8 ''", "the scene file name is empty"},
                          Case{"--size 8x8 -- ''", "the scene file name is empty"}}) {
        const CommandResult r = run(c.args);
        EXPECT_EQ(r.status, 2) << c.args << ": " << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << ": " << r.output;
    }
}

TEST(RenderCli, UnwritableOutputIsAnErrorNotACrash) {
    const CommandResult r = run("--size 16x16 --out /nonexistent-dir/x.png");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("/nonexistent-dir/x.png"), std::string::npos) << r.output;
}

TEST(RenderCli, StatsAreWrittenAndPrintedAsOneJsonLine) {
    const fs::path stats = scratch("stats.json");
    const CommandResult r =
        run_stdout("--size 64x36 --shadow-map 64 --frames 4 --threads 2 --stats " + stats.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string file = read_text(stats);
    EXPECT_EQ(r.output, file);  // stdout holds nothing but the JSON line
    ASSERT_FALSE(file.empty());
    EXPECT_EQ(file.find('\n'), file.size() - 1);
    for (const char* field :
         {"\"frames\":4", "\"frame_ms_median\":", "\"frame_ms_min\":", "\"frames_per_second\":",
          "\"triangles_in\":", "\"threads\":2", "\"width\":64", "\"height\":36",
          "\"stage_ms_median\":", "\"vertex_cache_hit_rate\":", "\"triangles_culled\":",
          "\"triangles_clipped\":", "\"fragments_shaded\":"})
        EXPECT_NE(file.find(field), std::string::npos) << field << " in " << file;
}

// A scene whose file name is not UTF-8 (Latin-1 "caf\xe9.obj") still gets JSON stats a strict
// parser accepts: the name's bad byte is written as U+FFFD (it used to be copied raw).
TEST(RenderCli, StatsAreJsonWhateverBytesTheSceneNameHolds) {
    const fs::path obj = scratch("caf\xe9.obj"), stats = scratch("latin1_stats.json");
    write_text(obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const CommandResult r =
        run_stdout("'" + obj.string() + "' --size 16x16 --stats " + stats.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string file = read_text(stats);
    EXPECT_NE(file.find("caf\\ufffd.obj\""), std::string::npos) << file;
    for (char c : file) EXPECT_LT(uint8_t(c), 0x80u) << "a raw non-ASCII byte in " << file;
}

// --png-level changes the file, never the picture; a level outside 0-9 is a usage error.
TEST(RenderCli, PngLevelChangesTheFileNotThePicture) {
    const fs::path stored = scratch("level0.png"), smallest = scratch("level9.png"),
                   usual = scratch("level_default.png");
    const std::string common = " --size 96x54 --shadow-map 128 --out ";
    ASSERT_EQ(run("--png-level 0" + common + stored.string()).status, 0);
    ASSERT_EQ(run("--png-level=9" + common + smallest.string()).status, 0);
    ASSERT_EQ(run(common + usual.string()).status, 0);
    EXPECT_EQ(count_differences(load(stored), load(smallest)), 0);
    EXPECT_EQ(count_differences(load(stored), load(usual)), 0);
    EXPECT_GT(fs::file_size(stored), fs::file_size(usual));
    EXPECT_GE(fs::file_size(usual), fs::file_size(smallest));
    for (const char* bad : {"--png-level 10", "--png-level -1", "--png-level fast"}) {
        const CommandResult r = run(std::string(bad) + common + scratch("bad_level.png").string());
        EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
        EXPECT_NE(r.output.find("--png-level"), std::string::npos) << r.output;
    }
}

TEST(RenderCli, SavedDemoSceneRendersTheSameImage) {
    const fs::path glb = scratch("demo.glb"), direct = scratch("direct.png"),
                   reloaded = scratch("reloaded.png");
    const std::string common = " --size 160x90 --shadow-map 256 --out ";
    ASSERT_EQ(run("--save-scene " + glb.string() + common + direct.string()).status, 0);
    const CommandResult r = run(glb.string() + common + reloaded.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(count_differences(load(direct), load(reloaded)), 0);
}

// A red triangle in a glTF file with embedded buffers: it covers the image's lower-left half,
// seen by an explicit camera (gluPerspective with fov 90 at distance 1 maps [-1, 1]^2 to the
// whole image).
TEST(RenderCli, RendersAGltfFile) {
    // Positions (-1,-1,0), (1,-1,0), (-1,1,0) as little-endian floats, base64.
    const fs::path gltf = scratch("triangle.gltf"), png = scratch("triangle.png");
    write_text(gltf, R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
      "nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}],
      "materials":[{"pbrMetallicRoughness":{"baseColorFactor":[1,0,0,1]}}],
      "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",
                    "min":[-1,-1,0],"max":[1,1,0]}],
      "bufferViews":[{"buffer":0,"byteLength":36}],
      "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AACAvwAAgL8AAAAAAACAPwAAgL8AAAAAAACAvwAAgD8AAAAA"}]})");
    const CommandResult r = run(gltf.string() +
                                " --size 32x32 --shading unlit --eye 0,0,1 --target 0,0,0 "
                                "--fov 90 --near 0.5 --far 2 --out " +
                                png.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const tessera::ColorImage image = load(png);
    int wrong = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            // Inside when the pixel centre is below the diagonal from top-left to
            // bottom-right... of the lower-left half: x + 0.5 < y + 0.5 (row 0 on top).
            const bool inside = x < y;
            const bool on_diagonal = x == y;  // centre exactly on the edge: fill rule decides
            if (on_diagonal) continue;
            const tessera::Rgba8 p = image.at(x, y);
            wrong += inside ? !(p.r == 255 && p.g == 0 && p.b == 0) : p.r == 255;
        }
    EXPECT_EQ(wrong, 0);
}

TEST(RenderCli, RendersAnObjFileWithItsMaterial) {
    const fs::path obj = scratch("quad.obj"), mtl = scratch("quad.mtl"), png = scratch("quad.png");
    write_text(mtl, "newmtl green\nKd 0 1 0\n");
    write_text(obj,
               "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nusemtl green\n"
               "f 1 2 3 4\n");
    const CommandResult r = run(obj.string() +
                                " --size 16x16 --shading unlit --eye 0,0,1 --fov 90 --near 0.5 "
                                "--far 2 --out " +
                                png.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const tessera::ColorImage image = load(png);
    int green = 0;
    for (const tessera::Rgba8& p : image.pixels()) green += p.r == 0 && p.g == 255 && p.b == 0;
    EXPECT_EQ(green, 16 * 16);
}

TEST(RenderCli, BrokenScenesAreErrorsThatNameTheFile) {
    const fs::path missing = scratch("missing.gltf");
    const fs::path garbage = scratch("garbage.glb");
    write_text(garbage, std::string("glTF\x02\0\0\0\xff\xff\xff\x7f", 12) + "junk");
    const fs::path bad_index = scratch("bad_index.obj");
    write_text(bad_index, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    const fs::path unknown = scratch("scene.xyz");
    write_text(unknown, "hello");
    for (const fs::path& p : {missing, garbage, bad_index, unknown}) {
        const CommandResult r = run(p.string() + " --size 8x8");
        EXPECT_EQ(r.status, 1) << p << ": " << r.output;
        EXPECT_NE(r.output.find(p.string()), std::string::npos) << r.output;
    }
}

// Two boxes of different colours, the small one off to +x: no view of the pair looks like
// another. Bounds (-1,-1,-1)..(3,1,1): centre (1,0,0), radius sqrt(24)/2.
fs::path write_two_boxes(const std::string& name) {
    const fs::path obj = scratch(name + ".obj"), mtl = scratch(name + ".mtl");
    write_text(mtl, "newmtl red\nKd 0.9 0.1 0.1\nnewmtl blue\nKd 0.1 0.2 0.9\n");
    std::string text = "mtllib " + name + ".mtl\n";
    const auto box = [&](float x0, float y0, float z0, float x1, float y1, float z1, int first) {
        for (int i = 0; i < 8; ++i)
            text += "v " + std::to_string(i & 1 ? x1 : x0) + " " + std::to_string(i & 2 ? y1 : y0) +
                    " " + std::to_string(i & 4 ? z1 : z0) + "\n";
        const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                 {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
        for (const auto& f : faces)
            text += "f " + std::to_string(first + f[0]) + " " + std::to_string(first + f[1]) + " " +
                    std::to_string(first + f[2]) + " " + std::to_string(first + f[3]) + "\n";
    };
    text += "usemtl red\n";
    box(-1, -1, -1, 1, 1, 1, 1);
    text += "usemtl blue\n";
    box(2, -1, -0.5f, 3, 0, 0.5f, 9);
    write_text(obj, text);
    return obj;
}

// Pixels where some channel differs by more than `levels`.
int count_far_differences(const tessera::ColorImage& a, const tessera::ColorImage& b, int levels) {
    int n = 0;
    for (size_t i = 0; i < a.pixels().size(); ++i) {
        const tessera::Rgba8 p = a.pixels()[i], q = b.pixels()[i];
        n += std::abs(p.r - q.r) > levels || std::abs(p.g - q.g) > levels ||
             std::abs(p.b - q.b) > levels;
    }
    return n;
}

// The three numbers of "eyes":[[x,y,z],...] in the --stats JSON, view by view.
std::vector<std::array<double, 3>> stats_eyes(const std::string& json) {
    std::vector<std::array<double, 3>> eyes;
    size_t at = json.find("\"eyes\":[");
    if (at == std::string::npos) return eyes;
    at += 8;
    while (json[at] == '[' || json[at] == ',') {
        if (json[at] == ',') ++at;
        if (json[at] != '[') break;
        std::array<double, 3> e{};
        const char* p = json.c_str() + at + 1;
        char* end = nullptr;
        for (double& c : e) {
            c = std::strtod(p, &end);
            p = end + 1;  // past the comma, or the closing bracket
        }
        eyes.push_back(e);
        at = size_t(p - json.c_str());
    }
    return eyes;
}

// --turntable 4: the views are the contract's camera orbited by 0, 90, 180 and 270 degrees about
// the vertical axis through the bounds' centre. The expected eyes are computed here from the
// contract's automatic camera; each view must match a plain run with that eye (up to the
// rounding of the two ways of making the view matrix), and view 0 the plain run exactly.
TEST(RenderCli, TurntableViewsOrbitTheScene) {
    const fs::path scene = write_two_boxes("turntable");
    const fs::path stats = scratch("turntable.json");
    const std::string pattern =
        (scratch("turntable_x").parent_path() / "turntable_%02d.png").string();
    const std::string common = scene.string() + " --size 96x64 --shading unlit";
    const CommandResult r =
        run_stdout(common + " --turntable 4 --out " + pattern + " --stats " + stats.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("\"turntable\":{\"views\":4"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("\"views_per_second\":"), std::string::npos) << r.output;

    const double pi = 3.14159265358979323846;
    const double cx = 1.0, cy = 0.0, cz = 0.0, radius = std::sqrt(24.0) / 2.0;
    const double dist = 1.1 * radius / std::sin(45.0 * pi / 180.0 * 0.5);
    const double n = std::sqrt(0.4 * 0.4 + 0.3 * 0.3 + 1.0);
    const double ex = 0.4 / n * dist, ey = 0.3 / n * dist, ez = 1.0 / n * dist;  // eye - centre
    const std::vector<std::array<double, 3>> eyes = stats_eyes(read_text(stats));
    ASSERT_EQ(eyes.size(), 4u) << read_text(stats);
    for (int k = 0; k < 4; ++k) {
        // Counter-clockwise seen from above: +x turns towards -z.
        const double a = 2.0 * pi * k / 4.0;
        const std::array<double, 3> expected = {cx + ex * std::cos(a) + ez * std::sin(a), cy + ey,
                                                cz - ex * std::sin(a) + ez * std::cos(a)};
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(eyes[size_t(k)][size_t(i)], expected[size_t(i)], 1e-4 * dist)
                << "view " << k << " axis " << i;

        const fs::path view =
            scratch("turntable_x").parent_path() / ("turntable_0" + std::to_string(k) + ".png");
        ASSERT_TRUE(fs::exists(view)) << view;
        const tessera::ColorImage turned = load(view);
        char eye[128];
        std::snprintf(eye, sizeof eye, "%.7f,%.7f,%.7f", expected[0], expected[1], expected[2]);
        const fs::path plain = scratch("turntable_plain.png");
        ASSERT_EQ(run(common + " --eye " + eye + " --target 1,0,0 --out " + plain.string()).status,
                  0);
        const tessera::ColorImage direct = load(plain);
        ASSERT_EQ(count_differences(turned, direct) >= 0, true);
        EXPECT_LE(count_far_differences(turned, direct, 2), 96 * 64 / 100) << "view " << k;
    }
    // View 0 is the contract's own picture, bit for bit; the half turn is another picture.
    const fs::path plain = scratch("turntable_start.png");
    ASSERT_EQ(run(common + " --out " + plain.string()).status, 0);
    const fs::path dir = scratch("turntable_x").parent_path();
    EXPECT_EQ(count_differences(load(dir / "turntable_00.png"), load(plain)), 0);
    EXPECT_GT(
        count_far_differences(load(dir / "turntable_00.png"), load(dir / "turntable_02.png"), 8),
        96 * 64 / 10);
}

TEST(RenderCli, TurntableNeedsANumberedOutAndOneFrame) {
    for (const char* args : {"--turntable 0", "--turntable 3 --out views.png",
                             "--turntable 3 --out v%d_%d.png", "--turntable 3 --out v%s.png",
                             "--turntable 3 --out v%010d.png", "--turntable 3 --frames 2"}) {
        const CommandResult r = run(std::string("--size 8x8 ") + args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.output;
    }
    // %% is a percent sign, %d the number.
    const fs::path dir = scratch("pct_x").parent_path();
    const CommandResult r =
        run("--size 8x8 --shadow-map 0 --turntable 2 --out " + (dir / "pct%%_%d.png").string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir / "pct%_0.png"));
    EXPECT_TRUE(fs::exists(dir / "pct%_1.png"));
}

// A view that cannot be written fails the run, and then no view is written: each file is
// written whole or not at all, and the views are put in place together.
TEST(RenderCli, AFailedTurntableWritesNoView) {
    const fs::path dir = scratch("failed_views_x").parent_path() / "failed_views";
    fs::remove_all(dir);
    fs::create_directories(dir / "view_2.png");  // a folder where view 2's file should go
    const CommandResult r =
        run("--size 16x16 --shadow-map 0 --turntable 4 --out " + (dir / "view_%d.png").string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("view_2.png"), std::string::npos) << r.output;
    for (int k : {0, 1, 3}) EXPECT_FALSE(fs::exists(dir / ("view_" + std::to_string(k) + ".png")));
    EXPECT_TRUE(fs::is_directory(dir / "view_2.png"));
    for (const auto& entry : fs::directory_iterator(dir))
        EXPECT_EQ(entry.path().filename().string().rfind(".tessera-", 0), std::string::npos)
            << "a temporary file was left: " << entry.path();
}

TEST(RenderCli, AFailedRunLeavesTheOldImageAlone) {
    const fs::path png = scratch("keep.png");
    ASSERT_EQ(run("--size 8x8 --out " + png.string()).status, 0);
    const std::string before = read_text(png);
    EXPECT_EQ(
        run(scratch("nothing-here.obj").string() + " --size 8x8 --out " + png.string()).status, 1);
    EXPECT_EQ(read_text(png), before);
}

}  // namespace

namespace {

// A --light-dir whose length overflows float lights the demo as its direction does (it used to
// pass the zero check and lose the light).
TEST(RenderCli, HugeLightDirectionIsItsDirection) {
    const fs::path huge = scratch("light_huge.png"), unit = scratch("light_unit.png");
    const std::string common = " --size 96x54 --shadow-map 128 --out ";
    const CommandResult a = run("--light-dir -1e30,-1e30,0" + common + huge.string());
    ASSERT_EQ(a.status, 0) << a.output;
    ASSERT_EQ(run("--light-dir -1,-1,0" + common + unit.string()).status, 0);
    const int differences = count_differences(load(huge), load(unit));
    EXPECT_GE(differences, 0);
    EXPECT_LE(differences, 96 * 54 / 200) << "more than 0.5% of the pixels differ";
}

}  // namespace
