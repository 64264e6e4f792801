#include "frame_report.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <functional>

#include "scene/json_text.h"
#include "tessera/io/image_io.h"
#include "tessera/simd/lanes.h"

namespace tessera::cli {
namespace {

double median_of(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string quoted(const std::string& s) { return scene::json_string(s); }

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    return buf;
}

// A JSON object written in order, field by field.
class JsonObject {
  public:
    JsonObject& field(const std::string& name, const std::string& raw_value) {
        text_ += (text_.empty() ? "{" : ",") + quoted(name) + ":" + raw_value;
        return *this;
    }
    JsonObject& text(const std::string& name, const std::string& v) {
        return field(name, quoted(v));
    }
    JsonObject& real(const std::string& name, double v) { return field(name, number(v)); }
    JsonObject& integer(const std::string& name, uint64_t v) {
        return field(name, std::to_string(v));
    }
    std::string str() const { return text_.empty() ? "{}" : text_ + "}"; }

  private:
    std::string text_;
};

// The median over frames of one per-frame stage time.
double median_stage(const FrameTimes& t, const std::function<double(const PipelineCounters&)>& f) {
    std::vector<double> v;
    for (const PipelineCounters& c : t.counters) v.push_back(f(c));
    return median_of(v);
}

std::string draw_stats_json(const DrawStats& s) {
    return JsonObject()
        .integer("triangles_in", s.triangles_in)
        .integer("triangles_invalid", s.triangles_invalid)
        .integer("triangles_culled", s.triangles_culled)
        .integer("triangles_clipped", s.triangles_clipped)
        .integer("triangles_rasterized", s.triangles_rasterized)
        .integer("fragments_shaded", s.fragments_shaded)
        .str();
}

std::string pipeline_name(const RunInfo& run) {
    if (!run.pipeline_name.empty()) return run.pipeline_name;
    return run.options->reference ? "reference" : "fast";
}

// The process's peak resident set so far (Linux reports ru_maxrss in KiB).
uint64_t peak_rss_kib() {
    rusage usage{};
    return getrusage(RUSAGE_SELF, &usage) == 0 ? uint64_t(usage.ru_maxrss) : 0;
}

}  // namespace

double FrameTimes::median_ms() const { return median_of(frame_ms); }
double FrameTimes::frames_per_second() const {
    return run_seconds > 0 ? double(frame_ms.size()) / run_seconds : 0.0;
}
double FrameTimes::min_ms() const {
    return frame_ms.empty() ? 0.0 : *std::min_element(frame_ms.begin(), frame_ms.end());
}

std::string stats_json(const RunInfo& run, const FrameTimes& t) {
    const Options& o = *run.options;
    std::string all_frames = "[";
    for (size_t i = 0; i < t.frame_ms.size(); ++i)
        all_frames += (i ? "," : "") + number(t.frame_ms[i]);
    all_frames += "]";
    JsonObject j;
    j.integer("frames", t.frame_ms.size())
        .real("frame_ms_median", t.median_ms())
        .real("frame_ms_min", t.min_ms())
        .real("frames_per_second", t.frames_per_second())
        .integer("triangles_in", run.triangles_in)
        .integer("threads", uint64_t(run.threads))
        .integer("width", uint64_t(o.render.width))
        .integer("height", uint64_t(o.render.height))
        .text("scene", run.scene_name)
        .text("pipeline", pipeline_name(run))
        .text("isa", simd::isa_name(run.isa))
        .integer("simd_width", uint64_t(simd::isa_lanes(run.isa)))
        .text("shading", render::shading_name(o.render.shading))
        .integer("shadow_map",
                 uint64_t(o.render.shading == render::Shading::lit ? o.render.shadow_map_size : 0))
        .real("load_ms", run.load_ms)
        .real("encode_ms", run.encode_ms)
        .integer("peak_rss_kib", peak_rss_kib())
        .field("frame_ms", all_frames);
    if (t.turntable) {
        std::string eyes = "[";
        for (size_t i = 0; i < t.turntable->eyes.size(); ++i) {
            const vec3& e = t.turntable->eyes[i];
            char buf[96];
            std::snprintf(buf, sizeof buf, "%s[%.9g,%.9g,%.9g]", i ? "," : "", double(e.x),
                          double(e.y), double(e.z));
            eyes += buf;
        }
        eyes += "]";
        const double s = t.turntable->seconds;
        j.field("turntable", JsonObject()
                                 .integer("views", uint64_t(t.turntable->views))
                                 .real("seconds", s)
                                 .real("views_per_second", s > 0 ? t.turntable->views / s : 0.0)
                                 .field("eyes", eyes)
                                 .str());
    }
    if (!t.stats.empty()) {
        j.field("main_pass", draw_stats_json(t.stats.back().main_pass));
        j.field("shadow_pass", draw_stats_json(t.stats.back().shadow_pass));
    }
    if (!t.counters.empty()) {
        const PipelineCounters& c = t.counters.back();
        j.field("stage_ms_median",
                JsonObject()
                    .real("vertex", median_stage(t, [](auto& c) { return c.vertex_ms; }))
                    .real("binning", median_stage(t, [](auto& c) { return c.binning_ms; }))
                    .real("rasterization", median_stage(t, [](auto& c) { return c.raster_ms; }))
                    .real("fragment", median_stage(t, [](auto& c) { return c.fragment_ms; }))
                    .str());
        j.field("pipeline_counters", JsonObject()
                                         .integer("draws", c.draws)
                                         .integer("batches", c.batches)
                                         .integer("triangles_in", c.triangles_in)
                                         .integer("triangles_invalid", c.triangles_invalid)
                                         .integer("triangles_culled", c.triangles_culled)
                                         .integer("triangles_clipped", c.triangles_clipped)
                                         .integer("triangles_binned", c.triangles_binned)
                                         .integer("bin_entries", c.bin_entries)
                                         .integer("tiles_active", c.tiles_active)
                                         .integer("masks_tile", c.masks_tile)
                                         .integer("masks_block", c.masks_block)
                                         .integer("masks_partial", c.masks_partial)
                                         .integer("fragments_shaded", c.fragments_shaded)
                                         .integer("fragments_discarded", c.fragments_discarded)
                                         .integer("shader_calls", c.shader_calls)
                                         .real("lane_utilisation", c.lane_utilisation())
                                         .real("vertex_cache_hit_rate", c.vertex_cache_hit_rate())
                                         .str());
    }
    return j.str();
}

std::string summary(const RunInfo& run, const FrameTimes& t) {
    const Options& o = *run.options;
    char buf[512];
    std::string s;
    std::snprintf(buf, sizeof buf, "%s: %dx%d, %llu triangles, %s pipeline, %d thread%s, %s\n",
                  run.scene_name.c_str(), o.render.width, o.render.height,
                  (unsigned long long)run.triangles_in, pipeline_name(run).c_str(), run.threads,
                  run.threads == 1 ? "" : "s", simd::isa_name(run.isa));
    s += buf;
    std::snprintf(buf, sizeof buf,
                  "frame time: median %.2f ms, min %.2f ms over %zu frame%s; %.1f frames per "
                  "second over the run\n",
                  t.median_ms(), t.min_ms(), t.frame_ms.size(), t.frame_ms.size() == 1 ? "" : "s",
                  t.frames_per_second());
    s += buf;
    if (t.turntable && t.turntable->seconds > 0) {
        std::snprintf(buf, sizeof buf,
                      "turntable: %d views in %.2f s, %.1f views per second (each view's PNG "
                      "encoded while the next renders)\n",
                      t.turntable->views, t.turntable->seconds,
                      t.turntable->views / t.turntable->seconds);
        s += buf;
    }
    if (!t.counters.empty()) {
        const PipelineCounters& c = t.counters.back();
        std::snprintf(
            buf, sizeof buf,
            "stages (median): vertex %.2f ms, binning %.2f ms, rasterization %.2f ms, fragment "
            "%.2f ms; last frame: %llu fragments, %.0f%% vertex cache hits, %llu culled, %llu "
            "clipped\n",
            median_stage(t, [](auto& c) { return c.vertex_ms; }),
            median_stage(t, [](auto& c) { return c.binning_ms; }),
            median_stage(t, [](auto& c) { return c.raster_ms; }),
            median_stage(t, [](auto& c) { return c.fragment_ms; }),
            (unsigned long long)c.fragments_shaded, 100.0 * c.vertex_cache_hit_rate(),
            (unsigned long long)c.triangles_culled, (unsigned long long)c.triangles_clipped);
        s += buf;
    }
    return s;
}

}  // namespace tessera::cli
