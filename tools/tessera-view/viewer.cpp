#include "viewer.h"

#include <SDL.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "heat_map.h"
#include "orbit_camera.h"
#include "overlay.h"
#include "pixel_view.h"
#include "render/scene_renderer.h"
#include "scene/demo_scene.h"
#include "scene/scene_io.h"
#include "tessera-render/progress.h"
#include "tessera/io/image_io.h"

namespace tessera::view {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

int fail(const std::string& message) {
    std::fprintf(stderr, "tessera-view: %s\n", message.c_str());
    return 1;
}

void warn(const std::string& message) {
    std::fprintf(stderr, "tessera-view: warning: %s\n", message.c_str());
}

Status sdl_error(const std::string& what) {
    return {ErrorCode::io_error, what + ": " + SDL_GetError()};
}

// The first tessera-view-NNN.png not yet in the current directory.
std::string next_screenshot_name() {
    for (int n = 0;; ++n) {
        char name[32];
        std::snprintf(name, sizeof name, "tessera-view-%03d.png", n);
        std::error_code ec;
        if (!std::filesystem::exists(name, ec) || n == 99999) return name;
    }
}

class Viewer {
  public:
    Viewer(const ViewOptions& options, scene::Scene scene, render::SceneRenderer renderer,
           Pipeline pipeline)
        : options_(options),
          scene_(std::move(scene)),
          renderer_(std::move(renderer)),
          pipeline_(std::move(pipeline)),
          overlay_(options.overlay),
          heat_map_(options.heat_map) {
        const int configured = options.common.render.shadow_map_size;
        shadow_size_ = configured;
        shadows_on_size_ = configured > 0 ? configured : 1024;
        start_orbit_ = initial_orbit();
        orbit_ = start_orbit_;
        pipeline_.set_tile_stats_enabled(heat_map_);
    }
    ~Viewer() {
        if (texture_) SDL_DestroyTexture(texture_);
        if (sdl_renderer_) SDL_DestroyRenderer(sdl_renderer_);
        if (window_) SDL_DestroyWindow(window_);
        SDL_Quit();
    }
    Viewer(const Viewer&) = delete;
    Viewer& operator=(const Viewer&) = delete;

    Status open_window(const std::string& title);
    Status run();

  private:
    OrbitCamera initial_orbit() const;
    void handle(const SDL_Event& e);
    void key(SDL_Keycode k);
    void begin_move();
    void apply_camera();
    void reset_view();
    void set_shading(render::Shading s);
    void toggle_shadows();
    void change_threads(int delta);
    void toggle_heat_map();
    Status resize_to_output();
    void update_heat_map();
    // Frame N's stats into the overlay; its picture into the window's texture, then shown.
    void frame_done(const render::FrameStats& stats, double frame_ms);
    Status upload();
    void show();
    void decorate(const PixelView& view);
    Status save_screenshot(const std::string& path);

    const ViewOptions& options_;
    scene::Scene scene_;
    render::SceneRenderer renderer_;
    Pipeline pipeline_;

    SDL_Window* window_ = nullptr;
    SDL_Renderer* sdl_renderer_ = nullptr;
    SDL_Texture* texture_ = nullptr;
    int texture_width_ = 0, texture_height_ = 0;

    OrbitCamera start_orbit_, orbit_, last_good_orbit_;
    bool moved_ = false;         // the orbit camera replaced the contract's camera
    bool camera_dirty_ = false;  // the orbit changed since the last frame
    bool resize_pending_ = false;
    bool quit_ = false;
    bool overlay_, heat_map_;
    HeatMetric heat_metric_ = HeatMetric::time;
    HeatMap heat_;
    int shadow_size_ = 0, shadows_on_size_ = 1024;

