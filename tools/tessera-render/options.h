// tessera-render's command line, as ../shared/render-contract.md defines it.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/scene_renderer.h"
#include "scene/scene_io.h"
#include "tessera/io/image_io.h"

namespace tessera::cli {

struct Options {
    std::string scene;  // empty: the built-in demo
    std::string out, save_scene, stats;
    int png_level = io::PngOptions{}.level;  // --png-level, for --out (and screenshots)
    render::RenderSettings render;
    scene::LoadOptions load;                  // --allow-outside-paths
    int threads = 0;                          // 0: all hardware threads
    int tile_size = 64, batch_triangles = 0;  // the fast pipeline's knobs (0: sized for the L2)
    int frames = 1;
    int turntable = 0;          // --turntable N: N views orbiting the scene (0: the one view)
    bool reference = false;     // --pipeline reference
    uint64_t memory_limit = 0;  // --memory-limit (also set in `load` and `render`); 0: default
};

// The file of view `view` of a turntable: `pattern` with its one %d, or %0Nd (N from 1 to 9),
// replaced by the view's number, and %% by %. Nothing for a pattern with no number, two, or
// another conversion; `error` then says why.
std::optional<std::string> view_path(const std::string& pattern, int view, std::string& error);

// The scene as messages name it: its path, or "demo scene".
std::string scene_label(const Options& options);

// A failure of the scene's loading checks or of SceneRenderer::create as the tools report it:
// prefixed with the scene's name where the scene is the cause (validation, memory, a size
// beyond float's range); option errors as they are.
std::string scene_error_message(const Options& options, const Status& status, bool validation);

// A usage error: the message for stderr, and exit status 2.
struct UsageError {
    std::string message;
};

// An option a program built on this parser adds to tessera-render's (tessera-view's
// --screenshot, say).
struct ExtraOption {
    std::string name;         // "--screenshot"
    bool takes_value = true;  // false: a flag, given without a value
    // Its entry in --help, formatted like help_text()'s lines (two spaces, the option, its
    // description from column 27), ending in a newline.
    std::string help;
    // Applies the value ("" for a flag); returns the message of a usage error for a bad one.
    std::function<std::optional<std::string>(const std::string& value)> apply;
};

// What a program changes of tessera-render's options: the shared parser does the rest.
struct OptionSet {
    std::vector<std::string> omitted;  // shared options it does not take: unknown to it
    std::vector<ExtraOption> extra;    // its own; their names must not be shared ones
    // Shared options whose --help entry reads differently for it: option, entry.
    std::vector<std::pair<std::string, std::string>> help_overrides;
};

// Parses argv into `options`, whose fields keep the values they had for options not given (a
// program may start from its own defaults). `help` is set when --help was asked for (the other
// fields are then unset). `program`, when given, adds and removes options.
// Returns the usage error, if any.
std::optional<UsageError> parse_options(int argc, const char* const* argv, Options& options,
                                        bool& help, const OptionSet* program = nullptr);

// tessera-render's --help.
const char* help_text();

// The --help entries of the shared options as `program` takes them (omitted ones left out,
// overridden ones replaced), in help_text()'s order, then its extra options' entries.
std::string option_help(const OptionSet& program);

}  // namespace tessera::cli
