// Shaders and seeded scene generators of the fast pipeline tests. Scenes are plain vertex and
// index buffers with clip-space positions computed here, so the same buffers go through both
// pipelines and a perspective camera's w < 0 vertices reach the pipelines unchanged.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "reference/ray_caster.h"
#include "reference/support.h"
#include "tessera/isa_kernels.h"
namespace tessera::test {

// attr: [0] triangle id (the same on the triangle's three vertices), [1..2] uv, [3..5] normal.
struct SceneVertex {
    vec4 position;
    std::array<float, 6> attr{};
};

enum class Paint {
    gradient,     // colour from uv, depth and facing: smooth, so a 1-unit tolerance means something
    lit,          // gradient times diffuse light from the interpolated, normalised normal
    derivatives,  // blue from the exact screen-space derivatives of uv
    id,           // red/green encode the triangle id exactly: comparisons of it are exact
};

// The shader of every comparison: paints, optionally records per pixel which triangles were
// shaded there, and optionally discards on patterns that are exact (pixel position, triangle
// id) so that discarding never depends on rounding.
struct SceneShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 6;

    Paint paint = Paint::gradient;
    PixelRecord* record = nullptr;
    bool discard_pattern = false;

    VertexOutput<6> vertex(const Vertex& v) const { return {v.position, v.attr}; }

    template <int N>
    void fragment(const FragmentInput<N, 6>& in, FragmentOutput<N>& out) const {
        using F = Float<N>;
        const F id = floor(in[0] + F(0.5f));
        if (record) {
            for (int l = 0; l < N; ++l)
                if (in.active.lane(l))
                    record->add(in.position.x.lane(l), in.position.y.lane(l), uint32_t(id.lane(l)));
        }
        if (discard_pattern) {
            // Every fourth pixel along a diagonal pattern, and every triangle whose id is 1 mod 5.
            const Int<N> x = truncate_to_int(in.position.x), y = truncate_to_int(in.position.y);
            const Int<N> i = truncate_to_int(id);
            const Int<N> five = Int<N>(5);
            const Int<N> quotient = truncate_to_int(id * F(0.2f) + F(0.01f));
            out.discard(((x + y * Int<N>(3)) & Int<N>(3)) == Int<N>(0));
            out.discard((i - quotient * five) == Int<N>(1));
        }
        const F u = in[1], v = in[2];
        // Blue mixes in the fragment's depth, so that a wrong in.depth shows in the picture.
        Vec3<F> c{saturate(u), saturate(v),
                  saturate(F(0.5f) - F(0.25f) * (u + v) + F(0.5f) * in.depth)};
        if (!in.front_facing) c = {c.z, c.x, c.y};
        switch (paint) {
            case Paint::gradient:
                break;
            case Paint::lit: {
                const Vec3<F> n = normalize(in.vec3_at(3));
                const Vec3<F> light = splat<F>(vec3(0.48f, 0.8f, 0.36f));
                const F diffuse = max(dot(n, light), F(0.0f));
                c = c * (F(0.15f) + F(0.85f) * diffuse);
                break;
            }
            case Paint::derivatives: {
                const F g = abs(in.ddx(1)) + abs(in.ddy(2)) + abs(in.ddy(1)) + abs(in.ddx(2));
                c.z = F(1.0f) / (F(1.0f) + F(40.0f) * g);
                break;
            }
            case Paint::id: {
                const F hi = floor(id * F(1.0f / 256.0f));
                const F lo = id - hi * F(256.0f);
                c = {lo * F(1.0f / 255.0f), hi * F(1.0f / 255.0f), F(0.0f)};
                break;
            }
        }
        out.color = {c.x, c.y, c.z, F(1.0f)};
    }
};

// The colour Paint::id gives triangle `id`.
inline Rgba8 id_colour(uint32_t id) { return {uint8_t(id & 255u), uint8_t(id >> 8), 0, 255}; }

