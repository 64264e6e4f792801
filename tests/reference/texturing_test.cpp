// Perspective-correct texturing: a checkerboard floor receding to the horizon, sampled with the
// nearest filter, compared per pixel with the texel an exact ray caster says the pixel sees.
#include <gtest/gtest.h>

#include "reference/ray_caster.h"
#include "reference/support.h"
#include "tessera/texture.h"

namespace tessera::test {
namespace {

struct FloorVertex {
    vec3 position;
    vec2 uv;
};

struct TexturedShader {
    using Vertex = FloorVertex;
    static constexpr int varying_count = 2;
    mat4 view_projection;
    TextureView texture;
    Sampler sampler{Filter::nearest, Wrap::repeat, Wrap::repeat};

    VertexOutput<2> vertex(const Vertex& v) const {
        return {view_projection * vec4(v.position, 1.0f), {v.uv.x, v.uv.y}};
    }
    template <int N>
    void fragment(const FragmentInput<N, 2>& in, FragmentOutput<N>& out) const {
        out.color = sample<N>(texture, sampler, in.vec2_at(0), in.ddx2(0), in.ddy2(0));
    }
};

// An 8x8 texture whose every texel has its own colour: r = 16 x + 8, g = 16 y + 8.
Texture make_texel_id_texture() {
    std::vector<Rgba8> texels(64);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            texels[y * 8 + x] = {uint8_t(16 * x + 8), uint8_t(16 * y + 8), 0, 255};
    return std::move(Texture::create(TextureFormat::rgba8, 8, 8, texels.data(), false).value());
}

TEST(Texturing, RecedingCheckerboardIsPerspectiveCorrect) {
    const int w = 160, h = 120;
    // A floor 1 unit below the eye from 0.5 to 60 units ahead, uv = world (x, -z) / 4 so the
    // 8x8 texture repeats every 4 units and shrinks toward the horizon.
    const float x0 = -30, x1 = 30, z0 = -0.5f, z1 = -60;
    std::vector<FloorVertex> v{{{x0, 0, z0}, {x0 / 4, -z0 / 4}},
                               {{x1, 0, z0}, {x1 / 4, -z0 / 4}},
                               {{x1, 0, z1}, {x1 / 4, -z1 / 4}},
                               {{x0, 0, z1}, {x0 / 4, -z1 / 4}}};
    const std::vector<uint32_t> indices{0, 1, 2, 0, 2, 3};
    Camera cam{{0.3f, 1, 0}, {0.8f, 0.4f, -6}};
    cam.far_z = 200;

    const Texture texture = make_texel_id_texture();
    TexturedShader shader;
    shader.view_projection = cam.view_projection(w, h);
    shader.texture = texture.view();
    Targets t(w, h);
    DrawState state;
    state.cull = CullMode::none;
    auto r = reference::draw(shader, std::span<const FloorVertex>(v),
                             std::span<const uint32_t>(indices), state, t.framebuffer());
    ASSERT_TRUE(r.ok()) << r.status().message();

    int checked = 0, wrong = 0;
    for (int py = 0; py < h; ++py) {
        for (int px = 0; px < w; ++px) {
            // Where the pixel centre's ray meets the floor plane y = 0, in texels.
            auto texel_coords = [&](double x,
                                    double y) -> std::optional<std::pair<double, double>> {
                const Ray ray = pixel_ray(cam, w, h, x, y);
                if (ray.direction.y >= -1e-9) return std::nullopt;
                const double s = -ray.origin.y / ray.direction.y;
                const double hx = ray.origin.x + s * ray.direction.x;
                const double hz = ray.origin.z + s * ray.direction.z;
                if (hx < x0 || hx > x1 || hz > z0 || hz < z1) return std::nullopt;
                return std::pair{hx / 4 * 8, -hz / 4 * 8};
            };
            const auto c = texel_coords(px + 0.5, py + 0.5);
            const auto cx = texel_coords(px + 1.0, py + 0.5), cy = texel_coords(px + 0.5, py + 1.0);
            if (!c || !cx || !cy) continue;
            // Skip pixels whose texel coordinate is within snapping reach of a texel boundary.
            const double reach =
                4.0 / 256 * 2 *
                    (std::fabs(cx->first - c->first) + std::fabs(cy->first - c->first) +
                     std::fabs(cx->second - c->second) + std::fabs(cy->second - c->second)) +
                1e-4;
            auto near_boundary = [&](double s) { return std::fabs(s - std::round(s)) < reach; };
            if (near_boundary(c->first) || near_boundary(c->second)) continue;
            const int tx = ((int(std::floor(c->first)) % 8) + 8) % 8;
            const int ty = ((int(std::floor(c->second)) % 8) + 8) % 8;
            ++checked;
            const Rgba8 got = t.color.at(px, py);
            if (got.r != 16 * tx + 8 || got.g != 16 * ty + 8) ++wrong;
            EXPECT_EQ(got.r, 16 * tx + 8) << px << "," << py;
            EXPECT_EQ(got.g, 16 * ty + 8) << px << "," << py;
            if (wrong > 20) FAIL() << "too many wrong texels";
        }
    }
    EXPECT_GT(checked, w * h / 3);
}

}  // namespace
}  // namespace tessera::test
