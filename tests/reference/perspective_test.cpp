// Clipping against every plane, w <= 0 vertices and perspective-correct interpolation, checked
// against an independent ray caster in double precision.
#include <gtest/gtest.h>

#include <optional>

#include "reference/ray_caster.h"
#include "reference/support.h"

namespace tessera::test {
namespace {

struct WorldVertex {
    vec3 position;
    vec2 uv;
};

// Records, per pixel, the interpolated uv and world position and the depth of the last
// fragment written.
struct RecordingShader {
    using Vertex = WorldVertex;
    static constexpr int varying_count = 5;
    mat4 view_projection;
    struct Sample {
        bool hit = false;
        double u, v, x, y, z, depth;
        double du_dx, dv_dy;
    };
    std::vector<Sample>* samples = nullptr;
    int width = 0;

    VertexOutput<5> vertex(const Vertex& v) const {
        return {view_projection * vec4(v.position, 1.0f),
                {v.uv.x, v.uv.y, v.position.x, v.position.y, v.position.z}};
    }
    template <int N>
    void fragment(const FragmentInput<N, 5>& in, FragmentOutput<N>& out) const {
        for (int l = 0; l < N; ++l) {
            if (!in.active.lane(l)) continue;
            const int x = int(in.position.x.lane(l)), y = int(in.position.y.lane(l));
            Sample& s = (*samples)[size_t(y) * width + x];
            s = {
                true,          in[0].lane(l),    in[1].lane(l),     in[2].lane(l),    in[3].lane(l),
                in[4].lane(l), in.depth.lane(l), in.ddx(0).lane(l), in.ddy(1).lane(l)};
        }
        out.color = Vec4<Float<N>>(Float<N>(1.0f));
    }
};

struct Scene {
    std::vector<WorldVertex> vertices;
    std::vector<uint32_t> indices;
};

// Renders the scene and compares every pixel with the ray caster: coverage (away from edges and
// the near/far planes, where rounding may legitimately decide), interpolated uv and position,
// window depth, and the uv derivative.
void check_against_ray_caster(const Scene& scene, const Camera& cam, int w, int h,
                              int expect_min_covered) {
    std::vector<RecordingShader::Sample> samples(size_t(w) * h);
    RecordingShader shader;
    shader.view_projection = cam.view_projection(w, h);
    shader.samples = &samples;
    shader.width = w;
    Targets targets(w, h);
    DrawState state;
    state.cull = CullMode::none;
    auto stats =
        reference::draw(shader, std::span<const WorldVertex>(scene.vertices),
                        std::span<const uint32_t>(scene.indices), state, targets.framebuffer());
    ASSERT_TRUE(stats.ok()) << stats.status().message();

    int covered = 0, checked = 0;
    for (int py = 0; py < h; ++py) {
        for (int px = 0; px < w; ++px) {
            const Ray ray = pixel_ray(cam, w, h, px + 0.5, py + 0.5);
            std::optional<Hit> best;
            bool ambiguous = false;
            const WorldVertex* bv[3] = {};
            for (size_t t = 0; t < scene.indices.size(); t += 3) {
                const WorldVertex* v[3] = {&scene.vertices[scene.indices[t]],
                                           &scene.vertices[scene.indices[t + 1]],
                                           &scene.vertices[scene.indices[t + 2]]};
                auto hit = intersect(ray, v[0]->position, v[1]->position, v[2]->position);
                if (!hit) continue;
                const double margin = std::min({hit->b0, hit->b1, hit->b2});
                const bool in_depth = hit->view_depth >= cam.near_z && hit->view_depth <= cam.far_z;
                if (std::fabs(margin) < 2e-3 ||
                    std::fabs(hit->view_depth - cam.near_z) < 1e-3 * cam.near_z ||
                    std::fabs(hit->view_depth - cam.far_z) < 1e-3 * cam.far_z)
                    ambiguous = true;
                if (margin < 0 || !in_depth) continue;
                if (!best || hit->view_depth < best->view_depth) {
                    best = hit;
                    std::copy(v, v + 3, bv);
                }
            }
            const RecordingShader::Sample& s = samples[size_t(py) * w + px];
            if (ambiguous) continue;
            ++checked;
            ASSERT_EQ(s.hit, best.has_value()) << "pixel " << px << "," << py;
            if (!best) continue;
            ++covered;
            // The ray caster's uv, world position and window depth at any point of the screen.
            // Snapping vertices to 1/256 pixel moves every interpolated quantity by up to its
            // screen gradient times 1/512 px (far-away clipped vertices included, since
            // interpolation is a convex combination), so each tolerance follows the gradient.
            auto oracle_at = [&](double x, double y) {
                auto hit = intersect(pixel_ray(cam, w, h, x, y), bv[0]->position, bv[1]->position,
                                     bv[2]->position);
                const double b[3] = {hit->b0, hit->b1, hit->b2};
                std::array<double, 5> r{};
                for (int k = 0; k < 3; ++k) {
                    r[0] += b[k] * bv[k]->uv.x;
                    r[1] += b[k] * bv[k]->uv.y;
                    r[2] += b[k] * bv[k]->position.x;
                    r[3] += b[k] * bv[k]->position.z;
                }
                const double n = cam.near_z, f = cam.far_z, d = hit->view_depth;
                r[4] = ((f + n) / (f - n) - 2 * f * n / ((f - n) * d)) * 0.5 + 0.5;
                return r;
            };
            const auto expected = oracle_at(px + 0.5, py + 0.5);
            const auto right = oracle_at(px + 1.0, py + 0.5), down = oracle_at(px + 0.5, py + 1.0);
            const double got[5] = {s.u, s.v, s.x, s.z, s.depth};
            const char* names[5] = {"u", "v", "x", "z", "depth"};
            for (int k = 0; k < 5; ++k) {
                const double gradient =
                    2 * (std::fabs(right[k] - expected[k]) + std::fabs(down[k] - expected[k]));
                const double tolerance =
                    (k == 4 ? 1e-6 : 1e-4 * (1 + std::fabs(expected[k]))) + gradient * 4.0 / 256;
                EXPECT_NEAR(got[k], expected[k], tolerance)
                    << names[k] << " at pixel " << px << "," << py;
            }

            // du/dx by central difference of the ray caster's u across the pixel.
            auto u_at = [&](double x, double y) {
                auto hit = intersect(pixel_ray(cam, w, h, x, y), bv[0]->position, bv[1]->position,
                                     bv[2]->position);
                return hit->b0 * bv[0]->uv.x + hit->b1 * bv[1]->uv.x + hit->b2 * bv[2]->uv.x;
            };
            const double du_dx =
                (u_at(px + 0.5 + 1e-3, py + 0.5) - u_at(px + 0.5 - 1e-3, py + 0.5)) / 2e-3;
            EXPECT_NEAR(s.du_dx, du_dx, 1e-3 * std::max(1.0, std::fabs(du_dx))) << px << "," << py;
        }
    }
    EXPECT_GE(covered, expect_min_covered);
    EXPECT_GT(checked, w * h * 8 / 10);
}

Scene floor_quad(float half, float y, float z_near, float z_far) {
    return {{{{-half, y, z_near}, {0, 0}},
             {{half, y, z_near}, {8, 0}},
             {{half, y, z_far}, {8, 8}},
             {{-half, y, z_far}, {0, 8}}},
            {0, 1, 2, 0, 2, 3}};
}

TEST(Perspective, FloorCrossingTheNearPlaneWithVerticesBehindTheEye) {
    // The floor runs from 20 units behind the camera (w < 0 there) to 30 ahead.
    Camera cam{{0, 1, 0}, {0, 0.2f, -5}};
    check_against_ray_caster(floor_quad(20, 0, 20, -30), cam, 96, 64, 1500);
}

TEST(Perspective, FloorCrossingTheFarPlane) {
    Camera cam{{0, 2, 0}, {0, 1.5f, -5}};
    cam.far_z = 12;
    check_against_ray_caster(floor_quad(6, 0, -1, -40), cam, 80, 60, 800);
}

TEST(Perspective, TriangleCrossingEachSidePlane) {
    // A wall in front of the camera wider and taller than the view: it crosses the left,
    // right, top and bottom planes at once; and a tilted one poking out of one side at a time.
    Camera cam{{0, 0, 5}, {0, 0, 0}};
    Scene wall{{{{-30, -20, -2}, {0, 0}}, {{30, -20, 0}, {1, 0}}, {{0, 25, -1}, {0.5f, 1}}},
               {0, 1, 2}};
    check_against_ray_caster(wall, cam, 64, 48, 2500);
    for (int side = 0; side < 4; ++side) {
        const float sx = side == 0 ? -1.0f : side == 1 ? 1.0f : 0.0f;
        const float sy = side == 2 ? -1.0f : side == 3 ? 1.0f : 0.0f;
        Scene poke{{{{sx * 9 + sy * 0.5f, sy * 9 + sx * 0.5f, -1}, {1, 0}},
                    {{-sy * 1.0f, -sx * 1.0f, 0}, {0, 1}},
                    {{sy * 1.0f, sx * 1.0f, 0.5f}, {1, 1}}},
                   {0, 1, 2}};
        SCOPED_TRACE(side);
        check_against_ray_caster(poke, cam, 64, 48, 100);
    }
}

TEST(Perspective, HugeTriangleBeyondTheGuardBand) {
    // Near the eye its edges run thousands of pixels past the target, so the guard-band planes
    // cut it geometrically. (Much larger coordinates are fine too, but then float rounding of
    // the vertex transform itself, at 1e-7 of the coordinates, moves the edges by more than
    // this test's sub-pixel tolerance, as on any float pipeline.)
    Camera cam{{0, 1, 0}, {0.3f, 0.8f, -5}};
    cam.far_z = 1e4f;
    Scene huge{{{{-1e3f, 0, 1e3f}, {0, 0}}, {{1e3f, 0, 1e3f}, {1, 0}}, {{0, 0, -1e3f}, {0, 1}}},
               {0, 1, 2}};
    check_against_ray_caster(huge, cam, 64, 48, 800);
}

TEST(Perspective, TriangleEntirelyBehindTheEyeDrawsNothing) {
    Camera cam{{0, 0, 0}, {0, 0, -1}};
    Scene behind{{{{-1, -1, 2}, {0, 0}}, {{1, -1, 2}, {1, 0}}, {{0, 1, 3}, {0, 1}}}, {0, 1, 2}};
    std::vector<RecordingShader::Sample> samples(32 * 32);
    RecordingShader shader;
    shader.view_projection = cam.view_projection(32, 32);
    shader.samples = &samples;
    shader.width = 32;
    Targets targets(32, 32);
    DrawState state;
    state.cull = CullMode::none;
    auto stats =
        reference::draw(shader, std::span<const WorldVertex>(behind.vertices),
                        std::span<const uint32_t>(behind.indices), state, targets.framebuffer());
    ASSERT_TRUE(stats.ok());
    EXPECT_EQ(stats->triangles_culled, 1u);
    EXPECT_EQ(stats->fragments_shaded, 0u);
}

}  // namespace
}  // namespace tessera::test
