// The harness of the fast pipeline tests: a scene is a generic callable that issues draws on a
// canvas; the harness renders it once through reference::draw (the oracle) and once per pipeline
// configuration, into separate targets, and compares pictures, per-pixel coverage records and
// DrawStats, naming the first mismatching pixel and the configuration that produced it.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "reference/support.h"
#include "tessera/pipeline.h"

namespace tessera::test {

// ---------------------------------------------------------------------------------------------
// Configurations.

inline std::string describe(const PipelineConfig& c) {
    std::ostringstream s;
    s << "{threads " << c.threads << ", tile " << c.tile_size << ", batch " << c.batch_triangles
      << "}";
    return s.str();
}

// Every combination the issue names: the pictures of all of them must be bit-identical.
inline std::vector<PipelineConfig> all_configs() {
    std::vector<PipelineConfig> out;
    for (int threads : {1, 2, 3, 8})
        for (int tile : {16, 32, 64, 128})
            for (int batch : {1, 7, 1000, 0}) out.push_back({threads, tile, batch});
    return out;
}

// A spread that still crosses every thread count, tile size and batch size at least once, for
// scenes too large to render 64 times.
inline std::vector<PipelineConfig> some_configs() {
    return {{1, 64, 0}, {2, 32, 7}, {3, 16, 1000}, {8, 128, 1}, {2, 64, 0}, {8, 16, 0}};
}

// Without batch size 1, for scenes of thousands of triangles (one batch per triangle is a
// barrier per triangle).
inline std::vector<PipelineConfig> big_scene_configs() {
    return {{1, 64, 0}, {2, 32, 7}, {3, 16, 1000}, {8, 128, 0}, {2, 64, 0}};
}

// Two configurations for each instruction set this CPU has (PipelineConfig::max_isa): each
// set's kernels are distinct functions.
inline std::vector<PipelineConfig> configs_for_every_isa() {
    std::vector<PipelineConfig> out;
    for (simd::Isa isa : {simd::Isa::scalar, simd::Isa::sse4, simd::Isa::avx2, simd::Isa::avx512}) {
        if (!simd::cpu_supports(isa)) continue;
        for (PipelineConfig config : {PipelineConfig{1, 16, 0}, PipelineConfig{2, 64, 7}}) {
            config.max_isa = isa;
            out.push_back(config);
        }
    }
    return out;
}

inline std::optional<Pipeline> make_pipeline(const PipelineConfig& config) {
    Result<Pipeline> r = Pipeline::create(config);
    if (!r.ok()) {
        ADD_FAILURE() << "Pipeline::create" << describe(config) << ": " << r.status().message();
        return std::nullopt;
    }
    return std::move(r).value();
}

// ---------------------------------------------------------------------------------------------
// What a shader may record per pixel: how many fragments were shaded there (only lanes in
// `in.active`) and, optionally, which triangles they came from. Pixels of one tile are only
// touched by the thread shading that tile, so plain per-pixel storage is race-free.

struct PixelRecord {
    int width = 0, height = 0;
    bool keep_ids = true;
    std::vector<uint32_t> count;
    std::vector<std::vector<uint32_t>> ids;

    PixelRecord() = default;
    PixelRecord(int w, int h, bool with_ids)
        : width(w), height(h), keep_ids(with_ids), count(size_t(w) * size_t(h), 0) {
        if (keep_ids) ids.resize(count.size());
    }
    size_t index(int x, int y) const { return size_t(y) * size_t(width) + size_t(x); }

    // Called from fragment shaders; an out-of-target position means the pipeline handed an
    // active lane outside the target, which is counted so the comparison reports it.
    void add(float px, float py, uint32_t id) {
        const int x = int(std::floor(px)), y = int(std::floor(py));
        if (x < 0 || y < 0 || x >= width || y >= height) {
            ++outside;
            return;
        }
        ++count[index(x, y)];
        if (keep_ids) ids[index(x, y)].push_back(id);
    }
    uint64_t outside = 0;
};

// ---------------------------------------------------------------------------------------------
// Canvases: what a scene draws on. `draw` forwards to the backend and accumulates DrawStats; the
// first failing draw's status is kept.

enum class TargetMode { both, color_only, depth_only };

struct ReferenceBackend {
    template <Shader S>
    Result<DrawStats> draw(const S& shader, std::span<const typename S::Vertex> vertices,
                           Indices indices, const DrawState& state, const Framebuffer& target) {
        return reference::draw(shader, vertices, indices, state, target);
    }
};

struct FastBackend {
    Pipeline* pipeline = nullptr;
    template <Shader S>
    Result<DrawStats> draw(const S& shader, std::span<const typename S::Vertex> vertices,
                           Indices indices, const DrawState& state, const Framebuffer& target) {
        return pipeline->draw(shader, vertices, indices, state, target);
    }
};

struct Frame {
    Targets targets;
    PixelRecord record;
    DrawStats stats;
    std::vector<DrawStats> per_draw;
    Status status;
    Frame(int w, int h, bool ids) : targets(w, h), record(w, h, ids) {}
    int width() const { return targets.color.width(); }
    int height() const { return targets.color.height(); }
};

template <class Backend>
struct Canvas {
    Backend backend;
    Frame& frame;
    TargetMode mode = TargetMode::both;

