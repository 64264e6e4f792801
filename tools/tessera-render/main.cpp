// tessera-render: renders the built-in demo scene to a PNG.
//
// This first version renders with the reference pipeline and takes --out, --size, --frames and
// --shadow-map; scene files and the rest of ../shared/render-contract.md come with the
// render-command work.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "demo_scene.h"
#include "demo_shaders.h"
#include "tessera/io/image_io.h"
#include "tessera/reference.h"

namespace {

using namespace tessera;

struct Options {
    std::string out = "demo.png";
    int width = 1920, height = 1080;
    int frames = 1;
    int shadow_map_size = 1024;
};

[[noreturn]] void usage_error(const std::string& message) {
    std::fprintf(stderr, "tessera-render: %s\n(try --help)\n", message.c_str());
    std::exit(2);
}

void print_help() {
    std::printf(
        "Usage: tessera-render [options]\n"
        "Renders the built-in demo scene.\n"
        "  --out FILE.png     output image (default demo.png)\n"
        "  --size WxH         image size (default 1920x1080)\n"
        "  --frames N         render N times and report the median and minimum (default 1)\n"
        "  --shadow-map N     shadow map size, 0 = no shadows (default 1024)\n"
        "  --help             this text\n");
}

int parse_int(const char* text, const char* option, int lo, int hi) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || v < lo || v > hi)
        usage_error(std::string(option) + " wants an integer in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "], got '" + text + "'");
    return int(v);
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> const char* {
            if (i + 1 >= argc) usage_error(arg + " needs a value");
            return argv[++i];
        };
        if (arg == "--help" || arg == "-h") {
            print_help();
            std::exit(0);
        } else if (arg == "--out") {
            o.out = value();
        } else if (arg == "--size") {
            const std::string v = value();
            const size_t x = v.find('x');
            if (x == std::string::npos) usage_error("--size wants WxH, got '" + v + "'");
            o.width = parse_int(v.substr(0, x).c_str(), "--size width", 1, kMaxImageSize);
            o.height = parse_int(v.substr(x + 1).c_str(), "--size height", 1, kMaxImageSize);
        } else if (arg == "--frames") {
            o.frames = parse_int(value(), "--frames", 1, 100000);
        } else if (arg == "--shadow-map") {
            o.shadow_map_size = parse_int(value(), "--shadow-map", 0, kMaxImageSize);
        } else {
            usage_error("unknown option '" + arg + "'");
        }
    }
    return o;
}

struct Renderer {
    const demo::Scene& scene;
    Options options;
    ColorImage color;
    DepthImage depth, shadow;
    demo::LitShader lit;
    demo::ShadowShader shadow_shader;

    Status render_frame() {
        if (options.shadow_map_size > 0) {
            shadow.clear(1.0f);
            DrawState state;
            state.cull = CullMode::none;
            for (const demo::Mesh& m : scene.meshes) {
                auto r = reference::draw(shadow_shader, std::span(m.vertices),
                                         std::span<const uint32_t>(m.indices), state,
                                         Framebuffer{nullptr, &shadow});
                if (!r.ok()) return r.status();
            }
        }
        color.clear(vec4(0.1f, 0.1f, 0.12f, 1.0f));
        depth.clear(1.0f);
        for (const demo::Mesh& m : scene.meshes) {
            lit.base_texture = m.texture ? m.texture->view() : TextureView{};
            auto r =
                reference::draw(lit, std::span(m.vertices), std::span<const uint32_t>(m.indices),
                                DrawState{}, Framebuffer{&color, &depth});
            if (!r.ok()) return r.status();
        }
        return Status::success();
    }
};

}  // namespace

int main(int argc, char** argv) {
    const Options options = parse(argc, argv);
    const demo::Scene scene = demo::make_demo_scene();

    Renderer renderer{scene, options, {}, {}, {}, {}, {}};
    auto color = ColorImage::create(options.width, options.height);
    auto depth = DepthImage::create(options.width, options.height);
    if (!color.ok() || !depth.ok()) {
        std::fprintf(stderr, "tessera-render: %s\n", color.status().message().c_str());
        return 1;
    }
    renderer.color = std::move(color.value());
    renderer.depth = std::move(depth.value());
    if (options.shadow_map_size > 0) {
        auto shadow = DepthImage::create(options.shadow_map_size, options.shadow_map_size);
        if (!shadow.ok()) {
            std::fprintf(stderr, "tessera-render: %s\n", shadow.status().message().c_str());
            return 1;
        }
        renderer.shadow = std::move(shadow.value());
    }

    // The scene's camera with the render contract's near/far rule, and its light camera.
    const vec3 centre = (scene.bounds_min + scene.bounds_max) * 0.5f;
    const float radius = length(scene.bounds_max - scene.bounds_min) * 0.5f;
    const float fov = 45.0f * 3.14159265358979f / 180.0f;
    const vec3 eye = scene.eye;
    const float dist = length(eye - centre);
    const float near_z = std::max(dist - 2 * radius, 0.01f * radius), far_z = dist + 2 * radius;
    const vec3 light_dir{-0.4f, -1.0f, -0.3f};
    const vec3 d = normalize(light_dir);
    const vec3 light_up = std::fabs(d.y) > 0.99f ? vec3(1, 0, 0) : vec3(0, 1, 0);
    const mat4 light_vp = mat4::orthographic(-radius, radius, -radius, radius, radius, 3 * radius) *
                          mat4::look_at(centre - d * (2 * radius), centre, light_up);

    renderer.lit.view_projection =
        mat4::perspective(fov, float(options.width) / float(options.height), near_z, far_z) *
        mat4::look_at(eye, scene.target, vec3(0, 1, 0));
    renderer.lit.light_view_projection = light_vp;
    renderer.lit.eye = eye;
    renderer.lit.light_dir = light_dir;
    renderer.lit.shadow_map =
        options.shadow_map_size > 0 ? renderer.shadow.as_texture() : TextureView{};
    renderer.shadow_shader.light_view_projection = light_vp;

    std::vector<double> times;
    for (int f = 0; f < options.frames; ++f) {
        const auto start = std::chrono::steady_clock::now();
        if (Status s = renderer.render_frame(); !s.ok()) {
            std::fprintf(stderr, "tessera-render: %s\n", s.message().c_str());
            return 1;
        }
        times.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
    }
    if (Status s = io::save_png(renderer.color, options.out); !s.ok()) {
        std::fprintf(stderr, "tessera-render: %s\n", s.message().c_str());
        return 1;
    }
    std::sort(times.begin(), times.end());
    const size_t n = times.size();
    const double median = n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
    size_t triangles = 0;
    for (const demo::Mesh& m : scene.meshes) triangles += m.indices.size() / 3;
    std::printf("wrote %s (%dx%d, %zu triangles, reference pipeline)\n", options.out.c_str(),
                options.width, options.height, triangles);
    std::printf("frame time: median %.1f ms, min %.1f ms over %d frame%s\n", median, times[0],
                options.frames, options.frames == 1 ? "" : "s");
    return 0;
}