struct Mesh {
    std::vector<SceneVertex> vertices;
    std::vector<uint32_t> indices;

    void add_triangle(const vec4& a, const vec4& b, const vec4& c, uint32_t id, std::mt19937& rng) {
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        const uint32_t base = uint32_t(vertices.size());
        for (const vec4& p : {a, b, c}) {
            vertices.push_back({p, {float(id), unit(rng), unit(rng), 0, 0, 0}});
        }
        indices.insert(indices.end(), {base, base + 1, base + 2});
    }
    size_t triangles() const { return indices.size() / 3; }
    std::vector<uint16_t> indices16() const { return {indices.begin(), indices.end()}; }
};

// No culling and no depth test: the last face wins each pixel, so any fragment shaded out of
// submission order shows.
inline DrawState last_face_wins() {
    DrawState state;
    state.cull = CullMode::none;
    state.depth_func = DepthFunc::always;
    return state;
}

// SceneShader's vertices, and a fragment shader that throws std::runtime_error("fragment
// failed"): a shader's failure in any worker.
struct ThrowingShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 6;
    SceneShader inner;
    VertexOutput<6> vertex(const Vertex& v) const { return inner.vertex(v); }
    template <int N>
    void fragment(const FragmentInput<N, 6>&, FragmentOutput<N>&) const {
        throw std::runtime_error("fragment failed");
    }
};

// Callbacks (shader, mesh, state, target) for scenes drawn twice: each mesh drawn at once with
// its stats kept, or submitted.
inline auto drawing_with(Pipeline& p, std::vector<DrawStats>& stats) {
    return [&p, &stats](const SceneShader& s, const Mesh& m, const DrawState& st,
                        const Framebuffer& t) {
        const Result<DrawStats> r = p.draw(s, std::span<const SceneVertex>(m.vertices),
                                           std::span<const uint32_t>(m.indices), st, t);
        ASSERT_TRUE(r.ok()) << r.status().message();
        stats.push_back(*r);
    };
}
inline auto submitting_to(Pipeline& p) {
    return [&p](const SceneShader& s, const Mesh& m, const DrawState& st, const Framebuffer& t) {
        ASSERT_TRUE(p.submit(s, std::span<const SceneVertex>(m.vertices),
                             std::span<const uint32_t>(m.indices), st, t)
                        .ok());
    };
}

// Radii log-uniform between lo and hi.
inline float log_uniform(std::mt19937& rng, float lo, float hi) {
    std::uniform_real_distribution<float> t(std::log(lo), std::log(hi));
    return std::exp(t(rng));
}

// A face's corner in window space (pixels) with some depth value z.
struct WindowCorner {
    float x, y, z;
};

// dz/dx and dz/dy, per pixel, of the plane through three corners, in double.
struct PlaneSlopes {
    double dx, dy;
};
inline PlaneSlopes plane_slopes(const WindowCorner (&c)[3]) {
    const double ax = c[1].x - c[0].x, ay = c[1].y - c[0].y, az = c[1].z - c[0].z;
    const double bx = c[2].x - c[0].x, by = c[2].y - c[0].y, bz = c[2].z - c[0].z;
    const double det = ax * by - ay * bx;
    return {(az * by - ay * bz) / det, (ax * bz - az * bx) / det};
}

