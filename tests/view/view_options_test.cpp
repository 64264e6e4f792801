// tessera-view's command line through the shared parser: tessera-render's options that apply,
// the viewer's own, the ones it leaves out, and its --help.
#include <gtest/gtest.h>

#include <vector>

#include "view_options.h"

namespace {

using namespace tessera;

struct Parsed {
    view::ViewOptions options;
    std::optional<cli::UsageError> error;
    bool help = false;
};

Parsed parse(std::vector<const char*> args) {
    args.insert(args.begin(), "tessera-view");
    Parsed p;
    p.error = view::parse_view_options(int(args.size()), args.data(), p.options, p.help);
    return p;
}

TEST(ViewOptions, Defaults) {
    const Parsed p = parse({});
    ASSERT_FALSE(p.error);
    EXPECT_EQ(p.options.common.render.width, 1280);
    EXPECT_EQ(p.options.common.render.height, 720);
    EXPECT_EQ(p.options.common.frames, 0);  // until the window is closed
    EXPECT_TRUE(p.options.common.scene.empty());
    EXPECT_TRUE(p.options.screenshot.empty());
    EXPECT_FALSE(p.options.overlay);
    EXPECT_FALSE(p.options.heat_map);
    EXPECT_EQ(p.options.common.render.shadow_map_size, 1024);
}

TEST(ViewOptions, SharedAndOwnOptions) {
    const Parsed p = parse({"model.glb",
                            "--size",
                            "160x90",
                            "--shadow-map=256",
                            "--shading",
                            "normal",
                            "--frames",
                            "3",
                            "--screenshot",
                            "out.png",
                            "--overlay",
                            "--threads",
                            "2",
                            "--tile-size",
                            "32",
                            "--batch",
                            "100",
                            "--heat-map",
                            "--eye",
                            "1,2,3",
                            "--cull",
                            "none"});
    ASSERT_FALSE(p.error) << p.error->message;
    const view::ViewOptions& o = p.options;
    EXPECT_EQ(o.common.scene, "model.glb");
    EXPECT_EQ(o.common.render.width, 160);
    EXPECT_EQ(o.common.render.height, 90);
    EXPECT_EQ(o.common.render.shadow_map_size, 256);
    EXPECT_EQ(o.common.render.shading, render::Shading::normal);
    EXPECT_EQ(o.common.frames, 3);
    EXPECT_EQ(o.screenshot, "out.png");
    EXPECT_TRUE(o.overlay);
    EXPECT_TRUE(o.heat_map);
    EXPECT_EQ(o.common.threads, 2);
    EXPECT_EQ(o.common.tile_size, 32);
    EXPECT_EQ(o.common.batch_triangles, 100);
    ASSERT_TRUE(o.common.render.camera.eye);
    EXPECT_EQ(o.common.render.camera.eye->z, 3.0f);
    EXPECT_FALSE(o.common.render.cull_back_faces);
}

TEST(ViewOptions, UsageErrors) {
    for (std::vector<const char*> args : std::vector<std::vector<const char*>>{
             {"--out", "x.png"},  // tessera-render's, not the viewer's
             {"--stats", "x.json"},
             {"--save-scene", "x.glb"},
             {"--pipeline", "reference"},
             {"--screenshot"},  // needs a value
             {"--screenshot", ""},
             {"--screenshot="},
             {"--overlay=yes"},  // a flag
             {"--frames", "0"},
             {"--size", "10"},
             {"--shading", "shiny"},
             {"--bogus"},
             {"a.glb", "b.glb"}}) {
        const Parsed p = parse(args);
        EXPECT_TRUE(p.error) << args[0];
        if (p.error) {
            EXPECT_FALSE(p.error->message.empty());
        }
    }
    EXPECT_NE(parse({"--out", "x.png"}).error->message.find("unknown option '--out'"),
              std::string::npos);
}

TEST(ViewOptions, HelpListsTheViewersOptionsAndNotTheOthers) {
    EXPECT_TRUE(parse({"--help"}).help);
    const std::string help = view::view_help_text();
    for (const char* option : {"Usage: tessera-view",
                               "--size WxH               initial window size (default 1280x720)",
                               "--eye",
                               "--target",
                               "--up",
                               "--fov",
                               "--near",
                               "--shading",
                               "--light-dir",
                               "--shadow-map",
                               "--background",
                               "--cull",
                               "--filter",
                               "--threads",
                               "--tile-size",
                               "--batch",
                               "--frames",
                               "--screenshot",
                               "--overlay",
                               "--heat-map",
                               "--help",
                               "Esc or Q quit"})
        EXPECT_NE(help.find(option), std::string::npos) << option;
    for (const char* option : {"--out", "--stats", "--save-scene", "--pipeline", "1920x1080"})
        EXPECT_EQ(help.find(option), std::string::npos) << option;
    // --help comes after the viewer's own options.
    EXPECT_LT(help.find("--heat-map"), help.find("--help"));
}

TEST(SharedParser, TesseraRenderIsUnchangedWithoutAnOptionSet) {
    // The shared help is tessera-render's, whole: every entry of it, in order.
    const std::string all = cli::option_help({});
    const std::string help = cli::help_text();
    EXPECT_NE(help.find(all), std::string::npos);
    cli::Options o;
    bool help_asked = false;
    const char* args[] = {"tessera-render", "--overlay"};
    EXPECT_TRUE(cli::parse_options(2, args, o, help_asked));  // unknown there
}

}  // namespace
