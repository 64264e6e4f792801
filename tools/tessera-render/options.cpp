#include "options.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "scene/memory_budget.h"
#include "scene/resource_paths.h"

namespace tessera::cli {
namespace {

struct Bad {
    std::string message;
};

int to_int(const std::string& text, const std::string& what, long lo, long hi) {
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || v < lo || v > hi)
        throw Bad{what + " wants an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got '" + text + "'"};
    return int(v);
}

float to_float(const std::string& text, const std::string& what) {
    errno = 0;
    char* end = nullptr;
    const float v = std::strtof(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
        throw Bad{what + " wants a finite number, got '" + text + "'"};
    return v;
}

vec3 to_vec3(const std::string& text, const std::string& what) {
    std::vector<std::string> parts;
    size_t start = 0;
    for (;;) {
        const size_t comma = text.find(',', start);
        parts.push_back(text.substr(start, comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (parts.size() != 3) throw Bad{what + " wants x,y,z, got '" + text + "'"};
    return {to_float(parts[0], what), to_float(parts[1], what), to_float(parts[2], what)};
}

template <class E, size_t M>
E to_choice(const std::string& text, const std::string& what,
            const std::pair<const char*, E> (&choices)[M]) {
    std::string names;
    for (const auto& [name, value] : choices) {
        if (text == name) return value;
        names += names.empty() ? name : std::string("|") + name;
    }
    throw Bad{what + " wants " + names + ", got '" + text + "'"};
}

void parse_size(const std::string& v, Options& o) {
    const size_t x = v.find('x');
    if (x == std::string::npos) throw Bad{"--size wants WxH, got '" + v + "'"};
    o.render.width = to_int(v.substr(0, x), "--size width", 1, kMaxImageSize);
    o.render.height = to_int(v.substr(x + 1), "--size height", 1, kMaxImageSize);
}

float positive(float v, const std::string& what) {
    if (!(v > 0.0f)) throw Bad{what + " must be greater than 0"};
    return v;
}

// Applies one option with its value.
void apply(const std::string& name, const std::string& v, Options& o) {
    render::RenderSettings& r = o.render;
    render::CameraOptions& cam = r.camera;
    if (name == "--size") {
        parse_size(v, o);
    } else if (name == "--out") {
        o.out = v;
    } else if (name == "--png-level") {
        o.png_level = to_int(v, name, 0, 9);
    } else if (name == "--eye") {
        cam.eye = to_vec3(v, name);
    } else if (name == "--target") {
        cam.target = to_vec3(v, name);
    } else if (name == "--up") {
        cam.up = to_vec3(v, name);
        if (cam.up->x == 0.0f && cam.up->y == 0.0f && cam.up->z == 0.0f)
            throw Bad{"--up must not be the zero vector"};
    } else if (name == "--fov") {
        const float fov = to_float(v, name);
        if (!(fov > 0.0f && fov < 180.0f)) throw Bad{"--fov must be in (0, 180) degrees"};
        cam.fov_degrees = fov;
    } else if (name == "--near") {
        cam.near_z = positive(to_float(v, name), name);
    } else if (name == "--far") {
        cam.far_z = positive(to_float(v, name), name);
    } else if (name == "--shading") {
        static constexpr std::pair<const char*, render::Shading> kModes[] = {
            {"lit", render::Shading::lit},
            {"unlit", render::Shading::unlit},
            {"normal", render::Shading::normal},
            {"depth", render::Shading::depth}};
        r.shading = to_choice(v, name, kModes);
    } else if (name == "--light-dir") {
        r.light_dir = to_vec3(v, name);
        if (r.light_dir.x == 0.0f && r.light_dir.y == 0.0f && r.light_dir.z == 0.0f)
            throw Bad{"--light-dir must not be the zero vector"};
    } else if (name == "--shadow-map") {
        r.shadow_map_size = to_int(v, name, 0, kMaxImageSize);
    } else if (name == "--msaa") {
        static constexpr std::pair<const char*, int> kSamples[] = {{"1", 1}, {"4", 4}};
        r.msaa = to_choice(v, name, kSamples);
    } else if (name == "--background") {
        r.background = to_vec3(v, name);
        for (float c : {r.background.x, r.background.y, r.background.z})
            if (c < 0.0f || c > 1.0f) throw Bad{"--background components must be in [0, 1]"};
    } else if (name == "--cull") {
        static constexpr std::pair<const char*, bool> kCull[] = {{"back", true}, {"none", false}};
        r.cull_back_faces = to_choice(v, name, kCull);
    } else if (name == "--filter") {
        static constexpr std::pair<const char*, Filter> kFilters[] = {
            {"nearest", Filter::nearest},
            {"bilinear", Filter::bilinear},
            {"trilinear", Filter::trilinear}};
        r.filter = to_choice(v, name, kFilters);
    } else if (name == "--threads") {
        o.threads = to_int(v, name, 1, 256);
        o.load.threads = o.threads;
        o.render.threads = o.threads;
    } else if (name == "--tile-size") {
        o.tile_size = to_int(v, name, 8, 256);
        if (o.tile_size & (o.tile_size - 1)) throw Bad{"--tile-size must be a power of two"};
    } else if (name == "--batch") {
        o.batch_triangles = to_int(v, name, 0, 1 << 21);
    } else if (name == "--frames") {
        o.frames = to_int(v, name, 1, 1000000);
    } else if (name == "--turntable") {
        o.turntable = to_int(v, name, 1, 100000);
    } else if (name == "--save-scene") {
        o.save_scene = v;
    } else if (name == "--stats") {
        o.stats = v;
    } else if (name == "--memory-limit") {
        const std::optional<uint64_t> bytes = scene::parse_byte_size(v);
        if (!bytes)
            throw Bad{"--memory-limit wants a size such as 2G, 512M or 1000000, got '" + v + "'"};
        o.load.memory_budget_bytes = *bytes;
        o.render.memory_budget_bytes = *bytes;
        o.memory_limit = *bytes;
    } else if (name == "--pipeline") {
        static constexpr std::pair<const char*, bool> kPipelines[] = {{"fast", false},
                                                                      {"reference", true}};
        o.reference = to_choice(v, name, kPipelines);
    } else {
        throw Bad{"unknown option '" + name + "'"};
    }
}

// Shared options given without a value.
bool is_flag(const std::string& name) { return name == scene::kAllowOutsidePathsOption; }

void apply_flag(const std::string& name, Options& o) {
    if (name == scene::kAllowOutsidePathsOption) o.load.allow_outside_paths = true;
}

bool is_path_option(const std::string& name) {
    return name == "--out" || name == "--save-scene" || name == "--stats";
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

const ExtraOption* find_extra(const OptionSet* program, const std::string& name) {
    if (!program) return nullptr;
    for (const ExtraOption& e : program->extra)
        if (e.name == name) return &e;
    return nullptr;
}

}  // namespace

std::optional<UsageError> parse_options(int argc, const char* const* argv, Options& o, bool& help,
                                        const OptionSet* program) {
    help = false;
    try {
        for (int i = 1; i < argc; ++i) {
            std::string arg = argv[i];
            if (arg == "--help" || arg == "-h") {
                help = true;
                return std::nullopt;
            }
            if (arg.rfind("--", 0) != 0 || arg == "--") {
                if (arg == "--" && i + 1 < argc) arg = argv[++i];
                // An empty name is a mistake (an unset variable, say), not a wish for the demo.
                if (arg.empty()) throw Bad{"the scene file name is empty"};
                if (!o.scene.empty())
                    throw Bad{"only one scene file can be given ('" + o.scene + "' and '" + arg +
                              "')"};
                o.scene = arg;
                continue;
            }
            // --name=value or --name value; a flag of the program's takes no value
            std::string name = arg, value;
            const size_t eq = arg.find('=');
            if (eq != std::string::npos) name = arg.substr(0, eq);
            if (program && contains(program->omitted, name))
                throw Bad{"unknown option '" + name + "'"};
            const ExtraOption* extra = find_extra(program, name);
            if (!extra && is_flag(name)) {
                if (eq != std::string::npos) throw Bad{name + " takes no value"};
                apply_flag(name, o);
                continue;
            }
            if (extra && !extra->takes_value) {
                if (eq != std::string::npos) throw Bad{name + " takes no value"};
            } else if (eq != std::string::npos) {
                value = arg.substr(eq + 1);
            } else {
                if (i + 1 >= argc) {
                    // Last on the line: an unknown option is unknown, not short of a value.
                    if (!extra) {
                        Options probe;
                        try {
                            apply(name, "", probe);
                        } catch (const Bad& bad) {
                            if (bad.message.rfind("unknown option", 0) == 0) throw;
                        }
                    }
                    throw Bad{arg + " needs a value"};
                }
                value = argv[++i];
            }
            if (extra) {
                if (std::optional<std::string> error = extra->apply(value)) throw Bad{*error};
                continue;
            }
            if (is_path_option(name) && value.empty()) throw Bad{name + " needs a file name"};
            apply(name, value, o);
        }
        const render::CameraOptions& cam = o.render.camera;
        if (cam.near_z && cam.far_z && !(*cam.far_z > *cam.near_z))
            throw Bad{"--far must be greater than --near"};
        if (o.turntable > 0) {
            if (o.frames != 1) throw Bad{"--frames and --turntable cannot be combined"};
            std::string error;
            if (!o.out.empty() && !view_path(o.out, 0, error))
                throw Bad{"with --turntable, --out names every view's file: " + error};
        }
    } catch (const Bad& bad) {
        return UsageError{bad.message};
    }
    return std::nullopt;
}

constexpr const char* kHelp =
    "Usage: tessera-render [SCENE] [options]\n"
    "Renders a glTF 2.0 (.gltf, .glb) or Wavefront .obj scene, or the built-in demo\n"
    "scene when no SCENE is given, as ../shared/render-contract.md specifies.\n"
    "\n"
    "  --size WxH               output size in pixels (default 1920x1080)\n"
    "  --out FILE.png           write the last frame as a PNG (default: no file)\n"
    "  --png-level N            PNG compression, 0 (none, fastest) to 9 (smallest);\n"
    "                           default 1, the fastest that compresses (2-9: zlib's)\n"
    "  --eye x,y,z              camera position (default: the glTF camera, else the\n"
    "                           automatic camera framing the scene)\n"
    "  --target x,y,z           point looked at (default: the scene's centre)\n"
    "  --up x,y,z               camera up direction (default 0,1,0)\n"
    "  --fov DEG                vertical field of view (default 45)\n"
    "  --near N --far F         clip planes (default: from the scene's bounds)\n"
    "  --shading MODE           lit|unlit|normal|depth (default lit)\n"
    "  --light-dir x,y,z        direction the light travels (default -0.4,-1,-0.3)\n"
    "  --shadow-map N           shadow map size, 0 = no shadows (default 1024)\n"
    "  --msaa 1|4               samples per pixel of the main pass (default 1): MSAA 4x\n"
    "  --background r,g,b       clear colour in [0,1] (default 0.1,0.1,0.12)\n"
    "  --cull back|none         back-face culling (default back; doubleSided\n"
    "                           materials are never culled)\n"
    "  --filter MODE            nearest|bilinear|trilinear base colour filtering\n"
    "                           (default trilinear)\n"
    "  --threads N              worker threads (default: all hardware threads)\n"
    "  --frames N               render N frames, report median and minimum time\n"
    "                           (default 1)\n"
    "  --turntable N            render N views orbiting the scene about the vertical\n"
    "                           axis through its centre, starting from the camera\n"
    "                           above, 360/N degrees apart; --out then names each view\n"
    "                           with a %d or %04d for its number (views/frame_%04d.png)\n"
    "  --save-scene FILE.glb    also write the scene as binary glTF 2.0\n"
    "  --stats FILE.json        write timing and counters as JSON (also printed on\n"
    "                           stdout as one line)\n"
    "  --allow-outside-paths    let the scene read files outside its folder (buffers,\n"
    "                           images, MTL files and textures named by absolute paths,\n"
    "                           '..' or URI schemes); without it they are refused\n"
    "  --memory-limit SIZE      memory the scene may take (images, geometry, targets,\n"
    "                           the pipeline's buffers), e.g. 2G or 512M; a scene that\n"
    "                           needs more is refused (default: 3/4 of the memory\n"
    "                           available, cgroup limits included)\n"
    "  --pipeline fast|reference  the pipeline that draws (default fast; reference is\n"
    "                           the single-threaded oracle)\n"
    "  --tile-size N            fast pipeline tile size, a power of two in [8, 256]\n"
    "                           (default 64)\n"
    "  --batch N                fast pipeline triangles per batch, 0 = sized for the\n"
    "                           L2 cache (default 0)\n"
    "  --help                   this text\n"
    "\n"
    "Exit status: 0 success, 1 a file or rendering error, 2 a usage error.\n";

const char* help_text() { return kHelp; }

std::string option_help(const OptionSet& program) {
    // kHelp's option entries: a line "  --name ..." and the more indented lines after it.
    std::vector<std::pair<std::string, std::string>> entries;  // option, entry
    const std::string help = kHelp;
    for (size_t start = 0; start < help.size();) {
        const size_t newline = help.find('\n', start);
        const size_t end = newline == std::string::npos ? help.size() : newline + 1;
        const std::string line = help.substr(start, end - start);
        start = end;
        if (line.rfind("  --", 0) == 0) {
            entries.emplace_back(line.substr(2, line.find(' ', 2) - 2), line);
        } else if (!entries.empty() && line.rfind("    ", 0) == 0) {
            entries.back().second += line;
        }
    }
    std::string out, help_entry;
    for (const auto& [name, entry] : entries) {
        if (contains(program.omitted, name)) continue;
        const std::string* text = &entry;
        for (const auto& [overridden, replacement] : program.help_overrides)
            if (overridden == name) text = &replacement;
        if (name == "--help") {
            help_entry = *text;  // last, after the program's own
            continue;
        }
        out += *text;
    }
    for (const ExtraOption& e : program.extra) out += e.help;
    return out + help_entry;
}

std::optional<std::string> view_path(const std::string& pattern, int view, std::string& error) {
    std::string out;
    int numbers = 0;
    for (size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') {
            out += pattern[i];
            continue;
        }
        size_t j = i + 1;
        if (j < pattern.size() && pattern[j] == '%') {
            out += '%';
            i = j;
            continue;
        }
        int width = 0;
        if (j + 1 < pattern.size() && pattern[j] == '0' && pattern[j + 1] >= '1' &&
            pattern[j + 1] <= '9') {
            width = pattern[j + 1] - '0';
            j += 2;
        }
        if (j >= pattern.size() || pattern[j] != 'd') {
            error = "'" + pattern + "' has a % that is not %d, %0Nd (N from 1 to 9) or %%";
            return std::nullopt;
        }
        std::string number = std::to_string(view);
        if (int(number.size()) < width) number.insert(0, size_t(width) - number.size(), '0');
        out += number;
        ++numbers;
        i = j;
    }
    if (numbers != 1) {
        error = "'" + pattern + "' needs exactly one %d or %0Nd for the view's number";
        return std::nullopt;
    }
    return out;
}

std::string scene_label(const Options& options) {
    return options.scene.empty() ? "demo scene" : options.scene;
}

std::string scene_error_message(const Options& options, const Status& status, bool validation) {
    const bool scene_caused = validation || status.code() == ErrorCode::out_of_memory ||
                              status.code() == ErrorCode::out_of_range;
    return scene_caused ? scene_label(options) + ": " + status.message() : status.message();
}

}  // namespace tessera::cli
