// tessera-view as a user runs it headless: --frames N --screenshot FILE.png under Xvfb gives
// exactly tessera-render's --out image for the same scene and options; bad options exit 2
// before any window opens. Skipped where tessera-view was not built (no SDL2) or xvfb-run is
// missing (Debian: xvfb xauth).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cli_support.h"
#include "tessera/io/image_io.h"

namespace {

namespace fs = std::filesystem;
using cli_test::CommandResult;
using cli_test::count_differences;
using cli_test::run_command;
const auto load = cli_test::load_png;

#ifdef TESSERA_VIEW_PATH
constexpr const char* kView = TESSERA_VIEW_PATH;
#else
constexpr const char* kView = nullptr;
#endif

#define REQUIRE_VIEWER()                                                           \
    do {                                                                           \
        if (!kView) GTEST_SKIP() << "tessera-view was not built (SDL2 not found)"; \
    } while (0)

bool have_xvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

#define REQUIRE_DISPLAY()                                                                       \
    do {                                                                                        \
        REQUIRE_VIEWER();                                                                       \
        if (!have_xvfb())                                                                       \
            GTEST_SKIP() << "xvfb-run not found: tessera-view's window is not tested (apt-get " \
                            "install xvfb xauth)";                                              \
    } while (0)

CommandResult view(const std::string& args) {
    return run_command(std::string(kView) + " " + args + " 2>&1");
}

// Under a virtual X server of its own; the server number search starts at a number of this
// process's so that tests run in parallel do not race for the same one. LeakSanitizer is off for
// the windowed runs: SDL's X11 and D-Bus libraries keep allocations for the process's lifetime
// whose stacks it cannot even symbolize (Tessera's own code is leak-checked in the other tests).
CommandResult view_headless(const std::string& args) {
    const std::string server = std::to_string(100 + int(getpid() % 800));
    return run_command("ASAN_OPTIONS=\"${ASAN_OPTIONS:-}:detect_leaks=0\" xvfb-run -a -n " +
                       server + " -s '-screen 0 1280x1024x24' " + kView + " " + args + " 2>&1");
}

CommandResult render(const std::string& args) {
    return run_command(std::string(TESSERA_RENDER_PATH) + " " + args + " 2>&1");
}

fs::path scratch(const std::string& name) { return cli_test::scratch_path("view_cli", name); }

// The viewer's screenshot after `frames` frames against tessera-render's --out, same options.
void expect_same_as_render(const std::string& name, const std::string& options, int frames) {
    const fs::path shot = scratch(name + "_view.png"), out = scratch(name + "_render.png");
    const CommandResult v = view_headless(options + " --frames " + std::to_string(frames) +
                                          " --screenshot " + shot.string());
    ASSERT_EQ(v.status, 0) << v.output;
    EXPECT_NE(v.output.find("wrote " + shot.string()), std::string::npos) << v.output;
    const CommandResult r = render(options + " --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const tessera::ColorImage a = load(shot), b = load(out);
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(count_differences(a, b), 0) << options;
}

TEST(ViewCli, BadOptionsAreUsageErrors) {
    REQUIRE_VIEWER();
    for (const char* args :
         {"--bogus", "--size 0x10", "--size 10", "--frames 0", "--frames -1", "--screenshot",
          "--screenshot=", "--overlay=1", "--shading shiny", "--out x.png", "--stats x.json",
          "--save-scene x.glb", "--pipeline reference", "--threads 0", "--tile-size 48",
          "a.glb b.glb", "--near 2 --far 1"}) {
        const CommandResult r = view(args);
        EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
        EXPECT_NE(r.output.find("tessera-view: "), std::string::npos) << args;
        EXPECT_NE(r.output.find("--help"), std::string::npos) << args;
    }
}

TEST(ViewCli, HelpListsTheOptionsAndControls) {
    REQUIRE_VIEWER();
    const CommandResult r = view("--help");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* s :
         {"--size", "--eye", "--shading", "--shadow-map", "--threads", "--tile-size", "--batch",
          "--frames", "--screenshot", "--overlay", "--heat-map", "orbits", "F12"})
        EXPECT_NE(r.output.find(s), std::string::npos) << s;
}

TEST(ViewCli, AMissingSceneFileIsAFileError) {
    REQUIRE_VIEWER();
    // The scene is loaded before the window opens: no display needed.
    const CommandResult r = view(scratch("missing.glb").string() + " --frames 1");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("missing.glb"), std::string::npos) << r.output;
}

