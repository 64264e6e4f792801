// The fast pipeline against the reference pipeline on decoded triangle soups: every input is a
// case (decoder below) of up to three draws on one target, drawn once by reference::draw and
// once by Pipeline::draw into separate targets. They must agree exactly on each draw's Status
// code and DrawStats, on every colour pixel, on which fragments were shaded at every pixel, and
// on depth (exactly where the case tests depth, within 1e-6 otherwise). A disagreement prints
// the decoded case and aborts, so libFuzzer keeps the input.
//
// Why exact comparison is fair: colours are flat per draw and per facing (no interpolation);
// coverage is the shared fixed-point setup. Interpolated depth may differ by rounding between
// the pipelines, so when any draw of a case tests depth (a function other than always/never)
// every draw puts its vertices on one depth layer, z = r * w with r a power of two (or 0, +-1):
// clipping keeps z = r * w exactly (clip.cpp computes z and w through the same Plucker terms),
// so each triangle has exactly constant depth and every depth test has one right answer.
//
// The decoder (FuzzedDataProvider; integers come from the end of the input, so the front
// bytes are the vertices and indices and mutating them keeps the configuration):
//   config:   threads 1..4, tile 16/32/64/256, batch 0 (auto)/1/3/1000
//   target:   size class (tiny 1..8 2/8, small 1..48 5/8, large 1..300 1/8), width, height;
//             colour+depth, colour only, depth only, or a depth target one pixel too wide
//             (both pipelines must refuse: mismatch); depth cleared to one of kClearDepths
//   vertices: 1..40, each coordinate one byte: 0..31 a special value (kSpecials: NaN, +-Inf,
//             +-0, denormals, +-1e-30, +-1e30, +-FLT_MAX, ...), 255 four more bytes as raw float
//             bits, else an ordinary value ((b - 144) / 64 for x, y, z; (b - 64) / 48 for w,
//             mostly positive)
//   draws:    1..3, each: cull, depth function, depth write, colour write, discard pattern,
//             depth layer r, u16 or u32 indices, 0..24 triangles (sometimes 1 or 2 extra
//             indices: refused), each index in range or (1 in 32) out of range: the count, a
//             little more, or the type's maximum
//   then one byte more: a quarter of the cases are also drawn on 4-sample colour and depth
//             targets (MSAA) and compared sample for sample (shading once a pixel, so the per-pixel
//             fragment records must agree too); an input with no byte left is one-sample only
#include <fuzzer/FuzzedDataProvider.h>

#include <cfloat>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "tessera/pipeline.h"
#include "tessera/reference.h"

