// tessera-shading-limit: how close the fragment stage comes to the cost of its shader alone.
//
//   tessera-shading-limit [--size WxH] [--rounds R] [--tile T] [SCENE ...]
//
// SCENE is a .glb, .gltf or .obj file, or `demo` (the default) for the built-in demo. For each,
// the frame is drawn as tessera-render draws it by default (lit, shadow map 1024) on one
// thread, and then:
//   1. the main pass is drawn once more through CaptureShader, which records the shader input
//      of each pixel's visible fragment: by the fast pipeline with the kernels of this unit
//      (one lane, the same arithmetic per lane as every width's, so the same inputs);
//   2. each draw's visible pixels are packed into full registers of FragmentInput at the
//      pipeline's lane width (TESSERA_ISA caps it), in the order the fragment stage meets them;
//   3. R rounds, each timing the fast pipeline's main pass (its fragment stage from the
//      pipeline's counters) and then the bare loop that runs each draw's own shader on those
//      registers: the shading-only limit. The ratio is the median of the rounds' ratios.
// The loop's colours must equal the frame's at every visible pixel, and the capture's picture
// the frame; otherwise it says so and exits 1.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "captured_frame.h"
#include "render/scene_renderer.h"
#include "replay_shaders.h"
#include "scene/demo_scene.h"
#include "scene/scene_io.h"
#include "tessera/pipeline.h"

namespace {

using namespace tessera;

struct Args {
    int width = 1920, height = 1080;
    int rounds = 7;
    int tile_size = 64;
    std::vector<std::string> scenes;
};

[[noreturn]] void usage(const std::string& message) {
    std::fprintf(stderr,
                 "tessera-shading-limit: %s\n"
                 "usage: tessera-shading-limit [--size WxH] [--rounds R] [--tile T] [SCENE ...]\n",
                 message.c_str());
    std::exit(2);
}

int parse_int(const std::string& v, const char* option, int lo, int hi) {
    char* end = nullptr;
    const long n = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || n < lo || n > hi)
        usage(std::string(option) + " wants an integer in [" + std::to_string(lo) + ", " +
              std::to_string(hi) + "], got '" + v + "'");
    return int(n);
}

Args parse_args(int argc, char** argv) {
    Args a;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage(arg + " wants a value");
            return argv[++i];
        };
        if (arg == "--size") {
            const std::string v = value();
            const size_t x = v.find('x');
            if (x == std::string::npos) usage("--size wants WxH, got '" + v + "'");
            a.width = parse_int(v.substr(0, x), "--size", 1, kMaxImageSize);
            a.height = parse_int(v.substr(x + 1), "--size", 1, kMaxImageSize);
        } else if (arg == "--rounds") {
            a.rounds = parse_int(value(), "--rounds", 1, 1000);
        } else if (arg == "--tile") {
            a.tile_size = parse_int(value(), "--tile", 8, 256);
        } else if (arg == "--help" || arg == "-h") {
            std::printf(
                "usage: tessera-shading-limit [--size WxH] [--rounds R] [--tile T] "
                "[SCENE ...]\n");
            std::exit(0);
        } else if (!arg.empty() && arg[0] == '-') {
            usage("unknown option " + arg);
        } else {
            a.scenes.push_back(arg);
        }
    }
    if (a.scenes.empty()) a.scenes.push_back("demo");
    return a;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

uint32_t packed(const Rgba8& c) {
    uint32_t p;
    std::memcpy(&p, &c, 4);
    return p;
}

struct Measured {
    uint64_t visible = 0, fragments = 0, calls = 0, limit_calls = 0;
    double lanes = 0;  // the pipeline's lane utilisation
    double fragment_ms = 0, main_pass_ms = 0, limit_ms = 0, ratio = 0;
};

// Captures the main pass's visible fragments, drawn by `pipeline` into targets of its own; the
// capture's picture goes to `picture`.
Result<bench::CapturedFrame> capture(render::SceneRenderer& renderer, Pipeline& pipeline,
                                     ColorImage& picture) {
    const render::RenderSettings& s = renderer.settings();
    Result<DepthImage> depth = DepthImage::create(s.width, s.height);
    if (!depth.ok()) return depth.status();
    picture.clear(vec4(s.background.x, s.background.y, s.background.z, 1.0f));
    depth->clear(1.0f);
    std::optional<bench::CapturedFrame> frame;
    int draw = 0;
    Result<DrawStats> drawn = renderer.for_each_main_draw(
        [&](const auto& shader, const render::DrawBatch& batch, const DrawState& state,
            const Framebuffer&) -> Result<DrawStats> {
            using S = std::decay_t<decltype(shader)>;
            if (!frame) frame.emplace(s.width, s.height, S::varying_count);
            if (frame->varying_count != S::varying_count)
                return Status{ErrorCode::invalid_argument,
                              "the frame's draws have different varying counts"};
            const bench::CaptureShader<S> capture{&shader, &*frame, draw++};
            return pipeline.draw(capture, std::span<const render::RenderVertex>(batch.vertices),
                                 std::span<const uint32_t>(batch.indices),
                                 render::instances_of(batch), state,
                                 Framebuffer{&picture, &depth.value()});
        });
    if (!drawn.ok()) return drawn.status();
    if (!frame) frame.emplace(s.width, s.height, 0);
    return std::move(*frame);
}

