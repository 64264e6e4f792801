// The fast pipeline's stages one at a time, each timed alone on one worker, driven through the
// library's internal interfaces (src/pipeline, src/bin, src/raster) and the shader's kernel
// table (include/tessera/kernel/) exactly as the batch loop (src/pipeline/draw_loop.cpp) drives
// them:
//
//   BM_Stage_VertexAndBin  vertex_and_bin: vertex cache, vertex shader, clipping, fixed-point
//                          setup, face buffer, then binning (the vertex_ms counter is the
//                          vertex part alone, as the library's own timer measures it)
//   BM_Stage_Binning       bin_face over an already set-up face buffer
//   BM_Stage_Rasterize     rasterize_tile over already binned tiles: 8x8 blocks, coverage masks
//   BM_Stage_Fragment      the tile kernel over already rasterized tiles: early depth test,
//                          interpolation, the fragment shader, masked writes
//
// Each runs on one batch of the size the pipeline picks by itself (default_batch_triangles: a
// worker's faces, bins and vertex cache fill its L2 cache), of one of two workloads at
// 1920x1080: /0 triangles of ~3 px at random places (the front end's case) and /1 triangles of
// ~2,000 px (the back end's case). Every benchmark runs its stage once before timing, so that
// buffers have grown. A regression in one stage shows in its own benchmark only.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "bin/binner.h"
#include "pipeline/draw_loop.h"
#include "pipeline/memory_plan.h"
#include "raster/rasterizer.h"
#include "tessera/image.h"
#include "tessera/math/mat4.h"
#include "tessera/pipeline.h"

namespace {

using namespace tessera;
using namespace tessera::detail;

constexpr int kWidth = 1920, kHeight = 1080;

// A little of the lit shader's work: a matrix per vertex, a normalised direction and a
// diffuse term per fragment.
struct StageShader {
    using Vertex = vec4;
    static constexpr int varying_count = 4;
    mat4 transform = mat4::identity();
    VertexOutput<4> vertex(const Vertex& v) const {
        return {transform * v, {v.x, v.y, v.z + 2.0f, 1.0f}};
    }
    template <int N>
    void fragment(const FragmentInput<N, 4>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        const Vec3<F> n = normalize(in.vec3_at(0));
        const F diffuse = max(dot(n, Vec3<F>(F(0.3f), F(0.5f), F(0.8f))), F(0.0f));
        out.color = Vec4<F>(diffuse, diffuse * F(0.8f), in[3] * F(0.5f), F(1.0f));
    }
};

struct Workload {
    std::vector<vec4> vertices;
    std::vector<uint32_t> indices;
};

// `count` triangles of about `size` x `size` / 2 pixels at random places of the target.
Workload soup(int count, float size) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> pos(-1.0f, 1.0f);
    Workload w;
    const float dx = 2.0f * size / float(kWidth), dy = 2.0f * size / float(kHeight);
    for (int i = 0; i < count; ++i) {
        const float x = pos(rng), y = pos(rng), z = pos(rng) * 0.9f;
        const float jx = 1.0f + 0.3f * pos(rng), jy = 1.0f + 0.3f * pos(rng);
        w.vertices.push_back({x, y, z, 1});
        w.vertices.push_back({x + dx * jx, y, z, 1});
        w.vertices.push_back({x, y + dy * jy, z, 1});
        for (int k = 0; k < 3; ++k) w.indices.push_back(uint32_t(3 * i + k));
    }
    return w;
}

const Workload& workload(int which) {
    static const Workload small = soup(100000, 2.5f);
    static const Workload large = soup(20000, 63.0f);
    return which == 0 ? small : large;
}

// One worker's pipeline state for one batch holding the whole workload, brought to the phase
// each benchmark starts from.
class StageRig {
  public:
    explicit StageRig(const Workload& w)
        : work_(w),
          triangles_(std::min(
              w.indices.size() / 3,
              default_batch_triangles(
                  1, sizeof(RasterFace) + kStride + 3 * 4 * (4 + StageShader::varying_count)))),
          context_(
              std::make_unique<PipelineContext>(PipelineConfig{1, 64, 0}, simd::best_cpu_isa())),
          color_(ColorImage::create(kWidth, kHeight).value()),
          depth_(DepthImage::create(kWidth, kHeight).value()),
          shape_{kWidth, kHeight, ClipSpace::for_target(kWidth, kHeight)} {
        prepare_draw(*context_, kWidth, kHeight, StageShader::varying_count, kStride);
        depth_.clear(1.0f);
    }

    static constexpr size_t kStride = shading_stride<StageShader::varying_count>();
    static constexpr const ShaderKernels& kKernels = kShaderKernels<StageShader>;

    WorkerState& worker() { return context_->workers[0]; }
    TileGrid& grid() { return context_->grid; }

