// One frame of the demo: the shadow pass from the light, then the lit main pass, drawn by the
// fast pipeline or the reference one. Shared by tessera-render and the benchmarks.
#pragma once

#include "demo_scene.h"
#include "demo_shaders.h"
#include "tessera/pipeline.h"

namespace tessera::demo {

struct FrameSettings {
    int width = 1920, height = 1080;
    int shadow_map_size = 1024;  // 0: no shadow pass
};

class DemoFrame {
  public:
    // Allocates the targets and sets the cameras (the scene's camera with the render
    // contract's near/far rule and light camera).
    static Result<DemoFrame> create(const Scene& scene, const FrameSettings& settings);

    // pipeline == nullptr renders with the reference pipeline.
    Status render(Pipeline* pipeline);

    const ColorImage& color() const { return color_; }

  private:
    template <class S>
    Status draw(Pipeline* pipeline, const S& shader, const Mesh& m, const DrawState& state,
                const Framebuffer& target);

    const Scene* scene_ = nullptr;
    FrameSettings settings_;
    ColorImage color_;
    DepthImage depth_, shadow_;
    LitShader lit_;
    ShadowShader shadow_shader_;
};

}  // namespace tessera::demo