namespace {

using namespace tessera;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kSpecials[32] = {
    std::numeric_limits<float>::quiet_NaN(),
    kInf,
    -kInf,
    0.0f,
    -0.0f,
    std::numeric_limits<float>::denorm_min(),
    -std::numeric_limits<float>::denorm_min(),
    FLT_MIN,
    -FLT_MIN,
    1e-30f,
    -1e-30f,
    1e30f,
    -1e30f,
    FLT_MAX,
    -FLT_MAX,
    1e-7f,
    1.0f,
    -1.0f,
    0.5f,
    -0.5f,
    2.0f,
    -2.0f,
    1e4f,
    -1e4f,
    1e6f,
    -1e6f,
    0.99999994f,
    1.0000001f,
    4096.0f,
    -4096.0f,
    1e15f,
    -1e15f,
};
// Depth layers r (z = r * w): exact under clipping (see the top of the file).
constexpr float kLayers[8] = {0.0f, 0.5f, -0.5f, 0.25f, -0.25f, 1.0f, -1.0f, 0.125f};
constexpr float kClearDepths[6] = {1.0f,  0.0f,   0.5f,
                                   0.75f, 0.625f, std::numeric_limits<float>::quiet_NaN()};
constexpr int kTileSizes[4] = {16, 32, 64, 256};
constexpr int kBatchSizes[4] = {0, 1, 3, 1000};

enum class TargetKind { both, color_only, depth_only, mismatched };

struct DrawCase {
    CullMode cull;
    DepthFunc depth_func;
    bool depth_write, color_write, discard_pattern;
    float layer;
    bool u32;
    std::vector<uint32_t> indices;
};

struct Case {
    PipelineConfig config;
    int width, height;
    TargetKind target;
    float clear_depth;
    std::vector<vec4> vertices;
    std::vector<DrawCase> draws;
    bool flat_depth = false;  // some draw tests depth: every draw uses its layer
    // Also drawn on 4-sample targets (MSAA) and compared sample for sample. Decided by a byte
    // after all the others, so that the committed inputs keep their one-sample case as it was.
    bool also_multisampled = false;
};

float coordinate(FuzzedDataProvider& in, bool is_w) {
    const uint8_t b = in.ConsumeIntegral<uint8_t>();
    if (b < 32) return kSpecials[b];
    if (b == 255) {
        const uint32_t bits = in.ConsumeIntegral<uint32_t>();
        float f;
        std::memcpy(&f, &bits, sizeof f);
        return f;
    }
    return is_w ? float(int(b) - 64) / 48.0f : float(int(b) - 144) / 64.0f;
}

Case decode(const uint8_t* data, size_t size) {
    FuzzedDataProvider in(data, size);
    Case c;
    c.config.threads = in.ConsumeIntegralInRange(1, 4);
    c.config.tile_size = kTileSizes[in.ConsumeIntegralInRange(0, 3)];
    c.config.batch_triangles = kBatchSizes[in.ConsumeIntegralInRange(0, 3)];
    // Mostly small targets: the reference pipeline tests every pixel of each bounding box.
    const int size_class = in.ConsumeIntegralInRange(0, 7);
    const int max_size = size_class < 2 ? 8 : size_class == 7 ? 300 : 48;
    c.width = in.ConsumeIntegralInRange(1, max_size);
    c.height = in.ConsumeIntegralInRange(1, max_size);
    const int target = in.ConsumeIntegralInRange(0, 15);
    c.target = target < 10   ? TargetKind::both
               : target < 12 ? TargetKind::color_only
               : target < 15 ? TargetKind::depth_only
                             : TargetKind::mismatched;
    c.clear_depth = kClearDepths[in.ConsumeIntegralInRange(0, 5)];
    const int draw_count = in.ConsumeIntegralInRange(1, 3);
    for (int d = 0; d < draw_count; ++d) {
        DrawCase draw;
        draw.cull = CullMode(in.ConsumeIntegralInRange(0, 2));
        draw.depth_func = DepthFunc(in.ConsumeIntegralInRange(0, 7));
        draw.depth_write = in.ConsumeBool();
        draw.color_write = in.ConsumeIntegralInRange(0, 3) != 0;
        draw.discard_pattern = in.ConsumeIntegralInRange(0, 3) == 0;
        draw.layer = kLayers[in.ConsumeIntegralInRange(0, 7)];
        draw.u32 = in.ConsumeBool();
        const int triangles = in.ConsumeIntegralInRange(0, 24);
        const int extra =
            in.ConsumeIntegralInRange(0, 15) == 0 ? in.ConsumeIntegralInRange(1, 2) : 0;
        draw.indices.resize(size_t(triangles * 3 + extra));
        c.draws.push_back(std::move(draw));
        if (c.draws.back().depth_func != DepthFunc::always &&
            c.draws.back().depth_func != DepthFunc::never)
            c.flat_depth = true;
    }
    const int vertex_count = in.ConsumeIntegralInRange(1, 40);
    c.vertices.resize(size_t(vertex_count));
    for (vec4& v : c.vertices)
        v = {coordinate(in, false), coordinate(in, false), coordinate(in, false),
             coordinate(in, true)};
    const uint32_t n = uint32_t(vertex_count);
    for (DrawCase& draw : c.draws) {
        const uint32_t type_max = draw.u32 ? 0xffffffffu : 0xffffu;
        for (uint32_t& index : draw.indices) {
            const uint8_t pick = in.ConsumeIntegral<uint8_t>();
            if (pick >= 8) {
                index = pick % n;
            } else if (pick < 4) {
                index = n + pick;  // just past the end
            } else if (pick < 6) {
                index = type_max - (pick - 4);
            } else {
                index = in.ConsumeIntegral<uint32_t>() & type_max;
            }
        }
    }
    c.also_multisampled = in.ConsumeIntegralInRange(0, 3) == 3;  // 0 once the data runs out
    return c;
}

// Flat colour per draw and facing; records per pixel the fragments shaded there.
struct PixelRecord {
    int width = 0, height = 0;
    std::vector<uint32_t> count;
    std::vector<uint64_t> weight;  // sum over fragments of (draw + 1) * (front ? 1 : 2^20)
    uint64_t outside = 0;          // active lanes handed out outside the target
};

struct FuzzVertex {
    vec4 position;
};

struct FuzzShader {
    using Vertex = FuzzVertex;
    static constexpr int varying_count = 1;

