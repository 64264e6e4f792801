// The render contract's shaders have kernels for every ISA (tools/render/scene_kernels_*.cpp,
// compiled by tessera_add_shaders): a pipeline capped at each ISA this CPU has uses it, and
// every one of them draws the demo the scalar kernels draw, pixel for pixel, in every shading
// mode; and that is the reference pipeline's picture (but for depth shading, whose depth the fast
// pipeline interpolates from a float plane within 1e-6 of the reference's: a value at a rounding
// boundary of the 8-bit output may differ by one).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "render/scene_renderer.h"
#include "scene/demo_scene.h"

namespace {

using namespace tessera;
using render::RenderSettings;
using render::Shading;

ColorImage render_demo(Shading shading, Pipeline* pipeline) {
    static const scene::Scene demo = scene::make_demo_scene();
    RenderSettings settings;
    settings.width = 96;
    settings.height = 72;
    settings.shading = shading;
    settings.shadow_map_size = 128;
    auto r = render::SceneRenderer::create(demo, settings);
    EXPECT_TRUE(r.ok()) << r.status().message();
    if (!r.ok()) return {};
    auto stats = r->render(pipeline);
    EXPECT_TRUE(stats.ok()) << stats.status().message();
    return r->color();
}

int mismatches(const ColorImage& a, const ColorImage& b) {
    if (a.width() != b.width() || a.height() != b.height()) return -1;
    int bad = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) bad += !(a.at(x, y) == b.at(x, y));
    return bad;
}

TEST(IsaKernels, EveryIsaDrawsTheReferencePicture) {
    for (Shading shading : {Shading::lit, Shading::unlit, Shading::normal, Shading::depth}) {
        SCOPED_TRACE(render::shading_name(shading));
        ColorImage expected;
        for (simd::Isa isa :
             {simd::Isa::scalar, simd::Isa::sse4, simd::Isa::avx2, simd::Isa::avx512}) {
            if (!simd::cpu_supports(isa)) continue;
            SCOPED_TRACE(simd::isa_name(isa));
            PipelineConfig config{2, 32, 0};
            config.max_isa = isa;
            auto pipeline = Pipeline::create(config);
            ASSERT_TRUE(pipeline.ok()) << pipeline.status().message();
            EXPECT_EQ(pipeline->isa(), isa);
            ColorImage image = render_demo(shading, &pipeline.value());
            if (isa == simd::Isa::scalar) {
                if (shading != Shading::depth) {
                    EXPECT_EQ(mismatches(image, render_demo(shading, nullptr)), 0);
                }
                expected = std::move(image);
            } else {
                EXPECT_EQ(mismatches(image, expected), 0);
            }
        }
    }
}

TEST(IsaKernels, ThePipelineTakesTheBestIsaOfTheCpu) {
    auto pipeline = Pipeline::create({1, 64, 0});
    ASSERT_TRUE(pipeline.ok());
    EXPECT_EQ(pipeline->isa(), simd::best_cpu_isa());
}

TEST(IsaKernels, TesseraIsaCapsItAndAWrongValueIsAnError) {
    const char* saved = std::getenv("TESSERA_ISA");
    const std::string restore = saved ? saved : "";
    setenv("TESSERA_ISA", "scalar", 1);
    auto capped = Pipeline::create({1, 64, 0});
    ASSERT_TRUE(capped.ok());
    EXPECT_EQ(capped->isa(), simd::Isa::scalar);
    setenv("TESSERA_ISA", "avx1024", 1);
    auto wrong = Pipeline::create({1, 64, 0});
    ASSERT_FALSE(wrong.ok());
    EXPECT_EQ(wrong.status().code(), ErrorCode::invalid_argument);
    EXPECT_NE(wrong.status().message().find("TESSERA_ISA"), std::string::npos)
        << wrong.status().message();
    EXPECT_NE(wrong.status().message().find("avx1024"), std::string::npos);
    if (saved)
        setenv("TESSERA_ISA", restore.c_str(), 1);
    else
        unsetenv("TESSERA_ISA");
}

}  // namespace
