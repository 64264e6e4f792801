#include "view_options.h"

namespace tessera::view {
namespace {

cli::OptionSet viewer_options(ViewOptions* o) {
    cli::OptionSet set;
    // Files other than the screenshot, the reference pipeline and batch views are
    // tessera-render's.
    set.omitted = {"--out", "--save-scene", "--stats", "--pipeline", "--turntable"};
    set.help_overrides = {
        {"--size", "  --size WxH               initial window size (default 1280x720)\n"},
        {"--frames",
         "  --frames N               render N frames, then exit (default: until the\n"
         "                           window is closed)\n"},
    };
    set.extra.push_back(
        {"--screenshot", true,
         "  --screenshot FILE.png    on exit, write the last frame as a PNG (with the overlay\n"
         "                           when it is on)\n",
         [o](const std::string& v) -> std::optional<std::string> {
             if (v.empty()) return "--screenshot needs a file name";
             if (o) o->screenshot = v;
             return std::nullopt;
         }});
    set.extra.push_back({"--overlay", false,
                         "  --overlay                start with the overlay on (key O)\n",
                         [o](const std::string&) -> std::optional<std::string> {
                             if (o) o->overlay = true;
                             return std::nullopt;
                         }});
    set.extra.push_back({"--heat-map", false,
                         "  --heat-map               start with the tile heat map on (key H)\n",
                         [o](const std::string&) -> std::optional<std::string> {
                             if (o) o->heat_map = true;
                             return std::nullopt;
                         }});
    return set;
}

}  // namespace

ViewOptions::ViewOptions() {
    common.render.width = kDefaultWidth;
    common.render.height = kDefaultHeight;
    common.frames = 0;
}

std::optional<cli::UsageError> parse_view_options(int argc, const char* const* argv,
                                                  ViewOptions& options, bool& help) {
    const cli::OptionSet set = viewer_options(&options);
    return cli::parse_options(argc, argv, options.common, help, &set);
}

std::string view_help_text() {
    return "Usage: tessera-view [SCENE] [options]\n"
           "Shows a glTF 2.0 (.gltf, .glb) or Wavefront .obj scene, or the built-in demo scene\n"
           "when no SCENE is given, in a window, rendered continuously by the fast pipeline\n"
           "as tessera-render draws it.\n"
           "\n" +
           cli::option_help(viewer_options(nullptr)) +
           "\n"
           "Mouse: left drag orbits around the target, right or middle drag pans, the wheel\n"
           "zooms. Keys: R reset the view, 1-4 or M shading (lit, unlit, normal, depth),\n"
           "S shadows on/off, +/- threads, P or F12 screenshot (tessera-view-NNN.png),\n"
           "O overlay, H tile heat map (time per tile, fragments per tile, off),\n"
           "Esc or Q quit.\n"
           "\n"
           "Exit status: 0 success, 1 a file, window or rendering error, 2 a usage error.\n";
}

}  // namespace tessera::view