// Triangles given in clip space with w = 1: sizes from a fraction of a pixel to twice the
// target, centres around and beyond the target, random winding, depths that poke through the
// near and far planes. With `flat_layers`, each triangle has one depth of its own, all distinct
// and well apart, so depth-tested draws never tie.
inline Mesh soup_2d(uint32_t seed, int w, int h, int count, bool flat_layers = false,
                    uint32_t first_id = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> cx(-0.25f * w, 1.25f * w), cy(-0.25f * h, 1.25f * h);
    std::uniform_real_distribution<float> angle(0.0f, float(2 * M_PI)), spread(0.3f, 1.0f);
    std::uniform_real_distribution<float> depth(-1.3f, 1.3f);
    std::vector<int> layer(count);
    std::iota(layer.begin(), layer.end(), 0);
    std::shuffle(layer.begin(), layer.end(), rng);
    Mesh m;
    const float largest = 2.0f * float(std::max(w, h));
    for (int t = 0; t < count; ++t) {
        const float r = log_uniform(rng, 0.2f, largest);
        const float x0 = cx(rng), y0 = cy(rng);
        const float layer_z = -0.95f + 1.9f * float(layer[t]) / float(std::max(count, 1));
        vec4 p[3];
        for (vec4& q : p) {
            const float a = angle(rng), s = r * spread(rng);
            const float x = x0 + s * std::cos(a), y = y0 + s * std::sin(a);
            q = {2.0f * x / float(w) - 1.0f, 1.0f - 2.0f * y / float(h),
                 flat_layers ? layer_z : depth(rng), 1.0f};
        }
        m.add_triangle(p[0], p[1], p[2], first_id + uint32_t(t), rng);
    }
    return m;
}

// A draw with `state` is refused by both pipelines as invalid_argument, the message naming
// `field`; nothing else about the draw is wrong.
inline void expect_refused(const DrawState& state, const std::string& field) {
    Targets t(8, 8);
    const Mesh m = soup_2d(1, 8, 8, 2);
    Result<Pipeline> p = Pipeline::create({1, 16, 0});
    ASSERT_TRUE(p.ok());
    const SceneShader s;
    const std::span<const SceneVertex> v(m.vertices);
    const Indices i(m.indices);
    for (const Result<DrawStats>& r : {p->draw(s, v, i, state, t.framebuffer()),
                                       reference::draw(s, v, i, state, t.framebuffer())}) {
        ASSERT_FALSE(r.ok()) << field;
        EXPECT_EQ(r.status().code(), ErrorCode::invalid_argument);
        EXPECT_NE(r.status().message().find(field), std::string::npos) << r.status().message();
    }
}

// Long thin triangles (5 to 150 pixels long, 0.3 to 4 wide) at any angle, each vertex at its own
// depth in (-0.99, 0.99): the depth slope across a sliver reaches the whole depth range within a
// pixel or two, which is where depth interpolation in float loses most against the reference.
inline Mesh slivers(uint32_t seed, int w, int h, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> px(-20.0f, float(w) + 20.0f),
        py(-20.0f, float(h) + 20.0f);
    std::uniform_real_distribution<float> angle(0.0f, float(2 * M_PI)), depth(-0.99f, 0.99f);
    std::uniform_real_distribution<float> length(5.0f, 150.0f), width(0.3f, 4.0f);
    Mesh m;
    for (int t = 0; t < count; ++t) {
        const float x = px(rng), y = py(rng), a = angle(rng), l = length(rng), d = width(rng);
        const float dx = std::cos(a), dy = std::sin(a);
        const vec2 p[3] = {{x, y},
                           {x + dx * l, y + dy * l},
                           {x + dx * l * 0.5f - dy * d, y + dy * l * 0.5f + dx * d}};
        vec4 q[3];
        for (int i = 0; i < 3; ++i)
            q[i] = {2.0f * p[i].x / float(w) - 1.0f, 1.0f - 2.0f * p[i].y / float(h), depth(rng),
                    1.0f};
        m.add_triangle(q[0], q[1], q[2], uint32_t(t + 1), rng);
    }
    return m;
}

// Triangles in world space around a perspective camera, many of them reaching behind it (w < 0
// vertices), some beyond the far plane.
inline Mesh soup_perspective(uint32_t seed, int w, int h, int count, const Camera& cam) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> box(-6.0f, 6.0f), ahead(-14.0f, 7.0f);
    std::uniform_real_distribution<float> dir(-1.0f, 1.0f);
    const mat4 vp = cam.view_projection(w, h);
    Mesh m;
    for (int t = 0; t < count; ++t) {
        const vec3 centre{box(rng), box(rng) * 0.6f, ahead(rng)};
        const float r = log_uniform(rng, 0.005f, 12.0f);
        vec4 p[3];
        for (vec4& q : p) {
            const vec3 d{dir(rng), dir(rng), dir(rng)};
            q = vp * vec4(centre + d * r, 1.0f);
        }
        m.add_triangle(p[0], p[1], p[2], uint32_t(t + 1), rng);
    }
    return m;
}

