// tessera-render: renders the built-in demo scene to a PNG.
//
// This first version renders the demo scene with the fast pipeline (or the reference one) and
// takes --out, --size, --frames, --shadow-map, --threads and --pipeline; scene files and the
// rest of ../shared/render-contract.md come with the render-command work.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "demo_frame.h"
#include "tessera/io/image_io.h"
#include "tessera/pipeline.h"
#include "tessera/reference.h"

namespace {

using namespace tessera;

struct Options {
    std::string out = "demo.png";
    int width = 1920, height = 1080;
    int frames = 1;
    int shadow_map_size = 1024;
    int threads = 0;
    bool reference = false;
};

[[noreturn]] void usage_error(const std::string& message) {
    std::fprintf(stderr, "tessera-render: %s\n(try --help)\n", message.c_str());
    std::exit(2);
}

void print_help() {
    std::printf(
        "Usage: tessera-render [options]\n"
        "Renders the built-in demo scene.\n"
        "  --out FILE.png     output image (default demo.png)\n"
        "  --size WxH         image size (default 1920x1080)\n"
        "  --frames N         render N times and report the median and minimum (default 1)\n"
        "  --shadow-map N     shadow map size, 0 = no shadows (default 1024)\n"
        "  --threads N        worker threads (default: all hardware threads)\n"
        "  --pipeline NAME    fast (default) or reference (the single-threaded oracle)\n"
        "  --help             this text\n");
}

int parse_int(const char* text, const char* option, int lo, int hi) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || v < lo || v > hi)
        usage_error(std::string(option) + " wants an integer in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "], got '" + text + "'");
    return int(v);
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> const char* {
            if (i + 1 >= argc) usage_error(arg + " needs a value");
            return argv[++i];
        };
        if (arg == "--help" || arg == "-h") {
            print_help();
            std::exit(0);
        } else if (arg == "--out") {
            o.out = value();
        } else if (arg == "--size") {
            const std::string v = value();
            const size_t x = v.find('x');
            if (x == std::string::npos) usage_error("--size wants WxH, got '" + v + "'");
            o.width = parse_int(v.substr(0, x).c_str(), "--size width", 1, kMaxImageSize);
            o.height = parse_int(v.substr(x + 1).c_str(), "--size height", 1, kMaxImageSize);
        } else if (arg == "--frames") {
            o.frames = parse_int(value(), "--frames", 1, 100000);
        } else if (arg == "--shadow-map") {
            o.shadow_map_size = parse_int(value(), "--shadow-map", 0, kMaxImageSize);
        } else if (arg == "--threads") {
            o.threads = parse_int(value(), "--threads", 1, 256);
        } else if (arg == "--pipeline") {
            const std::string v = value();
            if (v != "fast" && v != "reference")
                usage_error("--pipeline wants fast or reference, got '" + v + "'");
            o.reference = v == "reference";
        } else {
            usage_error("unknown option '" + arg + "'");
        }
    }
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    const Options options = parse(argc, argv);
    const demo::Scene scene = demo::make_demo_scene();

    auto pipeline = Pipeline::create({options.threads, 64, 0});
    if (!pipeline.ok()) {
        std::fprintf(stderr, "tessera-render: %s\n", pipeline.status().message().c_str());
        return 1;
    }
    auto frame =
        demo::DemoFrame::create(scene, {options.width, options.height, options.shadow_map_size});
    if (!frame.ok()) {
        std::fprintf(stderr, "tessera-render: %s\n", frame.status().message().c_str());
        return 1;
    }
    Pipeline* fast = options.reference ? nullptr : &pipeline.value();

    std::vector<double> times;
    for (int f = 0; f < options.frames; ++f) {
        const auto start = std::chrono::steady_clock::now();
        if (Status s = frame->render(fast); !s.ok()) {
            std::fprintf(stderr, "tessera-render: %s\n", s.message().c_str());
            return 1;
        }
        times.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
    }
    if (Status s = io::save_png(frame->color(), options.out); !s.ok()) {
        std::fprintf(stderr, "tessera-render: %s\n", s.message().c_str());
        return 1;
    }
    std::sort(times.begin(), times.end());
    const size_t n = times.size();
    const double median = n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
    size_t triangles = 0;
    for (const demo::Mesh& m : scene.meshes) triangles += m.indices.size() / 3;
    std::printf("wrote %s (%dx%d, %zu triangles, %s pipeline, %d threads)\n", options.out.c_str(),
                options.width, options.height, triangles, options.reference ? "reference" : "fast",
                options.reference ? 1 : pipeline->thread_count());
    std::printf("frame time: median %.1f ms, min %.1f ms over %d frame%s\n", median, times[0],
                options.frames, options.frames == 1 ? "" : "s");
    if (!options.reference) {
        const PipelineCounters& c = pipeline->counters();
        const double f = double(options.frames);
        std::printf(
            "per frame: vertex %.1f ms, binning %.1f ms, rasterization %.1f ms, fragment %.1f ms; "
            "%.0f fragments, %.0f%% vertex cache hits, %.0f tiles, masks %.0f tile / %.0f block / "
            "%.0f partial\n",
            c.vertex_ms / f, c.binning_ms / f, c.raster_ms / f, c.fragment_ms / f,
            double(c.fragments_shaded) / f, 100.0 * c.vertex_cache_hit_rate(),
            double(c.tiles_active) / f, double(c.masks_tile) / f, double(c.masks_block) / f,
            double(c.masks_partial) / f);
    }
    return 0;
}
