// tessera-gl-render: the measuring peer of tessera-render. It takes the same command line and
// renders the same picture (../../shared/render-contract.md) with OpenGL 3.3 core through EGL
// without a window, which on Debian's Mesa is llvmpipe on the CPU, and times its frames the same
// way, so that frame times and images can be compared side by side.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "frame_report.h"
#include "gl_context.h"
#include "gl_frame.h"
#include "options.h"
#include "progress.h"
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
    std::fprintf(stderr, "tessera-gl-render: %s\n", message.c_str());
    return 1;
}

void warn(const std::string& message) {
    std::fprintf(stderr, "tessera-gl-render: warning: %s\n", message.c_str());
}

Result<scene::Scene> load(const cli::Options& o) {
    const cli::SlowStepNotice notice(o.scene.empty() ? "building the demo scene"
                                                     : "loading " + o.scene);
    if (o.scene.empty()) return scene::make_demo_scene();
    return scene::load_scene(o.scene, o.load);
}

// llvmpipe's rasterizer threads: LP_NUM_THREADS when set, else (its default) one per hardware
// thread.
int llvmpipe_threads() {
    if (const char* v = std::getenv("LP_NUM_THREADS"); v && *v) return std::atoi(v);
    const unsigned n = std::thread::hardware_concurrency();
    return n ? int(n) : 1;
}

// Whether argv names option `name` (as "--name value" or "--name=value").
bool names_option(int argc, char** argv, const std::string& name) {
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == name || arg.rfind(name + "=", 0) == 0) return true;
    }
    return false;
}

// Renders the frames, timing each from the first GL call of the shadow pass to glFinish()
// after the main pass, as tessera-render times SceneRenderer::render(). There is no warm-up
// frame (tessera-render has none), so frame 1 carries llvmpipe's shader JIT.
void render_frames(const cli::Options& o, gl_peer::GlFrame& frame, cli::FrameTimes& times) {
    cli::Progress progress;
    for (int f = 0; f < o.frames; ++f) {
        const Clock::time_point start = Clock::now();
        frame.render();
        glFinish();
        times.frame_ms.push_back(ms_since(start));
        progress.update("frame " + std::to_string(f + 1) + "/" + std::to_string(o.frames));
    }
}

int run(const cli::Options& o) {
    const Clock::time_point load_start = Clock::now();
    Result<scene::Scene> scene = load(o);
    if (!scene.ok()) return fail(scene.status().message());
    for (const std::string& w : scene->warnings) warn(w);
    if (Status s = scene::validate(*scene); !s.ok())
        return fail((o.scene.empty() ? "demo scene" : o.scene) + ": " + s.message());
    cli::RunOutputs outputs;
    if (Status s = outputs.stage_scene(o, *scene); !s.ok()) return fail(s.message());

    // Mesa reads these when EGL initialises: software rendering (llvmpipe) unless the
    // environment says otherwise, and --threads as llvmpipe's thread count.
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    setenv("GALLIUM_DRIVER", "llvmpipe", 0);
    if (o.threads > 0) setenv("LP_NUM_THREADS", std::to_string(o.threads).c_str(), 1);
    const double scene_ms = ms_since(load_start);
    gl_peer::GlContext context;
    if (Status s = context.create(); !s.ok()) return fail(s.message());
    if (context.renderer().find("llvmpipe") == std::string::npos)
        warn("the GL renderer is '" + context.renderer() + "', not llvmpipe");

    // Load time as tessera-render counts it: the scene and everything prepared for drawing
    // (here uploads and program linking), not the start of the drawing machinery (EGL).
    const Clock::time_point prepare_start = Clock::now();
    gl_peer::GlFrame frame;
    // Two switches for checking the agreement itself (see gl_frame.h): TESSERA_GL_Y_UP=1 draws
    // upright and flips on read-back, TESSERA_GL_MIPS=generate builds mips with glGenerateMipmap.
    gl_peer::GlFrameOptions frame_options;
    if (const char* v = std::getenv("TESSERA_GL_Y_UP"); v && std::strcmp(v, "1") == 0)
        frame_options.y_down = false;
    if (const char* v = std::getenv("TESSERA_GL_MIPS"); v && std::strcmp(v, "generate") == 0)
        frame_options.tessera_mips = false;
    if (Status s =
            [&] {
                const cli::SlowStepNotice notice("preparing the scene for drawing");
                return frame.create(*scene, o.render, frame_options);
            }();
        !s.ok())
        return fail(s.message());
    for (const std::string& w : frame.camera().warnings) warn(w);
    glFinish();
    const double load_ms = scene_ms + ms_since(prepare_start);

    cli::FrameTimes times;
    render_frames(o, frame, times);
    if (GLenum e = glGetError(); e != GL_NO_ERROR) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "drawing the frame failed (GL error 0x%04x)", unsigned(e));
        return fail(buf);
    }

    // Read-back and the PNG write come after the timed frames and are not part of them.
    if (!o.out.empty()) {
        Result<ColorImage> image = frame.read_color();
        if (!image.ok()) return fail(image.status().message());
        if (Status s = outputs.stage_image(o, *image); !s.ok()) return fail(s.message());
    }
    cli::RunInfo info;
    info.options = &o;
    info.scene_name = o.scene.empty() ? "demo" : o.scene;
    info.threads = llvmpipe_threads();
    info.triangles_in = frame.triangle_count();
    info.load_ms = load_ms;
    info.pipeline_name = "llvmpipe";
    std::fputs(cli::summary(info, times).c_str(), stderr);
    if (Status s = outputs.stage_stats(o, info, times); !s.ok()) return fail(s.message());
    if (Status s = outputs.commit(*scene, "tessera-gl-render"); !s.ok()) return fail(s.message());
    if (o.out.empty() && o.stats.empty() && o.save_scene.empty())
        std::fprintf(stderr, "tessera-gl-render: no --out given, so no image was written\n");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    cli::Options options;
    bool help = false;
    if (auto error = cli::parse_options(argc, argv, options, help)) {
        std::fprintf(stderr, "tessera-gl-render: %s\n(try tessera-gl-render --help)\n",
                     error->message.c_str());
        return 2;
    }
    if (help) {
        std::fputs(
            "tessera-gl-render takes tessera-render's options and renders the same picture with\n"
            "OpenGL 3.3 core on Mesa's llvmpipe (EGL, no window); --threads N sets\n"
            "LP_NUM_THREADS; --pipeline, --tile-size and --batch are ignored.\n"
            "Environment: TESSERA_GL_Y_UP=1 draws upright and flips on read-back (GL then owns\n"
            "the other horizontal edges), TESSERA_GL_MIPS=generate uses glGenerateMipmap instead\n"
            "of Tessera's mip chain; LP_NUM_THREADS and GALLIVM_PERF reach llvmpipe.\n\n",
            stdout);
        std::fputs(cli::help_text(), stdout);
        return 0;
    }
    if (options.turntable > 0) {
        std::fprintf(stderr, "tessera-gl-render: --turntable is tessera-render's only\n");
        return 2;
    }
    // The fast pipeline's knobs mean nothing to llvmpipe.
    for (const char* name : {"--pipeline", "--tile-size", "--batch"})
        if (names_option(argc, argv, name))
            warn(std::string(name) + " has no meaning for llvmpipe; ignored");
    return run(options);
}