    OverlayInfo info_;
    Clock::time_point fps_start_ = Clock::now();
    int fps_frames_ = 0;
};

OrbitCamera Viewer::initial_orbit() const {
    const render::ViewCamera& cam = renderer_.camera();
    const render::CameraOptions& o = options_.common.render.camera;
    const render::SceneBounds& b = renderer_.bounds();
    const vec3 forward = view_forward(cam.view);
    // Orbit around the target: --target with --eye, else the scene's centre (or, for a camera
    // that does not look at it, the point on the view axis at the centre's depth).
    float distance =
        o.eye && o.target ? length(*o.target - cam.eye) : dot(b.center - cam.eye, forward);
    if (!(distance > 1e-4f * b.radius)) distance = std::max(length(b.center - cam.eye), b.radius);
    const vec3 up = o.eye ? o.up.value_or(vec3(0.0f, 1.0f, 0.0f)) : vec3(0.0f, 1.0f, 0.0f);
    OrbitCamera orbit = OrbitCamera::from_view(cam.eye, forward, up, distance);
    orbit.set_distance_limits(1e-3f * b.radius, std::max(100.0f * b.radius, 10.0f * distance));
    return orbit;
}

Status Viewer::open_window(const std::string& title) {
    if (SDL_Init(SDL_INIT_VIDEO) != 0) return sdl_error("cannot start SDL video");
    const render::RenderSettings& s = renderer_.settings();
    window_ = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED,
                               s.width, s.height, SDL_WINDOW_RESIZABLE);
    if (!window_) return sdl_error("cannot open a window");
    // Presentation synchronised with the display where the driver can (no tearing).
    sdl_renderer_ = SDL_CreateRenderer(window_, -1, SDL_RENDERER_PRESENTVSYNC);
    if (!sdl_renderer_) sdl_renderer_ = SDL_CreateRenderer(window_, -1, 0);
    if (!sdl_renderer_) return sdl_error("cannot create an SDL renderer");
    return Status::success();
}

void Viewer::begin_move() {
    if (!moved_) last_good_orbit_ = orbit_;
    moved_ = true;
    camera_dirty_ = true;
}

void Viewer::apply_camera() {
    camera_dirty_ = false;
    render::CameraOptions base = options_.common.render.camera;
    base.fov_degrees = renderer_.camera().fov_degrees;
    const render::RenderSettings& s = renderer_.settings();
    Result<render::ViewCamera> cam = render::choose_view_camera(
        scene_, renderer_.bounds(), orbit_.camera_options(base), s.width, s.height);
    if (!cam.ok()) {  // explicit clip planes the new distance cannot keep: stay where it was
        orbit_ = last_good_orbit_;
        return;
    }
    renderer_.set_camera(*cam);
    last_good_orbit_ = orbit_;
}

void Viewer::reset_view() {
    const render::RenderSettings& s = renderer_.settings();
    Result<render::ViewCamera> cam = render::choose_view_camera(
        scene_, renderer_.bounds(), options_.common.render.camera, s.width, s.height);
    if (cam.ok()) renderer_.set_camera(*cam);
    orbit_ = start_orbit_;
    moved_ = camera_dirty_ = false;
}

void Viewer::set_shading(render::Shading shading) {
    if (Status st = renderer_.set_shading(shading); !st.ok()) warn(st.message());
}

void Viewer::toggle_shadows() {
    shadow_size_ = shadow_size_ > 0 ? 0 : shadows_on_size_;
    if (Status st = renderer_.set_shadow_map_size(shadow_size_); !st.ok()) {
        warn(st.message());
        shadow_size_ = renderer_.settings().shadow_map_size;
    }
}

void Viewer::change_threads(int delta) {
    const int threads = std::clamp(pipeline_.thread_count() + delta, 1, 256);
    if (threads == pipeline_.thread_count()) return;
    const cli::Options& o = options_.common;
    Result<Pipeline> p = Pipeline::create({threads, o.tile_size, o.batch_triangles});
    if (!p.ok()) {
        warn(p.status().message());
        return;
    }
    pipeline_ = std::move(p.value());
    pipeline_.set_tile_stats_enabled(heat_map_);
}

void Viewer::toggle_heat_map() {
    // off -> time per tile -> fragments per tile -> off
    if (!heat_map_) {
        heat_map_ = true;
        heat_metric_ = HeatMetric::time;
    } else if (heat_metric_ == HeatMetric::time) {
        heat_metric_ = HeatMetric::fragments;
    } else {
        heat_map_ = false;
    }
    heat_.clear();
    pipeline_.set_tile_stats_enabled(heat_map_);
}