    int width() const { return frame.width(); }
    int height() const { return frame.height(); }
    PixelRecord* record() { return &frame.record; }
    Targets& targets() { return frame.targets; }

    Framebuffer framebuffer() {
        switch (mode) {
            case TargetMode::color_only:
                return {&frame.targets.color, nullptr};
            case TargetMode::depth_only:
                return {nullptr, &frame.targets.depth};
            case TargetMode::both:
                break;
        }
        return frame.targets.framebuffer();
    }

    template <Shader S, class I>
    void draw(const S& shader, const std::vector<typename S::Vertex>& vertices,
              const std::vector<I>& indices, const DrawState& state) {
        Result<DrawStats> r =
            backend.draw(shader, std::span<const typename S::Vertex>(vertices),
                         Indices(std::span<const I>(indices)), state, framebuffer());
        if (!r.ok()) {
            if (frame.status.ok()) frame.status = r.status();
            frame.per_draw.push_back({});
            return;
        }
        frame.stats += r.value();
        frame.per_draw.push_back(r.value());
    }
};

template <class SceneFn>
Frame render_reference(int w, int h, SceneFn&& scene, bool ids = true) {
    Frame frame(w, h, ids);
    Canvas<ReferenceBackend> canvas{ReferenceBackend{}, frame};
    scene(canvas);
    return frame;
}

template <class SceneFn>
Frame render_fast(Pipeline& pipeline, int w, int h, SceneFn&& scene, bool ids = true) {
    Frame frame(w, h, ids);
    Canvas<FastBackend> canvas{FastBackend{&pipeline}, frame};
    scene(canvas);
    return frame;
}

// ---------------------------------------------------------------------------------------------
// Comparisons. Each returns an AssertionResult whose message locates the first mismatch.

struct Tolerance {
    int color = 1;        // per 8-bit channel
    float depth = 1e-6f;  // absolute
};
inline constexpr Tolerance kPromised{1, 1e-6f};
inline constexpr Tolerance kExact{0, 0.0f};

inline std::string rgba(Rgba8 c) {
    std::ostringstream s;
    s << "rgba(" << int(c.r) << "," << int(c.g) << "," << int(c.b) << "," << int(c.a) << ")";
    return s.str();
}

// Shaders of these tests write alpha 1 and targets are cleared to alpha 0, so alpha tells
// whether a pixel was written at all: a colour mismatch there is a coverage mismatch.
inline ::testing::AssertionResult images_match(const Targets& expected, const Targets& actual,
                                               Tolerance tol,
                                               const char* expected_name = "reference",
                                               const char* actual_name = "fast") {
    const int w = expected.color.width(), h = expected.color.height();
    if (actual.color.width() != w || actual.color.height() != h)
        return ::testing::AssertionFailure() << "target sizes differ";
    // Stencil values are exact in both pipelines.
    if (expected.stencil.width() != w || expected.stencil.height() != h ||
        actual.stencil.width() != w || actual.stencil.height() != h)
        return ::testing::AssertionFailure() << "stencil target sizes differ";
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (expected.stencil.at(x, y) != actual.stencil.at(x, y))
                return ::testing::AssertionFailure()
                       << "stencil differs at (" << x << ", " << y << "): " << expected_name << " "
                       << int(expected.stencil.at(x, y)) << ", " << actual_name << " "
                       << int(actual.stencil.at(x, y));
    uint64_t colour_bad = 0, depth_bad = 0, coverage_bad = 0;
    int worst_colour = 0;
    double worst_depth = 0;
    int first_x = -1, first_y = -1, worst_cx = -1, worst_cy = -1, worst_dx = -1, worst_dy = -1;
    int cover_x = -1, cover_y = -1;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const Rgba8 a = expected.color.at(x, y), b = actual.color.at(x, y);
            const int dc = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b),
                                     std::abs(a.a - b.a)});
            const float da = expected.depth.at(x, y), db = actual.depth.at(x, y);
            const double dd = std::fabs(double(da) - double(db));
            const bool depth_wrong = !(dd <= tol.depth) && !(std::isnan(da) && std::isnan(db));
            const bool coverage_wrong = (a.a == 0) != (b.a == 0);
            if (dc > tol.color) ++colour_bad;
            if (depth_wrong) ++depth_bad;
            if (coverage_wrong && coverage_bad++ == 0) cover_x = x, cover_y = y;
            if ((dc > tol.color || depth_wrong) && first_x < 0) first_x = x, first_y = y;
            if (dc > worst_colour) worst_colour = dc, worst_cx = x, worst_cy = y;
            if (dd > worst_depth || (std::isnan(dd) && worst_dx < 0))
                worst_depth = std::isnan(dd) ? 1e30 : dd, worst_dx = x, worst_dy = y;
        }
    }
    if (first_x < 0) return ::testing::AssertionSuccess();
    const Rgba8 a = expected.color.at(first_x, first_y), b = actual.color.at(first_x, first_y);
    auto fail = ::testing::AssertionFailure();
    fail << "on a " << w << "x" << h << " target, " << colour_bad
         << " pixels differ in colour by more than " << tol.color << " (" << coverage_bad
         << " of them in coverage) and " << depth_bad << " in depth by more than " << tol.depth
         << ".\n  first at pixel (" << first_x << ", " << first_y << "): " << expected_name << " "
         << rgba(a) << " depth " << expected.depth.at(first_x, first_y) << ", " << actual_name
         << " " << rgba(b) << " depth " << actual.depth.at(first_x, first_y);
    if (coverage_bad) {
        const bool by_expected = expected.color.at(cover_x, cover_y).a != 0;
        fail << "\n  first coverage difference at (" << cover_x << ", " << cover_y
             << "): written only by " << (by_expected ? expected_name : actual_name);
    }
    if (worst_cx >= 0)
        fail << "\n  largest colour difference " << worst_colour << " at (" << worst_cx << ", "
             << worst_cy << "): " << rgba(expected.color.at(worst_cx, worst_cy)) << " vs "
             << rgba(actual.color.at(worst_cx, worst_cy));
    if (worst_dx >= 0)
        fail << "\n  largest depth difference " << worst_depth << " at (" << worst_dx << ", "
             << worst_dy << "): " << expected.depth.at(worst_dx, worst_dy) << " vs "
             << actual.depth.at(worst_dx, worst_dy);
    return fail;
}

