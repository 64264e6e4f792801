// tessera-view's command line: tessera-render's options that apply to a window (the shared
// parser, tools/tessera-render/options.h) plus the viewer's own.
#pragma once

#include <optional>
#include <string>

#include "tessera-render/options.h"

namespace tessera::view {

inline constexpr int kDefaultWidth = 1280, kDefaultHeight = 720;

struct ViewOptions {
    // The shared options; --size is the window's initial size, and frames == 0 (no --frames)
    // means running until the window is closed.
    cli::Options common;
    std::string screenshot;  // --screenshot: the last frame as a PNG, on exit
    bool overlay = false;    // --overlay: start with the overlay on
    bool heat_map = false;   // --heat-map: start with the tile heat map on

    ViewOptions();
};

// As cli::parse_options.
std::optional<cli::UsageError> parse_view_options(int argc, const char* const* argv,
                                                  ViewOptions& options, bool& help);

std::string view_help_text();

}  // namespace tessera::view
