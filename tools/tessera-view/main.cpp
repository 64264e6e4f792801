// tessera-view: shows a glTF or OBJ scene, or the built-in demo, in a window, rendered in real
// time by the fast pipeline exactly as tessera-render draws it, with an orbit camera, an
// overlay of frame times and counters, and a tile heat map.
#include <cstdio>

#include "view_options.h"
#include "viewer.h"

int main(int argc, char** argv) {
    tessera::view::ViewOptions options;
    bool help = false;
    if (auto error = tessera::view::parse_view_options(argc, argv, options, help)) {
        std::fprintf(stderr, "tessera-view: %s\n(try tessera-view --help)\n",
                     error->message.c_str());
        return 2;
    }
    if (help) {
        std::fputs(tessera::view::view_help_text().c_str(), stdout);
        return 0;
    }
    return tessera::view::run_viewer(options);
}
