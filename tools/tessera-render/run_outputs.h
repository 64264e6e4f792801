// The files a run of tessera-render (or the GL peer) writes, --save-scene, --out (or each view
// of --turntable) and --stats, put in place together after the frames (io::OutputFiles): a run
// that exits 1 has changed none of them, an output is never one of the scene's own files or another
// output, and a device or FIFO is written through, never replaced.
#pragma once

#include <string>

#include "frame_report.h"
#include "options.h"
#include "scene/scene.h"
#include "tessera/image.h"
#include "tessera/io/files.h"
#include "tessera/status.h"

namespace tessera::cli {

class RunOutputs {
  public:
    // Each does nothing when its option is not given.
    Status stage_scene(const Options& o, const scene::Scene& scene);  // --save-scene, as GLB
    Status stage_image(const Options& o, const ColorImage& image);    // --out, as PNG
    // One view of --turntable, to `path` (from --out's pattern). Not to be called by two
    // threads at once.
    Status stage_view(const Options& o, const std::string& path, const ColorImage& image);
    Status stage_stats(const Options& o, const RunInfo& run, const FrameTimes& times);  // --stats

    // Refuses an output that is one of `scene`'s source files, then commits them all, says on
    // stderr what was written (prefixed with `program`), and prints the --stats JSON as one
    // line on stdout; a failed write to stdout is an error too.
    Status commit(const scene::Scene& scene, const char* program);

  private:
    Status stage_png(const Options& o, const std::string& path, const ColorImage& image);

    io::OutputFiles files_;
    std::string stats_line_;
    std::vector<std::string> written_;
};

}  // namespace tessera::cli