    int draw = 0;
    bool flat_depth = false;
    float layer = 0.0f;
    bool discard_pattern = false;
    PixelRecord* record = nullptr;

    VertexOutput<1> vertex(const FuzzVertex& v) const {
        vec4 p = v.position;
        if (flat_depth) p.z = layer * p.w;
        return {p, {p.x}};
    }

    template <int N>
    void fragment(const FragmentInput<N, 1>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        const uint64_t w = uint64_t(draw + 1);
        for (int l = 0; l < N; ++l) {
            if (!in.active.lane(l)) continue;
            const float fx = in.position.x.lane(l), fy = in.position.y.lane(l);
            const int x = int(std::floor(fx)), y = int(std::floor(fy));
            if (x < 0 || y < 0 || x >= record->width || y >= record->height) {
                ++record->outside;
                continue;
            }
            const size_t i = size_t(y) * size_t(record->width) + size_t(x);
            ++record->count[i];
            record->weight[i] += in.front_facing ? w : w << 20;
        }
        if (discard_pattern) {
            const Int<N> x = truncate_to_int(in.position.x), y = truncate_to_int(in.position.y);
            out.discard(((x + y * Int<N>(3)) & Int<N>(3)) == Int<N>(0));
        }
        const float red = float(draw + 1) / 4.0f;
        out.color = {F(red), F(in.front_facing ? 1.0f : 0.5f), F(0.0f), F(1.0f)};
    }
};

struct Frame {
    ColorImage color;
    DepthImage depth, wide_depth;
    PixelRecord record;
    std::vector<Result<DrawStats>> results;