void Viewer::key(SDL_Keycode k) {
    switch (k) {
        case SDLK_ESCAPE:
        case SDLK_q:
            quit_ = true;
            break;
        case SDLK_r:
            reset_view();
            break;
        case SDLK_1:
        case SDLK_KP_1:
            set_shading(render::Shading::lit);
            break;
        case SDLK_2:
        case SDLK_KP_2:
            set_shading(render::Shading::unlit);
            break;
        case SDLK_3:
        case SDLK_KP_3:
            set_shading(render::Shading::normal);
            break;
        case SDLK_4:
        case SDLK_KP_4:
            set_shading(render::Shading::depth);
            break;
        case SDLK_m:
            set_shading(render::Shading((int(renderer_.settings().shading) + 1) % 4));
            break;
        case SDLK_s:
            toggle_shadows();
            break;
        case SDLK_PLUS:
        case SDLK_EQUALS:
        case SDLK_KP_PLUS:
            change_threads(+1);
            break;
        case SDLK_MINUS:
        case SDLK_KP_MINUS:
            change_threads(-1);
            break;
        case SDLK_p:
        case SDLK_F12: {
            const std::string name = next_screenshot_name();
            if (Status st = save_screenshot(name); !st.ok())
                warn(st.message());
            else
                std::fprintf(stderr, "tessera-view: wrote %s\n", name.c_str());
            break;
        }
        case SDLK_o:
            overlay_ = !overlay_;
            break;
        case SDLK_h:
            toggle_heat_map();
            break;
        default:
            break;
    }
}

void Viewer::handle(const SDL_Event& e) {
    switch (e.type) {
        case SDL_QUIT:
            quit_ = true;
            break;
        case SDL_WINDOWEVENT:
            // With --frames the picture keeps the asked size (the window scales it), so that
            // a headless screenshot is the frame tessera-render draws.
            if (e.window.event == SDL_WINDOWEVENT_SIZE_CHANGED && options_.common.frames == 0)
                resize_pending_ = true;
            break;
        case SDL_MOUSEMOTION:
            if (e.motion.state & SDL_BUTTON_LMASK) {
                begin_move();
                orbit_.orbit_pixels(float(e.motion.xrel), float(e.motion.yrel));
            } else if (e.motion.state & (SDL_BUTTON_RMASK | SDL_BUTTON_MMASK)) {
                begin_move();
                orbit_.pan_pixels(float(e.motion.xrel), float(e.motion.yrel),
                                  renderer_.camera().fov_degrees, renderer_.settings().height);
            }
            break;
        case SDL_MOUSEWHEEL: {
            float steps = float(e.wheel.y);
            if (e.wheel.direction == SDL_MOUSEWHEEL_FLIPPED) steps = -steps;
            if (steps != 0.0f) {
                begin_move();
                orbit_.zoom_steps(steps);
            }
            break;
        }
        case SDL_KEYDOWN:
            key(e.key.keysym.sym);
            break;
        default:
            break;
    }
}

Status Viewer::resize_to_output() {
    resize_pending_ = false;
    int w = 0, h = 0;
    if (SDL_GetRendererOutputSize(sdl_renderer_, &w, &h) != 0) return sdl_error("window size");
    w = std::clamp(w, 1, kMaxImageSize);
    h = std::clamp(h, 1, kMaxImageSize);
    const render::RenderSettings& s = renderer_.settings();
    if (w == s.width && h == s.height) return Status::success();
    return renderer_.resize(w, h);
}

void Viewer::update_heat_map() {
    // The stats of the last draw's target: the main pass, unless no batch drew there.
    const int tile = pipeline_.tile_size();
    const render::RenderSettings& s = renderer_.settings();
    const int columns = pipeline_.tile_columns(), rows = pipeline_.tile_rows();
    if (columns != (s.width + tile - 1) / tile || rows != (s.height + tile - 1) / tile) {
        heat_.clear();
        return;
    }
    heat_.update(pipeline_.tile_stats(), columns, rows, tile, heat_metric_);
}