// A camera at the origin looking down -z; one triangle per plane of a family of parallel planes
// tilted towards the camera, drawn in shuffled order. Planes are 0.15 apart, so wherever two
// triangles overlap their depths differ by far more than any rounding and a depth test has one
// right answer; the tilted planes reach behind the camera, so large triangles get clipped.
inline Mesh layered_planes(uint32_t seed, int w, int h, int count, Camera& cam) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> tilt(-1.2f, 1.2f), offset(-3.0f, 3.0f);
    std::uniform_real_distribution<float> angle(0.0f, float(2 * M_PI));
    cam = Camera{{0, 0, 0}, {0, 0, -1}};
    const mat4 vp = cam.view_projection(w, h);
    const vec3 n = normalize(vec3(tilt(rng), tilt(rng), 1.0f));
    const vec3 t1 = normalize(cross(n, vec3(0, 1, 0)));
    const vec3 t2 = cross(n, t1);
    std::vector<int> order(count);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    Mesh m;
    for (int k : order) {
        const float distance = 1.0f + 0.15f * float(k);
        const vec3 centre = n * -distance + t1 * offset(rng) + t2 * offset(rng);
        const float r = log_uniform(rng, 0.05f, 8.0f);
        vec4 p[3];
        for (vec4& q : p) {
            const float a = angle(rng);
            q = vp * vec4(centre + t1 * (r * std::cos(a)) + t2 * (r * std::sin(a)), 1.0f);
        }
        m.add_triangle(p[0], p[1], p[2], uint32_t(k + 1), rng);
    }
    return m;
}

// A floor grid on y = 0 that runs from behind the camera to beyond its far plane (indexed,
// every inner vertex shared by six triangles), uv across the whole floor.
inline Mesh floor_grid(const mat4& vp, int columns, int rows) {
    Mesh m;
    const float x0 = -20, x1 = 20, z0 = 8, z1 = -60;
    for (int j = 0; j <= rows; ++j) {
        for (int i = 0; i <= columns; ++i) {
            const float u = float(i) / float(columns), v = float(j) / float(rows);
            const vec3 p{x0 + (x1 - x0) * u, 0.0f, z0 + (z1 - z0) * v};
            m.vertices.push_back({vp * vec4(p, 1.0f), {0, u, v, 0, 1, 0}});
        }
    }
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < columns; ++i) {
            const uint32_t a = uint32_t(j * (columns + 1) + i), b = a + 1,
                           c = a + uint32_t(columns) + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    }
    return m;
}

// A UV sphere, outward faces counter-clockwise as seen from outside, with unit normals.
inline void add_sphere(Mesh& m, const mat4& vp, vec3 centre, float radius, int rings,
                       int segments) {
    const uint32_t base = uint32_t(m.vertices.size());
    for (int i = 0; i <= rings; ++i) {
        const float theta = float(M_PI) * float(i) / float(rings);
        for (int j = 0; j <= segments; ++j) {
            const float phi = 2.0f * float(M_PI) * float(j) / float(segments);
            const vec3 n{std::sin(theta) * std::cos(phi), std::cos(theta),
                         std::sin(theta) * std::sin(phi)};
            m.vertices.push_back(
                {vp * vec4(centre + n * radius, 1.0f),
                 {0, float(j) / float(segments), float(i) / float(rings), n.x, n.y, n.z}});
        }
    }
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < segments; ++j) {
            const uint32_t a = base + uint32_t(i * (segments + 1) + j), b = a + 1,
                           c = a + uint32_t(segments) + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    }
}