    Frame(const Case& c, int samples) {
        color = std::move(ColorImage::create(c.width, c.height, samples).value());
        depth = std::move(DepthImage::create(c.width, c.height, samples).value());
        color.clear(Rgba8{0, 0, 0, 0});
        depth.clear(c.clear_depth);
        if (c.target == TargetKind::mismatched) {
            wide_depth = std::move(DepthImage::create(c.width + 1, c.height, samples).value());
            wide_depth.clear(c.clear_depth);
        }
        record.width = c.width;
        record.height = c.height;
        record.count.assign(size_t(c.width) * size_t(c.height), 0);
        record.weight.assign(record.count.size(), 0);
    }
    Framebuffer framebuffer(TargetKind kind) {
        switch (kind) {
            case TargetKind::color_only:
                return {&color, nullptr};
            case TargetKind::depth_only:
                return {nullptr, &depth};
            case TargetKind::mismatched:
                return {&color, &wide_depth};
            case TargetKind::both:
                break;
        }
        return {&color, &depth};
    }
};

template <class DrawFn>
Frame render(const Case& c, int samples, DrawFn&& draw_fn) {
    Frame frame(c, samples);
    std::vector<FuzzVertex> vertices;
    for (const vec4& v : c.vertices) vertices.push_back({v});
    for (size_t d = 0; d < c.draws.size(); ++d) {
        const DrawCase& dc = c.draws[d];
        FuzzShader shader;
        shader.draw = int(d);
        shader.flat_depth = c.flat_depth;
        shader.layer = dc.layer;
        shader.discard_pattern = dc.discard_pattern;
        shader.record = &frame.record;
        DrawState state;
        state.cull = dc.cull;
        state.depth_func = dc.depth_func;
        state.depth_write = dc.depth_write;
        state.color_write = dc.color_write;
        std::vector<uint16_t> i16;
        if (!dc.u32)
            for (uint32_t i : dc.indices) i16.push_back(uint16_t(i));
        const Indices indices = dc.u32 ? Indices(std::span<const uint32_t>(dc.indices))
                                       : Indices(std::span<const uint16_t>(i16));
        frame.results.push_back(draw_fn(shader, std::span<const FuzzVertex>(vertices), indices,
                                        state, frame.framebuffer(c.target)));
    }
    return frame;
}

const char* func_name(DepthFunc f) {
    static const char* names[] = {"never",   "less",   "lequal",   "equal",
                                  "greater", "gequal", "notequal", "always"};
    return names[int(f)];
}

void print_case(const Case& c) {
    std::fprintf(stderr,
                 "case: config {threads %d, tile %d, batch %d}, target %dx%d kind %d, clear depth "
                 "%a, flat depth %d, also 4 samples %d\n",
                 c.config.threads, c.config.tile_size, c.config.batch_triangles, c.width, c.height,
                 int(c.target), double(c.clear_depth), int(c.flat_depth), int(c.also_multisampled));
    for (size_t i = 0; i < c.vertices.size(); ++i) {
        const vec4& v = c.vertices[i];
        std::fprintf(stderr, "  v%zu = (%a, %a, %a, %a)  (%g, %g, %g, %g)\n", i, double(v.x),
                     double(v.y), double(v.z), double(v.w), double(v.x), double(v.y), double(v.z),
                     double(v.w));
    }
    for (size_t d = 0; d < c.draws.size(); ++d) {
        const DrawCase& dc = c.draws[d];
        std::fprintf(stderr,
                     "  draw %zu: cull %d, depth %s write %d, colour write %d, discard %d, layer "
                     "%g, %s indices:",
                     d, int(dc.cull), func_name(dc.depth_func), int(dc.depth_write),
                     int(dc.color_write), int(dc.discard_pattern), double(dc.layer),
                     dc.u32 ? "u32" : "u16");
        for (uint32_t i : dc.indices) std::fprintf(stderr, " %" PRIu32, i);
        std::fprintf(stderr, "\n");
    }
}

[[noreturn]] void mismatch(const Case& c, const std::string& what) {
    std::fprintf(stderr, "fuzz_pipeline: fast and reference pipelines disagree: %s\n",
                 what.c_str());
    print_case(c);
    std::abort();
}

std::string stats_text(const DrawStats& s) {
    char b[256];
    std::snprintf(b, sizeof b,
                  "{in %" PRIu64 ", invalid %" PRIu64 ", culled %" PRIu64 ", clipped %" PRIu64
                  ", rasterized %" PRIu64 ", shaded %" PRIu64 ", discarded %" PRIu64 "}",
                  s.triangles_in, s.triangles_invalid, s.triangles_culled, s.triangles_clipped,
                  s.triangles_rasterized, s.fragments_shaded, s.fragments_discarded);
    return b;
}

bool same_stats(const DrawStats& a, const DrawStats& b) {
    return a.triangles_in == b.triangles_in && a.triangles_invalid == b.triangles_invalid &&
           a.triangles_culled == b.triangles_culled && a.triangles_clipped == b.triangles_clipped &&
           a.triangles_rasterized == b.triangles_rasterized &&
           a.fragments_shaded == b.fragments_shaded &&
           a.fragments_discarded == b.fragments_discarded;
}

std::string at(int x, int y) {
    return " at (" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

void compare(const Case& c, const Frame& ref, const Frame& fast) {
    for (size_t d = 0; d < c.draws.size(); ++d) {
        const Result<DrawStats>&r = ref.results[d], &f = fast.results[d];
        const std::string draw = "draw " + std::to_string(d) + ": ";
        if (r.ok() != f.ok() || r.status().code() != f.status().code())
            mismatch(c, draw + "status reference '" + r.status().message() + "', fast '" +
                            f.status().message() + "'");
        if (!r.ok() && f.status().message().empty()) mismatch(c, draw + "an empty error message");
        if (r.ok() && !same_stats(*r, *f))
            mismatch(c,
                     draw + "DrawStats reference " + stats_text(*r) + ", fast " + stats_text(*f));
    }
    if (fast.record.outside || ref.record.outside)
        mismatch(c, std::to_string(fast.record.outside) + " fast and " +
                        std::to_string(ref.record.outside) +
                        " reference fragments were shaded outside the target");
    for (int y = 0; y < c.height; ++y) {
        for (int x = 0; x < c.width; ++x) {
            const size_t i = size_t(y) * size_t(c.width) + size_t(x);
            if (ref.record.count[i] != fast.record.count[i] ||
                ref.record.weight[i] != fast.record.weight[i])
                mismatch(c, "fragments shaded" + at(x, y) + ": reference " +
                                std::to_string(ref.record.count[i]) + " (weight " +
                                std::to_string(ref.record.weight[i]) + "), fast " +
                                std::to_string(fast.record.count[i]) + " (weight " +
                                std::to_string(fast.record.weight[i]) + ")");
            for (int s = 0; s < ref.color.samples(); ++s) {
                const std::string where = at(x, y) + (s > 0 || ref.color.samples() > 1
                                                          ? " sample " + std::to_string(s) + " of 4"
                                                          : "");
                const Rgba8 a = ref.color.sample_row(s, y)[x], b = fast.color.sample_row(s, y)[x];
                if (!(a == b))
                    mismatch(c, "colour" + where + ": reference " + std::to_string(a.r) + "," +
                                    std::to_string(a.g) + "," + std::to_string(a.a) + " fast " +
                                    std::to_string(b.r) + "," + std::to_string(b.g) + "," +
                                    std::to_string(b.a));
                const float da = ref.depth.sample_row(s, y)[x];
                const float db = fast.depth.sample_row(s, y)[x];
                const bool both_nan = std::isnan(da) && std::isnan(db);
                const double tolerance = c.flat_depth ? 0.0 : 1e-6;
                if (!both_nan && !(std::fabs(double(da) - double(db)) <= tolerance)) {
                    char b2[128];
                    std::snprintf(b2, sizeof b2, ": reference %a, fast %a", double(da), double(db));
                    mismatch(c, "depth" + where + b2);
                }
            }
        }
    }
}

Pipeline& pipeline_for(const PipelineConfig& config) {
    // One per configuration for the whole run: creating one starts its threads.
    static std::map<std::tuple<int, int, int>, std::unique_ptr<Pipeline>> cache;
    auto& slot = cache[{config.threads, config.tile_size, config.batch_triangles}];
    if (!slot) {
        Result<Pipeline> p = Pipeline::create(config);
        if (!p.ok()) {
            std::fprintf(stderr, "Pipeline::create: %s\n", p.status().message().c_str());
            std::abort();
        }
        slot = std::make_unique<Pipeline>(std::move(p).value());
    }
    return *slot;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const Case c = decode(data, size);
    Pipeline& pipeline = pipeline_for(c.config);
    // TESSERA_FUZZ_PRINT=1 prints every case and what the reference made of it.
    static const bool print = std::getenv("TESSERA_FUZZ_PRINT") != nullptr;
    if (print) print_case(c);
    for (const int samples : {1, 4}) {
        if (samples == 4 && !c.also_multisampled) break;
        const Frame ref = render(
            c, samples,
            [](const FuzzShader& s, std::span<const FuzzVertex> v, Indices i, const DrawState& st,
               const Framebuffer& fb) { return reference::draw(s, v, i, st, fb); });
        const Frame fast = render(
            c, samples,
            [&](const FuzzShader& s, std::span<const FuzzVertex> v, Indices i, const DrawState& st,
                const Framebuffer& fb) { return pipeline.draw(s, v, i, st, fb); });
        compare(c, ref, fast);
        if (print)
            for (const Result<DrawStats>& r : ref.results)
                std::fprintf(stderr, "  -> %d sample(s): %s\n", samples,
                             r.ok() ? stats_text(*r).c_str() : r.status().message().c_str());
    }
    return 0;
}
