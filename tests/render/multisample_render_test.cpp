// The render contract's --msaa 4 in a whole frame (RenderSettings::msaa): an unlit rectangle over
// the background, each output pixel the rounded mean of its four samples, each sample the
// rectangle's colour when the eye ray through the sample's position (worked out here in double)
// meets the rectangle, else the background's. The fast pipeline and the reference give the same
// picture, and --msaa 1 is the one-sample frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "render/scene_renderer.h"
#include "render_scene.h"

namespace {

using namespace render_test;
using render::RenderSettings;
using render::Shading;

constexpr int kSize = 64;
constexpr double kX0 = -0.63, kX1 = 0.41, kY0 = -0.37, kY1 = 0.52;  // the rectangle, z = 0

TEST(MultisampleRender, EachPixelIsTheMeanOfItsFourSamples) {
    const scene::Scene s =
        scene_of({rectangle(float(kX0), float(kX1), float(kY0), float(kY1), 0.0f, 0)},
                 {plain(vec3(0.8f, 0.2f, 0.6f))});
    RenderSettings settings = front_view(Shading::unlit, kSize);
    settings.msaa = 4;
    const ColorImage fast = draw_picture(s, settings);
    const ColorImage reference = draw_picture(s, settings, false);
    ASSERT_EQ(fast.width(), kSize);
    ASSERT_EQ(fast.samples(), 1);
    const Rgba8 inside{to_byte(0.8), to_byte(0.2), to_byte(0.6), 255};
    const Rgba8 outside{to_byte(0.1), to_byte(0.1), to_byte(0.12), 255};
    int checked = 0, edge_pixels = 0;
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            ASSERT_EQ(fast.at(x, y), reference.at(x, y)) << x << ", " << y;
            int covered = 0;
            bool near_edge = false;  // a sample within 1/64 pixel of an edge: left unchecked
            for (const SamplePosition& p : kSamplePositions) {
                const double px = x + p.x / 256.0, py = y + p.y / 256.0;
                const PlanePoint hit = front_view_hit_at(px, py, 0.0, kSize);
                const double margin = front_view_hit_at(px + 1.0 / 64, py, 0.0, kSize).x - hit.x;
                for (const double d : {hit.x - kX0, kX1 - hit.x, hit.y - kY0, kY1 - hit.y})
                    near_edge = near_edge || std::fabs(d) < margin;
                covered += hit.x > kX0 && hit.x < kX1 && hit.y > kY0 && hit.y < kY1;
            }
            if (near_edge) continue;
            ++checked;
            edge_pixels += covered > 0 && covered < 4;
            auto mean = [&](uint8_t in, uint8_t out) {
                return uint8_t((covered * in + (4 - covered) * out + 2) / 4);
            };
            const Rgba8 want{mean(inside.r, outside.r), mean(inside.g, outside.g),
                             mean(inside.b, outside.b), 255};
            EXPECT_EQ(fast.at(x, y), want)
                << "pixel (" << x << ", " << y << "), " << covered << " samples in the rectangle";
        }
    }
    EXPECT_GT(checked, kSize * kSize * 9 / 10);
    EXPECT_GT(edge_pixels, 30);  // the outline (about 60 pixels around) is antialiased
}

TEST(MultisampleRender, OneSampleIsTheOrdinaryFrameAndOtherCountsAreRefused) {
    const scene::Scene s =
        scene_of({rectangle(float(kX0), float(kX1), float(kY0), float(kY1), 0.0f, 0)},
                 {plain(vec3(0.8f, 0.2f, 0.6f))});
    RenderSettings settings = front_view(Shading::lit, kSize);
    const ColorImage plain_frame = draw_picture(s, settings);
    settings.msaa = 1;
    const ColorImage one = draw_picture(s, settings);
    ASSERT_EQ(one.width(), kSize);
    EXPECT_TRUE(std::equal(one.pixels().begin(), one.pixels().end(), plain_frame.pixels().begin()));
    for (const int msaa : {0, 2, 8}) {
        settings.msaa = msaa;
        Result<render::SceneRenderer> r = render::SceneRenderer::create(s, settings);
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.status().code(), ErrorCode::invalid_argument);
        EXPECT_NE(r.status().message().find("--msaa"), std::string::npos);
    }
}

}  // namespace
