// What tessera-render does with a scene after loading it, on a tiny frame: SceneRenderer::create
// (flattening, textures with mips, cameras, targets) and one frame with the shadow pass, through
// the fast pipeline and the reference one, which must agree on every triangle counter.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <optional>

#include "fuzz_support.h"
#include "render/scene_renderer.h"
#include "scene/scene.h"

namespace tessera::fuzz {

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
