// What the scene fuzz targets share: the texture their scenes may name, and what tessera-render
// does with a scene after loading it, on a tiny frame: SceneRenderer::create (flattening,
// textures with mips, cameras, targets) and one frame with the shadow pass, through the fast
// pipeline and the reference one, which must agree on every triangle counter.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_support.h"
#include "render/scene_renderer.h"
#include "scene/scene.h"
#include "tessera/io/image_io.h"

namespace tessera::fuzz {

// dir/tex.png, a 4x4 gradient: a texture that inputs can name by a relative path.
inline void write_scene_texture(const std::string& dir) {
    ColorImage image = std::move(ColorImage::create(4, 4).value());
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) image.at(x, y) = {uint8_t(x * 60), uint8_t(y * 60), 200, 255};
    const std::vector<uint8_t> png = std::move(io::encode_png(image).value());
    write_file_or_die(dir + "/tex.png", png.data(), png.size());
}

inline void render_loaded_scene(const scene::Scene& scene) {
    if (Status s = scene::validate(scene); !s.ok()) {
        // Loaders promise a valid scene; a loaded scene that fails validation is a loader bug.
        std::fprintf(stderr, "a loaded scene fails scene::validate: %s\n", s.message().c_str());
        std::abort();
    }
    render::RenderSettings settings;
    settings.width = 24;
    settings.height = 16;
    settings.shadow_map_size = 16;
    Result<render::SceneRenderer> renderer = render::SceneRenderer::create(scene, settings);
    if (!renderer.ok()) {
        require_explained(renderer.status(), "SceneRenderer::create");
        return;
    }
    static std::optional<Pipeline> pipeline;
    if (!pipeline) pipeline.emplace(std::move(Pipeline::create({1, 16, 0}).value()));
    Result<render::FrameStats> fast = renderer->render(&*pipeline);
    Result<render::FrameStats> reference = renderer->render(nullptr);
    if (fast.ok() != reference.ok() ||
        (fast.ok() &&
         (fast->main_pass.triangles_rasterized != reference->main_pass.triangles_rasterized ||
          fast->shadow_pass.triangles_rasterized != reference->shadow_pass.triangles_rasterized))) {
        std::fprintf(stderr, "fast and reference frames of a loaded scene disagree\n");
        std::abort();
    }
    if (!fast.ok()) require_explained(fast.status(), "SceneRenderer::render");
}

}  // namespace tessera::fuzz