    // Vertex stage and binning, from an empty batch.
    void vertex_and_bin_all() {
        begin_batch(*context_);
        worker().cache_tags.assign(kVertexCacheSize, kNoVertex);
        worker().stats = {};
        vertex_and_bin(kKernels, &shader_, work_.vertices.data(), indices_, 0, triangles_,
                       DrawState{}, shape_, worker(), grid());
    }

    // Binning again over the same faces: bins and the tile queue emptied, faces kept.
    void rebin_all() {
        WorkerState& w = worker();
        for (uint32_t tile : w.binned_tiles) w.bins[tile].clear();
        w.binned_tiles.clear();
        TileGrid& g = grid();
        const uint32_t active = g.queue_size.load();
        for (uint32_t i = 0; i < active; ++i) g.queued[g.queue[i]].store(0);
        g.queue_size.store(0);
        for (size_t i = 0; i < w.faces.size(); ++i) bin_face(w.faces.raster[i], uint32_t(i), w, g);
    }

    // Rasterization again of every active tile: coverage masks emptied, bins kept.
    void rasterize_all() {
        TileGrid& g = grid();
        worker().coverage.clear();
        const uint32_t active = g.queue_size.load();
        for (uint32_t i = 0; i < active; ++i) g.masks[g.queue[i]].clear();
        for (uint32_t i = 0; i < active; ++i) rasterize_tile(g.queue[i], *context_, worker());
    }

    // The fragment stage over every active tile (depth LESS with writes, colour writes).
    void shade_all() {
        TileGrid& g = grid();
        const Framebuffer target{&color_, &depth_};
        const ShaderKernels::TileKernel shade_tile =
            choose_tile_kernel(kKernels, DrawState{}, target);
        const TileJob job{context_->worker_faces.data(), g.tile_size, &target, DepthFunc::less};
        const uint32_t active = g.queue_size.load();
        for (uint32_t i = 0; i < active; ++i)
            shade_tile(&shader_, job, g.masks[g.queue[i]], worker().shaded);
    }

    void clear_depth() { depth_.clear(1.0f); }
    size_t triangles() const { return triangles_; }

  private:
    const Workload& work_;
    Indices indices_{std::span<const uint32_t>(work_.indices)};
    size_t triangles_;  // the batch: the workload's first triangles
    std::unique_ptr<PipelineContext> context_;
    StageShader shader_;
    ColorImage color_;
    DepthImage depth_;
    TargetShape shape_;
};

void BM_Stage_VertexAndBin(benchmark::State& state) {
    StageRig rig(workload(int(state.range(0))));
    rig.vertex_and_bin_all();
    double vertex_ms = 0, binning_ms = 0;
    for (auto _ : state) {
        rig.vertex_and_bin_all();
        vertex_ms += rig.worker().vertex_ms;
        binning_ms += rig.worker().binning_ms;
    }
    const double n = double(state.iterations());
    state.counters["vertex_ms"] = vertex_ms / n;
    state.counters["binning_ms"] = binning_ms / n;
    state.counters["faces"] = double(rig.worker().faces.size());
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rig.triangles()));
}
BENCHMARK(BM_Stage_VertexAndBin)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Stage_Binning(benchmark::State& state) {
    StageRig rig(workload(int(state.range(0))));
    rig.vertex_and_bin_all();
    rig.rebin_all();
    for (auto _ : state) rig.rebin_all();
    state.counters["bin_entries_per_face"] = double(rig.worker().bin_entries) /
                                             double(state.iterations() + 1) /
                                             double(std::max<size_t>(1, rig.worker().faces.size()));
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rig.worker().faces.size()));
}
BENCHMARK(BM_Stage_Binning)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Stage_Rasterize(benchmark::State& state) {
    StageRig rig(workload(int(state.range(0))));
    rig.vertex_and_bin_all();
    rig.rasterize_all();
    const uint64_t masks0 =
        rig.worker().masks_tile + rig.worker().masks_block + rig.worker().masks_partial;
    for (auto _ : state) rig.rasterize_all();
    const uint64_t masks =
        rig.worker().masks_tile + rig.worker().masks_block + rig.worker().masks_partial - masks0;
    state.counters["masks"] = double(masks) / double(state.iterations());
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rig.worker().faces.size()));
}
BENCHMARK(BM_Stage_Rasterize)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Stage_Fragment(benchmark::State& state) {
    StageRig rig(workload(int(state.range(0))));
    rig.vertex_and_bin_all();
    rig.rasterize_all();
    rig.shade_all();
    const uint64_t fragments0 = rig.worker().shaded.fragments;
    for (auto _ : state) {
        state.PauseTiming();
        rig.clear_depth();
        state.ResumeTiming();
        rig.shade_all();
    }
    const uint64_t fragments = rig.worker().shaded.fragments - fragments0;
    state.counters["fragments"] = double(fragments) / double(state.iterations());
    state.SetItemsProcessed(int64_t(fragments));
}
BENCHMARK(BM_Stage_Fragment)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