// The camera of the floor-and-spheres scene: above the floor, looking ahead and down so the
// horizon crosses the picture.
inline Camera floor_camera() { return Camera{{0.3f, 1.6f, 0.0f}, {0.8f, 0.7f, -6.0f}}; }

// Spheres well above the floor and well apart from each other, so that wherever two surfaces
// overlap in the picture their depths differ by far more than rounding.
inline Mesh spheres(const mat4& vp, int rings, int segments) {
    Mesh m;
    add_sphere(m, vp, {-1.2f, 1.0f, -4.0f}, 0.7f, rings, segments);
    add_sphere(m, vp, {0.9f, 1.2f, -6.5f}, 1.0f, rings, segments);
    add_sphere(m, vp, {2.5f, 0.9f, -3.2f}, 0.45f, rings, segments);
    add_sphere(m, vp, {-0.2f, 2.4f, -9.0f}, 1.2f, rings, segments);
    return m;
}

// ---------------------------------------------------------------------------------------------
// Exactly placed geometry for the watertightness and order tests: window positions in 1/256
// pixel on power-of-two targets, where window_fixed_to_clip is exact.

inline SceneVertex fixed_vertex(Fixed2 p, int w, int h, uint32_t id = 0) {
    return {window_fixed_to_clip(p.x, p.y, w, h), {float(id), 0.5f, 0.5f, 0, 0, 0}};
}

// A grid of jittered vertices over (and beyond) the target, indexed, with alternating diagonals:
// every pixel centre of the target lies in exactly one of its triangles.
inline Mesh jittered_grid(uint32_t seed, int w, int h, int columns, int rows) {
    std::mt19937 rng(seed);
    const int64_t x0 = -300, y0 = -300, x1 = int64_t(w) * 256 + 300, y1 = int64_t(h) * 256 + 300;
    const int64_t sx = (x1 - x0) / columns, sy = (y1 - y0) / rows;
    std::uniform_int_distribution<int64_t> jx(-sx / 3, sx / 3), jy(-sy / 3, sy / 3);
    Mesh m;
    for (int j = 0; j <= rows; ++j) {
        for (int i = 0; i <= columns; ++i) {
            const bool border = i == 0 || j == 0 || i == columns || j == rows;
            Fixed2 p{x0 + sx * i, y0 + sy * j};
            if (i == columns) p.x = x1;
            if (j == rows) p.y = y1;
            // Some vertices exactly on pixel centres, where the fill rule decides; the others
            // jittered by under a third of a cell, so every quad stays convex.
            if (!border && (i + j) % 7 == 0 && sx > 512 && sy > 512)
                p = {(p.x / 256) * 256 + 128, (p.y / 256) * 256 + 128};
            else if (!border)
                p = {p.x + jx(rng), p.y + jy(rng)};
            m.vertices.push_back(fixed_vertex(p, w, h));
            m.vertices.back().attr[1] = float(i) / float(columns);
            m.vertices.back().attr[2] = float(j) / float(rows);
        }
    }
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < columns; ++i) {
            const uint32_t a = uint32_t(j * (columns + 1) + i), b = a + 1,
                           c = a + uint32_t(columns) + 1, d = c + 1;
            if ((i + j) % 2)
                m.indices.insert(m.indices.end(), {a, c, d, a, d, b});
            else
                m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
        }
    }
    return m;
}

// Count-only shading: DepthFunc::always without depth writes, no culling, so every covered
// pixel centre is shaded.
inline DrawState counting_state(CullMode cull = CullMode::none) {
    DrawState s;
    s.cull = cull;
    s.depth_func = DepthFunc::always;
    s.depth_write = false;
    return s;
}

}  // namespace tessera::test

// SceneShader's kernels for every ISA, compiled once (kernels/scene_shader_kernels.cpp) rather
// than in each of the twenty test files that draw with it: they were half of each one's compile.
TESSERA_DECLARE_SHADER_KERNELS(tessera::test::SceneShader)