TEST(ViewCli, DemoScreenshotEqualsTesseraRender) {
    REQUIRE_DISPLAY();
    expect_same_as_render("demo", "--size 160x90 --shadow-map 256", 2);
}

TEST(ViewCli, NormalShadingScreenshotEqualsTesseraRender) {
    REQUIRE_DISPLAY();
    expect_same_as_render("normal",
                          "--size 150x100 --shading normal --threads 3 --tile-size 32 "
                          "--eye 1.5,1.2,2.5 --fov 50",
                          1);
}

// --msaa 4: the viewer's frames (submitted in the background, resolved at their finish) give the
// picture tessera-render resolves.
TEST(ViewCli, MsaaScreenshotEqualsTesseraRender) {
    REQUIRE_DISPLAY();
    expect_same_as_render("msaa", "--size 160x90 --shadow-map 256 --msaa 4", 2);
}

// One worker leaves a core free (on a machine with more than one): frames are submitted in the
// background while the one before is shown, and the last is still the picture tessera-render
// draws.
TEST(ViewCli, FramesRenderedInTheBackgroundGiveTheSameScreenshot) {
    REQUIRE_DISPLAY();
    expect_same_as_render("background", "--size 144x96 --shadow-map 128 --threads 1", 4);
}

TEST(ViewCli, OverlayAndHeatMapAreDrawnIntoTheScreenshot) {
    REQUIRE_DISPLAY();
    const fs::path plain = scratch("plain.png"), overlay = scratch("overlay.png"),
                   heat = scratch("heat.png");
    const std::string options = "--size 320x180 --shadow-map 256 --frames 3 --screenshot ";
    ASSERT_EQ(view_headless(options + plain.string()).status, 0);
    const CommandResult o = view_headless(options + overlay.string() + " --overlay");
    ASSERT_EQ(o.status, 0) << o.output;
    const CommandResult h = view_headless(options + heat.string() + " --heat-map");
    ASSERT_EQ(h.status, 0) << h.output;
    const tessera::ColorImage a = load(plain), b = load(overlay), c = load(heat);
    ASSERT_EQ(b.width(), 320);
    ASSERT_EQ(b.height(), 180);
    // The overlay covers the top-left corner only.
    int inside = 0, outside = 0;
    for (int y = 0; y < 180; ++y)
        for (int x = 0; x < 320; ++x) {
            const bool differs = !(a.at(x, y) == b.at(x, y));
            (x < 240 && y < 90 ? inside : outside) += differs;
        }
    EXPECT_GT(inside, 2000);
    EXPECT_EQ(outside, 0);
    // The heat map tints every tile.
    const int tinted = count_differences(a, c);
    EXPECT_GT(tinted, 320 * 180 * 9 / 10);
}

}  // namespace

namespace {

// A --screenshot naming the scene's own file is refused, and the scene stays as it was.
TEST(ViewCli, ScreenshotNeverReplacesTheScene) {
    REQUIRE_DISPLAY();
    const fs::path obj = scratch("own.obj");
    { std::ofstream(obj) << "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n"; }
    const CommandResult v =
        view_headless(obj.string() + " --size 32x32 --frames 1 --screenshot " + obj.string());
    EXPECT_NE(v.status, 0) << v.output;
    EXPECT_NE(v.output.find("a file of the scene"), std::string::npos) << v.output;
    std::ifstream in(obj);
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    EXPECT_EQ(text, "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n");
}

}  // namespace