inline std::string id_list(std::vector<uint32_t> ids) {
    std::ostringstream s;
    s << "{";
    for (size_t i = 0; i < ids.size(); ++i) s << (i ? ", " : "") << ids[i];
    s << "}";
    return s.str();
}

// Exact coverage: per pixel the same number of shaded fragments and, when recorded, the same
// multiset of triangle ids (order is checked through the pictures, not here).
inline ::testing::AssertionResult records_match(const PixelRecord& expected,
                                                const PixelRecord& actual) {
    if (actual.outside != 0)
        return ::testing::AssertionFailure() << actual.outside << " active lanes lay outside the "
                                             << actual.width << "x" << actual.height << " target";
    uint64_t bad = 0;
    int fx = -1, fy = -1;
    for (int y = 0; y < expected.height; ++y) {
        for (int x = 0; x < expected.width; ++x) {
            const size_t i = expected.index(x, y);
            bool same = expected.count[i] == actual.count[i];
            if (same && expected.keep_ids && actual.keep_ids) {
                std::vector<uint32_t> p = expected.ids[i], q = actual.ids[i];
                std::sort(p.begin(), p.end());
                std::sort(q.begin(), q.end());
                same = p == q;
            }
            if (!same) {
                if (bad++ == 0) fx = x, fy = y;
            }
        }
    }
    if (bad == 0) return ::testing::AssertionSuccess();
    const size_t i = expected.index(fx, fy);
    auto fail = ::testing::AssertionFailure();
    fail << bad << " pixels of " << expected.width << "x" << expected.height
         << " are shaded differently; first at pixel (" << fx << ", " << fy
         << "): reference shaded " << expected.count[i] << " fragments, fast " << actual.count[i];
    if (expected.keep_ids && actual.keep_ids) {
        std::vector<uint32_t> p = expected.ids[i], q = actual.ids[i];
        std::sort(p.begin(), p.end());
        std::sort(q.begin(), q.end());
        fail << "; triangle ids reference " << id_list(p) << ", fast " << id_list(q);
    }
    return fail;
}

