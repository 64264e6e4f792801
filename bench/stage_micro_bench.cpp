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
// worker's faces, bins and vertex cache fill its L2 cache), of one workload at 1920x1080
// (workload:0 triangles of ~3 px at random places, the front end's case; workload:1 triangles
// of ~2,000 px, the back end's; for the vertex stage also workload:2, small triangles facing
// away, all culled, and workload:3, small triangles with a corner behind the near plane, all
// clipped), with the kernels and rasterizer of one ISA (isa:0 scalar, 1 sse4, 2 avx2,
// 3 avx512; skipped where the CPU lacks it). Every benchmark runs its stage once before timing,
// so that buffers have grown. A regression in one stage shows in its own benchmark only.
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

#include "stage_shader.h"

namespace {

using namespace tessera;
using namespace tessera::detail;

constexpr int kWidth = 1920, kHeight = 1080;

using bench::StageShader;

struct Workload {
    std::vector<vec4> vertices;
    std::vector<uint32_t> indices;
};

enum class Facing { front, back };

// `count` triangles of about `size` x `size` / 2 pixels at random places of the target, facing
// the viewer or away from it; with `cross_near`, each has one corner behind the near plane, so
// that every triangle goes through the clipper.
Workload soup(int count, float size, Facing facing = Facing::front, bool cross_near = false) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> pos(-1.0f, 1.0f);
    Workload w;
    const float dx = 2.0f * size / float(kWidth), dy = 2.0f * size / float(kHeight);
    for (int i = 0; i < count; ++i) {
        const float x = pos(rng), y = pos(rng), z = pos(rng) * 0.9f;
        const float jx = 1.0f + 0.3f * pos(rng), jy = 1.0f + 0.3f * pos(rng);
        w.vertices.push_back({x, y, cross_near ? -1.5f : z, 1});
        w.vertices.push_back({x + dx * jx, y, z, 1});
        w.vertices.push_back({x, y + dy * jy, z, 1});
        const uint32_t base = uint32_t(3 * i);
        if (facing == Facing::front) {
            w.indices.insert(w.indices.end(), {base, base + 1, base + 2});
        } else {
            w.indices.insert(w.indices.end(), {base, base + 2, base + 1});
        }
    }
    return w;
}

// 0: small triangles (the front end's case), 1: large ones (the back end's), 2: small ones
// facing away (all culled), 3: small ones crossing the near plane (all clipped).
const Workload& workload(int which) {
    static const Workload small = soup(100000, 2.5f);
    static const Workload large = soup(20000, 63.0f);
    static const Workload back = soup(100000, 2.5f, Facing::back);
    static const Workload clipped = soup(100000, 2.5f, Facing::front, true);
    const Workload* all[] = {&small, &large, &back, &clipped};
    return *all[which];
}

constexpr simd::Isa kIsas[] = {simd::Isa::scalar, simd::Isa::sse4, simd::Isa::avx2,
                               simd::Isa::avx512};

// The ISA of argument 1; false (and the benchmark skipped) when this CPU lacks it.
bool isa_of(benchmark::State& state, simd::Isa& isa) {
    isa = kIsas[state.range(1)];
    if (simd::cpu_supports(isa)) return true;
    state.SkipWithError((std::string("this CPU has no ") + simd::isa_name(isa)).c_str());
    return false;
}

// One worker's pipeline state for one batch holding the whole workload, brought to the phase
// each benchmark starts from.
class StageRig {
  public:
    StageRig(const Workload& w, simd::Isa isa)
        : kernels_(detail::IsaKernels<StageShader>::for_lanes(simd::isa_lanes(isa))),
          work_(w),
          triangles_(std::min(
              w.indices.size() / 3,
              default_batch_triangles(
                  1, sizeof(RasterFace) + kStride + 3 * 4 * (4 + StageShader::varying_count)))),
          context_(std::make_unique<PipelineContext>(PipelineConfig{1, 64, 0}, isa)),
          color_(ColorImage::create(kWidth, kHeight).value()),
          depth_(DepthImage::create(kWidth, kHeight).value()),
          shape_(TargetShape::for_draw(kWidth, kHeight, DrawState{})) {
        DrawMemoryPlan plan = plan_draw_memory(*context_, kWidth, kHeight, triangles_, triangles_,
                                               StageShader::varying_count, kStride);
        prepare_draw(*context_, kWidth, kHeight, plan);
        depth_.clear(1.0f);
    }

    static constexpr size_t kStride = shading_stride<StageShader::varying_count>();

    WorkerState& worker() { return context_->workers[0]; }
    BatchSlot& batch() { return *context_->slots[0]; }
    BinnedChunk& chunk() { return batch().chunks[0]; }
    TileQueue& queue() { return batch().queue; }

