// tessera-render: renders a glTF or OBJ scene, or the built-in demo, to a PNG, exactly as
// ../shared/render-contract.md specifies, and reports frame times and the pipeline's counters.
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

#include "frame_report.h"
#include "options.h"
#include "progress.h"
#include "render/scene_renderer.h"
#include "run_outputs.h"
#include "scene/demo_scene.h"
#include "scene/scene_io.h"
#include "tessera/io/image_io.h"

namespace {

using namespace tessera;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

int fail(const std::string& message) {
    std::fprintf(stderr, "tessera-render: %s\n", message.c_str());
    return 1;
}

void warn(const std::string& message) {
    std::fprintf(stderr, "tessera-render: warning: %s\n", message.c_str());
}

Result<scene::Scene> load(const cli::Options& o) {
    const cli::SlowStepNotice notice(o.scene.empty() ? "building the demo scene"
                                                     : "loading " + o.scene);
    if (o.scene.empty()) return scene::make_demo_scene();
    return scene::load_scene(o.scene, o.load);
}

// Renders the frames, timing each; the counters are per frame.
Status render_frames(const cli::Options& o, render::SceneRenderer& renderer, Pipeline* pipeline,
                     cli::FrameTimes& times) {
    cli::Progress progress;
    for (int f = 0; f < o.frames; ++f) {
        if (pipeline) pipeline->reset_counters();
        const Clock::time_point start = Clock::now();
        Result<render::FrameStats> stats = renderer.render(pipeline);
        if (!stats.ok()) return stats.status();
        times.frame_ms.push_back(ms_since(start));
        times.stats.push_back(*stats);
        if (pipeline) times.counters.push_back(pipeline->counters());
        progress.update("frame " + std::to_string(f + 1) + "/" + std::to_string(o.frames));
    }
    return Status::success();
}

int run(const cli::Options& o) {
    const Clock::time_point load_start = Clock::now();
    Result<scene::Scene> scene = load(o);
    if (!scene.ok()) return fail(scene.status().message());
    for (const std::string& w : scene->warnings) warn(w);
    if (Status s = scene::validate(*scene); !s.ok())
        return fail(cli::scene_error_message(o, s, true));
    cli::RunOutputs outputs;
    if (Status s = outputs.stage_scene(o, *scene); !s.ok()) return fail(s.message());

    Result<render::SceneRenderer> renderer = [&] {
        const cli::SlowStepNotice notice("preparing the scene for drawing");
        return render::SceneRenderer::create(*scene, o.render);
    }();
    // The renderer knows sizes, not files: the message says which scene does not fit.
    if (!renderer.ok()) return fail(cli::scene_error_message(o, renderer.status(), false));
    for (const std::string& w : renderer->camera().warnings) warn(w);
    const double load_ms = ms_since(load_start);

    std::optional<Pipeline> pipeline;
    if (!o.reference) {
        PipelineConfig config{o.threads, o.tile_size, o.batch_triangles};
        config.memory_budget_bytes = size_t(o.memory_limit);
        Result<Pipeline> p = Pipeline::create(config);
        if (!p.ok()) return fail(p.status().message());
        pipeline.emplace(std::move(p.value()));
    }
    cli::FrameTimes times;
    if (Status s = render_frames(o, *renderer, pipeline ? &*pipeline : nullptr, times); !s.ok())
        return fail(s.message());

    if (Status s = outputs.stage_image(o, renderer->color()); !s.ok()) return fail(s.message());
    cli::RunInfo info;
    info.options = &o;
    info.scene_name = o.scene.empty() ? "demo" : o.scene;
    info.threads = pipeline ? pipeline->thread_count() : 1;
    info.isa = pipeline ? pipeline->isa() : simd::Isa::scalar;
    info.triangles_in = renderer->triangle_count();
    info.load_ms = load_ms;
    std::fputs(cli::summary(info, times).c_str(), stderr);
    if (Status s = outputs.stage_stats(o, info, times); !s.ok()) return fail(s.message());
    if (Status s = outputs.commit(*scene, "tessera-render"); !s.ok()) return fail(s.message());
    if (o.out.empty() && o.stats.empty() && o.save_scene.empty())
        std::fprintf(stderr, "tessera-render: no --out given, so no image was written\n");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    cli::Options options;
    bool help = false;
    if (auto error = cli::parse_options(argc, argv, options, help)) {
        std::fprintf(stderr, "tessera-render: %s\n(try tessera-render --help)\n",
                     error->message.c_str());
        return 2;
    }
    if (help) {
        std::fputs(cli::help_text(), stdout);
        return 0;
    }
    return run(options);
}
