// Whole frames of the demo scene (the seed's workload: ~33k triangles, per-pixel lighting,
// a 1024x1024 shadow pass, 1920x1080) through the fast pipeline, against thread count, tile size,
// batch size; and the reference pipeline for scale. Counters give the stage breakdown.
#include <benchmark/benchmark.h>

#include "render/scene_renderer.h"
#include "scene/demo_scene.h"

namespace {

using namespace tessera;

const scene::Scene& demo_scene() {
    static const scene::Scene s = scene::make_demo_scene();
    return s;
}

// The demo frame as tessera-render draws it by default (1920x1080, lit, 1024 shadow map).
Result<render::SceneRenderer> demo_frame() {
    return render::SceneRenderer::create(demo_scene(), render::RenderSettings{});
}

void report_stages(benchmark::State& state, const Pipeline& pipeline) {
    const PipelineCounters& c = pipeline.counters();
    const double frames = double(state.iterations());
    const double total = c.vertex_ms + c.binning_ms + c.raster_ms + c.fragment_ms;
    state.counters["vertex_ms"] = c.vertex_ms / frames;
    state.counters["binning_ms"] = c.binning_ms / frames;
    state.counters["raster_ms"] = c.raster_ms / frames;
    state.counters["fragment_ms"] = c.fragment_ms / frames;
    state.counters["front_share"] = total > 0 ? (c.vertex_ms + c.binning_ms) / total : 0;
    state.counters["cache_hit"] = c.vertex_cache_hit_rate();
}

void run_demo_frame(benchmark::State& state, PipelineConfig config) {
    auto pipeline = Pipeline::create(config);
    auto frame = demo_frame();
    if (!pipeline.ok() || !frame.ok()) {
        state.SkipWithError("setup failed");
        return;
    }
    (void)frame->render(&pipeline.value());  // warm caches and buffers
    pipeline->reset_counters();
    for (auto _ : state) {
        if (!frame->render(&pipeline.value()).ok()) state.SkipWithError("render failed");
    }
    report_stages(state, *pipeline);
    state.counters["threads"] = pipeline->thread_count();
}

void BM_DemoFrame_Threads(benchmark::State& state) {
    run_demo_frame(state, {int(state.range(0)), 64, 0});
}
BENCHMARK(BM_DemoFrame_Threads)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_DemoFrame_TileSize(benchmark::State& state) {
    run_demo_frame(state, {0, int(state.range(0)), 0});
}
BENCHMARK(BM_DemoFrame_TileSize)
    ->Arg(16)
    ->Arg(32)
    ->Arg(64)
    ->Arg(128)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_DemoFrame_Batch(benchmark::State& state) {
    run_demo_frame(state, {0, 64, int(state.range(0))});
}
BENCHMARK(BM_DemoFrame_Batch)
    ->Arg(256)
    ->Arg(1024)
    ->Arg(4096)
    ->Arg(16384)
    ->Arg(65536)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_DemoFrame_Reference(benchmark::State& state) {
    auto frame = demo_frame();
    for (auto _ : state) {
        if (!frame->render(nullptr).ok()) state.SkipWithError("render failed");
    }
}
BENCHMARK(BM_DemoFrame_Reference)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace
