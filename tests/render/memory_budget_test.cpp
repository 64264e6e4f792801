// The renderer counts what it will allocate before it allocates (issue 16): one mesh instanced
// ten thousand times is refused under a small budget with both sizes, and drawn under a large one.
#include <gtest/gtest.h>

#include "render/scene_renderer.h"
#include "render_scene.h"

namespace {

using namespace render_test;

scene::Scene instanced(int copies) {
    scene::Scene s = scene_of({rectangle(0, 1, 0, 1, 0, 0)}, {plain(vec3(1.0f))});
    s.instances.resize(size_t(copies), s.instances.front());
    return s;
}

TEST(RendererMemoryBudget, InstancedGeometryOverTheBudgetIsRefusedBeforeFlattening) {
    const scene::Scene s = instanced(10000);
    render::RenderSettings settings;
    settings.width = 32;
    settings.height = 32;
    settings.shadow_map_size = 32;
    settings.memory_budget_bytes = 1 << 20;
    Result<render::SceneRenderer> r = render::SceneRenderer::create(s, settings);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::out_of_memory);
    EXPECT_NE(r.status().message().find("drawing the scene's 20000 triangles (after instancing)"),
              std::string::npos)
        << r.status().message();
    EXPECT_NE(r.status().message().find("more than the memory budget of 1.0 MB"), std::string::npos)
        << r.status().message();
    settings.memory_budget_bytes = UINT64_MAX;
    EXPECT_TRUE(render::SceneRenderer::create(s, settings).ok());
}

TEST(RendererMemoryBudget, TargetsCountToo) {
    render::RenderSettings settings;
    settings.width = 8192;
    settings.height = 8192;
    settings.shadow_map_size = 8192;
    settings.memory_budget_bytes = 256 << 20;  // the targets need 768 MB
    Result<render::SceneRenderer> r = render::SceneRenderer::create(instanced(1), settings);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::out_of_memory);
    EXPECT_NE(r.status().message().find("the colour, depth and shadow targets"), std::string::npos)
        << r.status().message();
}

}  // namespace
