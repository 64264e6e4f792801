// tessera-render: renders a glTF or OBJ scene, or the built-in demo, to a PNG, exactly as
// ../shared/render-contract.md specifies, and reports frame times and the pipeline's counters.
#include <chrono>
#include <cstdio>
#include <future>
#include <new>
#include <optional>
#include <string>
#include <system_error>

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
    scene::LoadOptions load = o.load;
    load.keep_encoded_images = !o.save_scene.empty();
    return scene::load_scene(o.scene, load);
}

// Renders one frame, timed, with its own counters.
Status render_timed_frame(render::SceneRenderer& renderer, Pipeline* pipeline,
                          cli::FrameTimes& times) {
    if (pipeline) pipeline->reset_counters();
    const Clock::time_point start = Clock::now();
    Result<render::FrameStats> stats = renderer.render(pipeline);
    if (!stats.ok()) return stats.status();
    times.frame_ms.push_back(ms_since(start));
    times.stats.push_back(*stats);
    if (pipeline) times.counters.push_back(pipeline->counters());
    return Status::success();
}

// Renders the frames, timing each; the counters are per frame.
Status render_frames(const cli::Options& o, render::SceneRenderer& renderer, Pipeline* pipeline,
                     cli::FrameTimes& times) {
    cli::Progress progress;
    const Clock::time_point run_start = Clock::now();
    for (int f = 0; f < o.frames; ++f) {
        if (Status s = render_timed_frame(renderer, pipeline, times); !s.ok()) return s;
        progress.update("frame " + std::to_string(f + 1) + "/" + std::to_string(o.frames));
    }
    times.run_seconds = ms_since(run_start) / 1000.0;
    return Status::success();
}

// --turntable: view k is the start camera orbited by 360 k / N degrees. A view's PNG is encoded
// on a thread of its own while the next view renders (from a copy of the picture, two of them
// in turn), so that what either leaves idle of the cores the other can use.
Status render_turntable(const cli::Options& o, render::SceneRenderer& renderer, Pipeline* pipeline,
                        cli::RunOutputs& outputs, cli::FrameTimes& times) {
    const render::ViewCamera start = renderer.camera();
    cli::TurntableTimes turntable;
    turntable.views = o.turntable;
    ColorImage copies[2];
    std::future<Status> encoding;
    Status failed = Status::success();
    const auto finish_encoding = [&] {
        if (!encoding.valid()) return;
        Status s = encoding.get();
        if (failed.ok() && !s.ok()) failed = s;
    };
    cli::Progress progress;
    const Clock::time_point run_start = Clock::now();
    for (int k = 0; k < o.turntable && failed.ok(); ++k) {
        const render::ViewCamera view =
            render::orbit_camera(start, renderer.bounds(), 360.0f * float(k) / float(o.turntable));
        renderer.set_camera(view);
        turntable.eyes.push_back(view.eye);
        if (Status s = render_timed_frame(renderer, pipeline, times); !s.ok()) {
            failed = s;
            break;
        }
        progress.update("view " + std::to_string(k + 1) + "/" + std::to_string(o.turntable));
        if (o.out.empty()) continue;
        ColorImage& copy = copies[k % 2];  // its last reader, view k - 2's encoding, is done
        try {
            copy = renderer.color();
        } catch (const std::bad_alloc&) {
            failed =
                Status{ErrorCode::out_of_memory, "not enough memory to keep a view for encoding"};
            break;
        }
        finish_encoding();  // view k - 1's: one encoding at a time
        if (!failed.ok()) break;
        std::string error;
        const std::string path = cli::view_path(o.out, k, error).value_or(o.out);
        try {
            encoding = std::async(std::launch::async, [&outputs, &o, path, &copy] {
                return outputs.stage_view(o, path, copy);
            });
        } catch (const std::system_error&) {  // no thread to be had: encode here
            if (Status s = outputs.stage_view(o, path, copy); !s.ok()) failed = s;
        }
    }
    finish_encoding();
    turntable.seconds = ms_since(run_start) / 1000.0;
    times.run_seconds = turntable.seconds;
    times.turntable = turntable;
    return failed;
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
        return render::SceneRenderer::create_taking_images(*scene, o.render);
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
    double encode_ms = 0;
    Pipeline* drawing = pipeline ? &*pipeline : nullptr;
    if (o.turntable > 0) {
        if (Status s = render_turntable(o, *renderer, drawing, outputs, times); !s.ok())
            return fail(s.message());
    } else {
        if (Status s = render_frames(o, *renderer, drawing, times); !s.ok())
            return fail(s.message());
        const Clock::time_point encode_start = Clock::now();
        if (Status s = outputs.stage_image(o, renderer->color()); !s.ok()) return fail(s.message());
        encode_ms = o.out.empty() ? 0.0 : ms_since(encode_start);
    }
    cli::RunInfo info;
    info.options = &o;
    info.scene_name = o.scene.empty() ? "demo" : o.scene;
    info.threads = pipeline ? pipeline->thread_count() : 1;
    info.isa = pipeline ? pipeline->isa() : simd::Isa::scalar;
    info.triangles_in = renderer->triangle_count();
    info.load_ms = load_ms;
    info.encode_ms = encode_ms;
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
