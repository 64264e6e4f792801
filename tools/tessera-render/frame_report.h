// What tessera-render reports about its frames: the human summary on stderr and the --stats
// JSON (the contract's fields plus the pipeline's counters).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "options.h"
#include "tessera/math/vec.h"
#include "tessera/pipeline_config.h"
#include "tessera/simd/isa.h"
#include "tessera/status.h"

namespace tessera::cli {

// A --turntable run: its views are the frames.
struct TurntableTimes {
    int views = 0;
    double seconds = 0;      // from the first view's start to the last view's file encoded
    std::vector<vec3> eyes;  // each view's camera position, world space
};

struct FrameTimes {
    std::vector<double> frame_ms;            // shadow + main pass, each frame
    std::vector<PipelineCounters> counters;  // per frame (fast pipeline only)
    std::vector<render::FrameStats> stats;   // per frame
    std::optional<TurntableTimes> turntable;
    double run_seconds = 0;            // from the first frame's start to the last one's end
    double median_ms() const;          // mean of the middle two for even counts
    double frames_per_second() const;  // over the whole run: frames / run_seconds
    double min_ms() const;
};

struct RunInfo {
    const Options* options = nullptr;
    std::string scene_name;  // the file, or "demo"
    int threads = 1;
    simd::Isa isa = simd::Isa::scalar;  // the fast pipeline's kernels (Pipeline::isa)
    uint64_t triangles_in = 0;  // main pass, after strip/fan expansion, culled ones included
    double load_ms = 0;
    double encode_ms = 0;       // --out's PNG encoded and staged (not --turntable's, which overlap)
    std::string pipeline_name;  // empty: "fast" or "reference" from the options
};

// One line of JSON, no trailing newline.
std::string stats_json(const RunInfo& run, const FrameTimes& times);

// A few lines for people.
std::string summary(const RunInfo& run, const FrameTimes& times);

}  // namespace tessera::cli
