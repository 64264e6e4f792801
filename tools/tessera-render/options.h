// tessera-render's command line, as ../shared/render-contract.md defines it.
#pragma once

#include <optional>
#include <string>

#include "render/scene_renderer.h"

namespace tessera::cli {

struct Options {
    std::string scene;  // empty: the built-in demo
    std::string out, save_scene, stats;
    render::RenderSettings render;
    int threads = 0;                          // 0: all hardware threads
    int tile_size = 64, batch_triangles = 0;  // the fast pipeline's knobs (0: sized for the L2)
    int frames = 1;
    bool reference = false;  // --pipeline reference
};

// A usage error: the message for stderr, and exit status 2.
struct UsageError {
    std::string message;
};

// Parses argv; `help` is set when --help was asked for (the other fields are then unset).
// Returns the usage error, if any.
std::optional<UsageError> parse_options(int argc, const char* const* argv, Options& options,
                                        bool& help);

const char* help_text();

}  // namespace tessera::cli