void Viewer::decorate(const PixelView& view) {
    const int scale = overlay_scale(view.width, view.height);
    info_.heat_map = heat_map_;
    info_.heat_metric = heat_metric_;
    info_.heat_max = 0;
    if (heat_map_ && !heat_.empty()) {
        heat_.draw(view);
        info_.heat_max = heat_.red_cost();
    }
    if (overlay_)
        draw_overlay(view, overlay_lines(info_), scale);
    else if (heat_map_)
        draw_heat_legend(view, info_, scale);
}

Status Viewer::upload() {
    const ColorImage& image = renderer_.color();
    const int w = image.width(), h = image.height();
    if (!texture_ || texture_width_ != w || texture_height_ != h) {
        if (texture_) SDL_DestroyTexture(texture_);
        // RGBA32 is the byte order R, G, B, A on every machine (ABGR8888 on little endian):
        // the colour image's bytes as they are.
        texture_ = SDL_CreateTexture(sdl_renderer_, SDL_PIXELFORMAT_RGBA32,
                                     SDL_TEXTUREACCESS_STREAMING, w, h);
        if (!texture_) return sdl_error("cannot create a texture");
        texture_width_ = w;
        texture_height_ = h;
    }
    void* pixels = nullptr;
    int pitch = 0;
    if (SDL_LockTexture(texture_, nullptr, &pixels, &pitch) != 0)
        return sdl_error("cannot lock the texture");
    // The one copy of the frame, then the overlay drawn over it in place.
    auto* bytes = static_cast<uint8_t*>(pixels);
    const size_t row_bytes = size_t(w) * sizeof(Rgba8);
    if (size_t(pitch) == row_bytes) {
        std::memcpy(bytes, image.row(0), row_bytes * size_t(h));
    } else {
        for (int y = 0; y < h; ++y)
            std::memcpy(bytes + ptrdiff_t(y) * pitch, image.row(y), row_bytes);
    }
    decorate({reinterpret_cast<Rgba8*>(bytes), w, h, pitch / ptrdiff_t(sizeof(Rgba8))});
    SDL_UnlockTexture(texture_);
    return Status::success();
}

void Viewer::show() {
    SDL_RenderClear(sdl_renderer_);
    SDL_RenderCopy(sdl_renderer_, texture_, nullptr, nullptr);
    SDL_RenderPresent(sdl_renderer_);
}

void Viewer::frame_done(const render::FrameStats& stats, double frame_ms) {
    const render::RenderSettings& s = renderer_.settings();
    info_.frame_ms = frame_ms;
    info_.counters = pipeline_.counters();
    info_.stats = stats;
    info_.threads = pipeline_.thread_count();
    info_.isa = pipeline_.isa();
    info_.tile_size = pipeline_.tile_size();
    info_.width = s.width;
    info_.height = s.height;
    info_.shading = s.shading;
    info_.shadow_map_size = s.shadow_map_size;
    if (heat_map_) update_heat_map();
    ++fps_frames_;
    const double elapsed = ms_since(fps_start_);
    if (elapsed >= 500.0) {
        info_.fps = 1000.0 * fps_frames_ / elapsed;
        fps_frames_ = 0;
        fps_start_ = Clock::now();
    }
}

Status Viewer::save_screenshot(const std::string& path) {
    ColorImage shot = renderer_.color();
    if (overlay_ || heat_map_) decorate(PixelView::of(shot));
    io::PngOptions png_options;
    png_options.level = options_.common.png_level;
    png_options.threads = options_.common.threads;
    Result<std::vector<uint8_t>> png = io::encode_png(shot, png_options);
    if (!png.ok()) return png.status();
    // As tessera-render's outputs: never over one of the scene's own files.
    io::OutputFiles out;
    if (Status s = out.stage(path, *png, "the screenshot"); !s.ok()) return s;
    for (const std::string& input : scene_.source_files)
        if (Status s = out.check_not_input(input, "a file of the scene"); !s.ok()) return s;
    return out.commit();
}

