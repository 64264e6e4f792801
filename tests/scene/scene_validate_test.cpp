// scene::validate on materials: what a scene from any source must hold before the renderer
// trusts it (finite factors, cutoffs and texture transforms, known alpha modes).
#include <gtest/gtest.h>

#include <limits>

#include "scene/scene.h"

namespace tessera::scene {
namespace {

Scene one_material(const Material& m) {
    Scene s;
    s.materials.push_back(m);
    return s;
}

void expect_refused(const Material& m, const std::string& words) {
    const Status s = validate(one_material(m));
    ASSERT_FALSE(s.ok()) << words;
    EXPECT_EQ(s.code(), ErrorCode::bad_format);
    EXPECT_NE(s.message().find(words), std::string::npos) << s.message();
}

TEST(SceneValidate, MaterialsWithNonFiniteOrUnknownAlphaAndTransformsAreRefused) {
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    constexpr float inf = std::numeric_limits<float>::infinity();
    Material good;
    good.alpha_mode = AlphaMode::mask;
    good.alpha_cutoff = 0.25f;
    good.uv_transform = TextureTransform{{0.5f, 0.5f}, 1.0f, {2.0f, 2.0f}};
    EXPECT_TRUE(validate(one_material(good)).ok());

    Material m = good;
    m.alpha_cutoff = nan;
    expect_refused(m, "alphaCutoff");
    m = good;
    m.alpha_mode = AlphaMode(7);
    expect_refused(m, "alpha mode");
    for (TextureTransform t :
         {TextureTransform{{inf, 0}, 0, {1, 1}}, TextureTransform{{0, 0}, nan, {1, 1}},
          TextureTransform{{0, 0}, 0, {1, -inf}}}) {
        m = good;
        m.uv_transform = t;
        expect_refused(m, "texture transform");
    }
    m = good;
    m.base_color_factor.w = nan;
    expect_refused(m, "baseColorFactor");
}

}  // namespace
}  // namespace tessera::scene
