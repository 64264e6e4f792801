#include "run_outputs.h"

#include <cerrno>
#include <cstdio>
#include <system_error>

#include "scene/scene_io.h"
#include "tessera/io/image_io.h"

namespace tessera::cli {

Status RunOutputs::stage_scene(const Options& o, const scene::Scene& scene) {
    if (o.save_scene.empty()) return Status::success();
    Result<std::vector<uint8_t>> glb = scene::encode_glb(scene, o.save_scene);
    if (!glb.ok()) return glb.status();
    if (Status s = files_.stage(o.save_scene, *glb, "--save-scene"); !s.ok()) return s;
    written_.push_back(o.save_scene);
    return Status::success();
}

Status RunOutputs::stage_png(const Options& o, const std::string& path, const ColorImage& image) {
    io::PngOptions png_options;
    png_options.level = o.png_level;
    png_options.threads = o.threads;  // 0: the machine's, as for drawing
    Result<io::EncodedPng> png = io::encode_png_pieces(image, png_options);
    if (!png.ok()) return {png.status().code(), "--out '" + path + "': " + png.status().message()};
    if (Status s = files_.stage(path, png->pieces(), "--out"); !s.ok()) return s;
    written_.push_back(path);
    return Status::success();
}

Status RunOutputs::stage_image(const Options& o, const ColorImage& image) {
    if (o.out.empty()) return Status::success();
    return stage_png(o, o.out, image);
}

Status RunOutputs::stage_view(const Options& o, const std::string& path, const ColorImage& image) {
    return stage_png(o, path, image);
}

Status RunOutputs::stage_stats(const Options& o, const RunInfo& run, const FrameTimes& times) {
    if (o.stats.empty()) return Status::success();
    stats_line_ = stats_json(run, times) + "\n";
    const auto* bytes = reinterpret_cast<const uint8_t*>(stats_line_.data());
    if (Status s = files_.stage(o.stats, {bytes, stats_line_.size()}, "--stats"); !s.ok()) return s;
    written_.push_back(o.stats);
    return Status::success();
}

Status RunOutputs::commit(const scene::Scene& scene, const char* program) {
    for (const std::string& input : scene.source_files)
        if (Status s = files_.check_not_input(input, "a file of the scene"); !s.ok()) return s;
    if (Status s = files_.commit(); !s.ok()) return s;
    for (const std::string& path : written_)
        std::fprintf(stderr, "%s: wrote %s\n", program, path.c_str());
    if (!stats_line_.empty()) {
        errno = 0;
        const bool written =
            std::fputs(stats_line_.c_str(), stdout) >= 0 && std::fflush(stdout) == 0;
        if (!written || std::ferror(stdout)) {
            const int err = errno ? errno : EIO;
            return {ErrorCode::io_error, "cannot write the statistics to standard output: " +
                                             std::generic_category().message(err)};
        }
    }
    return Status::success();
}

}  // namespace tessera::cli