// With a core to spare (fewer workers than hardware threads), frame N + 1 renders in the
// background (SceneRenderer::submit_frame) while frame N is shown: the demo at 1920x1080 under
// Xvfb ran 60 frames in 0.76x the time with 1 worker on 2 cores. With every core a worker the
// overlap only made the window's copy and the workers take turns (1.07x), so the frames are
// drawn and shown in turn. Frame N's picture is copied into the window's texture before N + 1
// is submitted, and the events are handled between the two, so that whatever they change
// (camera, size, shading, threads, screenshots) happens while no frame is in flight.
Status Viewer::run() {
    const int frames = options_.common.frames;
    bool in_flight = false, uploaded = false;
    Clock::time_point submitted;
    for (int frame = 0;;) {
        if (in_flight) {
            in_flight = false;
            Result<render::FrameStats> stats = renderer_.finish_frame(pipeline_);
            if (!stats.ok()) return stats.status();
            // Timed from submission to the pipeline's end of the frame, not to this return.
            frame_done(*stats, std::chrono::duration<double, std::milli>(pipeline_.completed_at() -
                                                                         submitted)
                                   .count());
            if (Status st = upload(); !st.ok()) return st;
            uploaded = true;
            if (frames > 0 && ++frame >= frames) {
                show();
                break;
            }
        }
        for (SDL_Event e; SDL_PollEvent(&e);) handle(e);
        if (quit_) break;
        if (frames == 0 && (SDL_GetWindowFlags(window_) & SDL_WINDOW_MINIMIZED)) {
            SDL_WaitEventTimeout(nullptr, 100);  // nothing to show: wait for the window
            continue;
        }
        if (resize_pending_) {
            if (Status s = resize_to_output(); !s.ok()) return s;
        }
        if (camera_dirty_) apply_camera();

        pipeline_.reset_counters();
        submitted = Clock::now();
        const bool overlap =
            pipeline_.thread_count() < int(std::max(1u, std::thread::hardware_concurrency()));
        if (overlap) {
            if (Status s = renderer_.submit_frame(pipeline_); !s.ok()) return s;
            in_flight = true;
            if (uploaded) show();  // frame N, while N + 1 renders
            continue;
        }
        Result<render::FrameStats> stats = renderer_.render(&pipeline_);
        if (!stats.ok()) return stats.status();
        frame_done(*stats, ms_since(submitted));
        if (Status st = upload(); !st.ok()) return st;
        show();
        if (frames > 0 && ++frame >= frames) break;
    }
    if (!options_.screenshot.empty()) {
        if (Status st = save_screenshot(options_.screenshot); !st.ok()) return st;
        std::fprintf(stderr, "tessera-view: wrote %s\n", options_.screenshot.c_str());
    }
    return Status::success();
}

}  // namespace

int run_viewer(const ViewOptions& options) {
    const cli::Options& o = options.common;
    Result<scene::Scene> scene = [&] {
        const cli::SlowStepNotice notice(o.scene.empty() ? "building the demo scene"
                                                         : "loading " + o.scene);
        return o.scene.empty() ? Result<scene::Scene>(scene::make_demo_scene())
                               : scene::load_scene(o.scene, o.load);
    }();
    if (!scene.ok()) return fail(scene.status().message());
    for (const std::string& w : scene->warnings) warn(w);
    if (Status s = scene::validate(*scene); !s.ok())
        return fail(cli::scene_error_message(o, s, true));

    Result<render::SceneRenderer> renderer = [&] {
        const cli::SlowStepNotice notice("preparing the scene for drawing");
        return render::SceneRenderer::create(*scene, o.render);
    }();
    if (!renderer.ok()) return fail(cli::scene_error_message(o, renderer.status(), false));
    for (const std::string& w : renderer->camera().warnings) warn(w);
    Result<Pipeline> pipeline = Pipeline::create({o.threads, o.tile_size, o.batch_triangles});
    if (!pipeline.ok()) return fail(pipeline.status().message());

    const std::string title = "tessera-view: " + (o.scene.empty() ? std::string("demo") : o.scene);
    Viewer viewer(options, std::move(scene.value()), std::move(renderer.value()),
                  std::move(pipeline.value()));
    if (Status s = viewer.open_window(title); !s.ok()) return fail(s.message());
    if (Status s = viewer.run(); !s.ok()) return fail(s.message());
    return 0;
}

}  // namespace tessera::view