    // Vertex stage and binning, from an empty batch.
    void vertex_and_bin_all() {
        reset_batches(*context_);
        worker().cache_tags.assign(kVertexCacheSize, kNoVertex);
        stats_ = {};
        worker().vertex_ms = worker().binning_ms = 0;
        vertex_and_bin(kernels_, &shader_, work_.vertices.data(), indices_, 0, triangles_, 0,
                       DrawState{}, shape_, context_->grid, chunk(), queue(), worker(), stats_);
    }

    // Binning again over the same faces: bins and the tile queue emptied, faces kept.
    void rebin_all() {
        BinnedChunk& c = chunk();
        for (uint32_t tile : c.binned_tiles) c.bins[tile].clear();
        c.binned_tiles.clear();
        TileQueue& q = queue();
        const uint32_t active = q.size.load();
        for (uint32_t i = 0; i < active; ++i) q.queued[q.tiles[i]].store(0);
        q.size.store(0);
        for (size_t i = 0; i < c.faces.size(); ++i)
            bin_face(c.faces.raster[i], uint32_t(i), context_->grid, c, q, worker());
    }

    // Rasterization again of every active tile: coverage masks emptied, bins kept.
    void rasterize_all() {
        TileQueue& q = queue();
        worker().coverage.clear();
        const uint32_t active = q.size.load();
        for (uint32_t i = 0; i < active; ++i) q.masks[q.tiles[i]].clear();
        for (uint32_t i = 0; i < active; ++i)
            rasterize_tile(*context_, q.tiles[i], shape_, false, batch(), worker());
    }

    // The fragment stage over every active tile (depth LESS with writes, colour writes).
    void shade_all() {
        TileQueue& q = queue();
        const Framebuffer target{&color_, &depth_};
        const ShaderKernels::TileKernel shade_tile =
            choose_tile_kernel(kernels_, DrawState{}, target);
        const BlendState no_blending;
        const TileJob job{batch().chunk_faces.data(),
                          context_->grid.tile_size,
                          &target,
                          DepthFunc::less,
                          {&no_blending, &no_blending, &no_blending, &no_blending},
                          DepthBounds{},
                          nullptr,
                          true};
        const uint32_t active = q.size.load();
        for (uint32_t i = 0; i < active; ++i)
            shade_tile(&shader_, job, q.masks[q.tiles[i]], worker().shaded);
    }

    void clear_depth() { depth_.clear(1.0f); }
    size_t triangles() const { return triangles_; }

  private:
    const ShaderKernels& kernels_;  // the rig's ISA's
    DrawStats stats_;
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
    simd::Isa isa;
    if (!isa_of(state, isa)) return;
    StageRig rig(workload(int(state.range(0))), isa);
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
    state.counters["faces"] = double(rig.chunk().faces.size());
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rig.triangles()));
}
BENCHMARK(BM_Stage_VertexAndBin)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1, 2, 3}})
    ->ArgNames({"workload", "isa"})
    ->Unit(benchmark::kMillisecond);

void BM_Stage_Binning(benchmark::State& state) {
    simd::Isa isa;
    if (!isa_of(state, isa)) return;
    StageRig rig(workload(int(state.range(0))), isa);
    rig.vertex_and_bin_all();
    rig.rebin_all();
    for (auto _ : state) rig.rebin_all();
    state.counters["bin_entries_per_face"] = double(rig.worker().bin_entries) /
                                             double(state.iterations() + 1) /
                                             double(std::max<size_t>(1, rig.chunk().faces.size()));
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rig.chunk().faces.size()));
}
BENCHMARK(BM_Stage_Binning)
    ->ArgsProduct({{0, 1}, {0, 1, 2, 3}})
    ->ArgNames({"workload", "isa"})
    ->Unit(benchmark::kMillisecond);

void BM_Stage_Rasterize(benchmark::State& state) {
    simd::Isa isa;
    if (!isa_of(state, isa)) return;
    StageRig rig(workload(int(state.range(0))), isa);
    rig.vertex_and_bin_all();
    rig.rasterize_all();
    const uint64_t masks0 =
        rig.worker().masks_tile + rig.worker().masks_block + rig.worker().masks_partial;
    for (auto _ : state) rig.rasterize_all();
    const uint64_t masks =
        rig.worker().masks_tile + rig.worker().masks_block + rig.worker().masks_partial - masks0;
    state.counters["masks"] = double(masks) / double(state.iterations());
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rig.chunk().faces.size()));
}
BENCHMARK(BM_Stage_Rasterize)
    ->ArgsProduct({{0, 1}, {0, 1, 2, 3}})
    ->ArgNames({"workload", "isa"})
    ->Unit(benchmark::kMillisecond);

void BM_Stage_Fragment(benchmark::State& state) {
    simd::Isa isa;
    if (!isa_of(state, isa)) return;
    StageRig rig(workload(int(state.range(0))), isa);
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
BENCHMARK(BM_Stage_Fragment)
    ->ArgsProduct({{0, 1}, {0, 1, 2, 3}})
    ->ArgNames({"workload", "isa"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