int measure(const std::string& name, const Args& args) {
    Result<scene::Scene> scene =
        name == "demo" ? Result<scene::Scene>(scene::make_demo_scene()) : scene::load_scene(name);
    if (!scene.ok()) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), scene.status().message().c_str());
        return 1;
    }
    render::RenderSettings settings;
    settings.width = args.width;
    settings.height = args.height;
    settings.threads = 1;
    Result<render::SceneRenderer> renderer = render::SceneRenderer::create(*scene, settings);
    PipelineConfig config;
    config.threads = 1;
    config.tile_size = args.tile_size;
    Result<Pipeline> pipeline = Pipeline::create(config);
    if (!renderer.ok() || !pipeline.ok()) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(),
                     (!renderer.ok() ? renderer.status() : pipeline.status()).message().c_str());
        return 1;
    }
    if (Result<render::FrameStats> f = renderer->render(&*pipeline); !f.ok()) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), f.status().message().c_str());
        return 1;
    }

    Result<ColorImage> picture = ColorImage::create(args.width, args.height);
    if (!picture.ok()) return 1;
    Result<bench::CapturedFrame> frame = capture(*renderer, *pipeline, *picture);
    if (!frame.ok()) {
        std::fprintf(stderr, "%s: capture: %s\n", name.c_str(), frame.status().message().c_str());
        return 1;
    }
    const int lanes = simd::isa_lanes(pipeline->isa());
    std::vector<std::unique_ptr<bench::PreparedDraw>> draws;
    int draw = 0;
    (void)renderer->for_each_main_draw(
        [&](const auto& shader, const render::DrawBatch&, const DrawState&, const Framebuffer&) {
            using S = std::decay_t<decltype(shader)>;
            draws.push_back(bench::IsaReplayKernels<S>::for_lanes(lanes).prepare(
                &shader, *frame, draw++, args.tile_size));
            return Result<DrawStats>(DrawStats{});
        });

    Measured m;
    for (int32_t d : frame->draw) m.visible += d >= 0 ? 1 : 0;
    for (const auto& d : draws) m.limit_calls += d->call_count();
    std::vector<double> fragment_ms, main_ms, limit_ms, ratios;
    for (int r = 0; r < args.rounds; ++r) {
        pipeline->reset_counters();
        const auto t0 = std::chrono::steady_clock::now();
        if (Result<DrawStats> s = renderer->render_main_pass(&*pipeline); !s.ok()) return 1;
        const auto t1 = std::chrono::steady_clock::now();
        for (const auto& d : draws) d->run();
        const auto t2 = std::chrono::steady_clock::now();
        const PipelineCounters& c = pipeline->counters();
        fragment_ms.push_back(c.fragment_ms);
        main_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        limit_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
        ratios.push_back(fragment_ms.back() / limit_ms.back());
        m.fragments = c.fragments_shaded;
        m.calls = c.shader_calls;
        m.lanes = c.lane_utilisation();
    }
    m.fragment_ms = median(fragment_ms);
    m.main_pass_ms = median(main_ms);
    m.limit_ms = median(limit_ms);
    m.ratio = median(ratios);

    // The loop shaded what the frame shows, and the capture drew what the pipeline drew.
    const ColorImage& shown = renderer->color();
    std::vector<uint32_t> replayed(size_t(args.width) * size_t(args.height), 0);
    for (const auto& d : draws) d->write_colours(replayed.data());
    uint64_t replay_wrong = 0, capture_wrong = 0, packed_pixels = 0;
    for (const auto& d : draws) packed_pixels += d->pixel_count();
    for (int y = 0; y < args.height; ++y)
        for (int x = 0; x < args.width; ++x) {
            const size_t p = size_t(y) * size_t(args.width) + size_t(x);
            if (frame->draw[p] >= 0 && replayed[p] != packed(shown.at(x, y))) ++replay_wrong;
            if (!(picture->at(x, y) == shown.at(x, y)) && capture_wrong++ < 8) {
                const Rgba8 a = picture->at(x, y), b = shown.at(x, y);
                std::fprintf(stderr, "  (%d, %d): capture %d %d %d, frame %d %d %d\n", x, y, a.r,
                             a.g, a.b, b.r, b.g, b.b);
            }
        }

    std::printf("| %s | %s | %d | %llu | %llu | %.3f | %.2f | %.2f | %.2f | %.2f | %.3f |\n",
                name.c_str(), simd::isa_name(pipeline->isa()), lanes, (unsigned long long)m.visible,
                (unsigned long long)m.fragments, m.lanes, m.main_pass_ms, m.fragment_ms, m.limit_ms,
                m.ratio,
                m.limit_calls ? double(m.visible) / double(m.limit_calls * uint64_t(lanes)) : 0.0);
    std::fflush(stdout);
    int status = 0;
    if (packed_pixels != m.visible) {
        std::fprintf(stderr, "%s: %llu visible pixels but %llu replayed\n", name.c_str(),
                     (unsigned long long)m.visible, (unsigned long long)packed_pixels);
        status = 1;
    }
    if (replay_wrong) {
        std::fprintf(stderr, "%s: the loop's colour differs from the frame's at %llu pixels\n",
                     name.c_str(), (unsigned long long)replay_wrong);
        status = 1;
    }
    if (capture_wrong) {
        std::fprintf(stderr, "%s: the capture's picture differs from the frame at %llu pixels\n",
                     name.c_str(), (unsigned long long)capture_wrong);
        status = 1;
    }
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    const Args args = parse_args(argc, argv);
    std::printf("%dx%d, 1 thread, %d rounds, tile %d; times are medians (ms)\n\n", args.width,
                args.height, args.rounds, args.tile_size);
    std::printf(
        "| scene | ISA | lanes | visible pixels | fragments shaded | lane use | main pass | "
        "fragment stage | shading limit | fragment / limit | limit lane use |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    int status = 0;
    for (const std::string& scene : args.scenes) status |= measure(scene, args);
    return status;
}