inline std::string stats_string(const DrawStats& s) {
    std::ostringstream o;
    o << "{in " << s.triangles_in << ", invalid " << s.triangles_invalid << ", culled "
      << s.triangles_culled << ", clipped " << s.triangles_clipped << ", rasterized "
      << s.triangles_rasterized << ", shaded " << s.fragments_shaded << ", discarded "
      << s.fragments_discarded << "}";
    return o.str();
}

// `fragments` = false leaves out the fragment counters, for scenes where the issue does not
// promise them (depth-tested draws).
inline ::testing::AssertionResult stats_match(const DrawStats& e, const DrawStats& a,
                                              bool fragments = true) {
    bool same = e.triangles_in == a.triangles_in && e.triangles_invalid == a.triangles_invalid &&
                e.triangles_culled == a.triangles_culled &&
                e.triangles_clipped == a.triangles_clipped &&
                e.triangles_rasterized == a.triangles_rasterized;
    if (fragments)
        same = same && e.fragments_shaded == a.fragments_shaded &&
               e.fragments_discarded == a.fragments_discarded;
    if (same) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "DrawStats differ: reference " << stats_string(e) << ", fast " << stats_string(a);
}

// ---------------------------------------------------------------------------------------------
// The usual check: the scene through every configuration matches the reference within `tol`
// (pictures), exactly (coverage records, DrawStats), and every configuration's picture is
// bit-identical to the first configuration's.

struct CompareOptions {
    Tolerance tolerance = kPromised;
    bool fragment_stats = true;
    bool ids = true;  // record triangle ids per pixel (memory: leave off for huge targets)
};

template <class SceneFn>
void expect_matches_reference(const std::string& what, int w, int h, SceneFn&& scene,
                              const std::vector<PipelineConfig>& configs,
                              CompareOptions options = {}) {
    const Frame expected = render_reference(w, h, scene, options.ids);
    ASSERT_TRUE(expected.status.ok())
        << what << ": reference failed: " << expected.status.message();
    std::optional<Frame> first;
    PipelineConfig first_config{};
    // The first few failing configurations are reported in full (usually all fail alike), the
    // rest only by name at the end.
    int failing = 0;
    std::string unreported;
    auto report = [&](const std::string& message) {
        if (failing < 4) ADD_FAILURE() << message;
    };
    for (const PipelineConfig& config : configs) {
        std::optional<Pipeline> pipeline = make_pipeline(config);
        if (!pipeline) continue;
        Frame got = render_fast(*pipeline, w, h, scene, options.ids);
        const std::string where = what + " " + describe(config);
        if (!got.status.ok()) {
            report(where + ": draw failed: " + got.status.message());
            if (failing++ >= 4) unreported += " " + describe(config);
            continue;
        }
        bool ok = true;
        if (const auto r = images_match(expected.targets, got.targets, options.tolerance); !r) {
            report(where + ": pictures: " + r.message());
            ok = false;
        }
        if (const auto r = records_match(expected.record, got.record); !r) {
            report(where + ": coverage: " + r.message());
            ok = false;
        }
        for (size_t d = 0; d < expected.per_draw.size() && d < got.per_draw.size(); ++d) {
            if (const auto r =
                    stats_match(expected.per_draw[d], got.per_draw[d], options.fragment_stats);
                !r) {
                report(where + ": draw " + std::to_string(d) + ": " + r.message());
                ok = false;
                break;
            }
        }
        if (first) {
            if (const auto r =
                    images_match(first->targets, got.targets, kExact,
                                 describe(first_config).c_str(), describe(config).c_str());
                !r) {
                report(where + ": not bit-identical to " + describe(first_config) + ": " +
                       r.message());
                ok = false;
            }
        } else {
            first.emplace(std::move(got));
            first_config = config;
        }
        if (!ok && failing++ >= 4) unreported += " " + describe(config);
    }
    if (!unreported.empty())
        ADD_FAILURE() << what << ": " << failing << " of " << configs.size()
                      << " configurations fail; not reported above:" << unreported;
}

}  // namespace tessera::test
