#include "demo_scene.h"

#include <cmath>

namespace tessera::demo {

namespace {

constexpr float kPi = 3.14159265358979f;

void append(Mesh& mesh, const MeshVertex& v) { mesh.vertices.push_back(v); }

void add_quad_indices(Mesh& mesh, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
}

Mesh make_floor(float half, float tiles, const Texture* texture) {
    Mesh m;
    m.texture = texture;
    const vec3 n{0, 1, 0}, white{1, 1, 1};
    append(m, {{-half, 0, half}, n, {0, tiles}, white});
    append(m, {{half, 0, half}, n, {tiles, tiles}, white});
    append(m, {{half, 0, -half}, n, {tiles, 0}, white});
    append(m, {{-half, 0, -half}, n, {0, 0}, white});
    add_quad_indices(m, 0, 1, 2, 3);
    return m;
}

// A torus knot tube: a sculpted-looking shape that shows shadows and specular highlights.
Mesh make_torus_knot(const vec3& centre, float scale, const vec3& color, int p, int q, int segments,
                     int sides) {
    Mesh m;
    auto curve = [&](float t) {
        const float r = 2.0f + std::cos(q * t);
        return vec3(r * std::cos(p * t), 1.2f * std::sin(q * t), r * std::sin(p * t)) * 0.5f;
    };
    for (int i = 0; i <= segments; ++i) {
        const float t = 2 * kPi * i / segments;
        const vec3 c = curve(t), next = curve(t + 1e-3f);
        const vec3 tangent = normalize(next - c);
        vec3 side = normalize(cross(tangent, vec3(0, 1, 0)));
        if (!(length(side) > 0.5f)) side = vec3(1, 0, 0);
        const vec3 up = cross(side, tangent);
        for (int j = 0; j <= sides; ++j) {
            const float a = 2 * kPi * j / sides;
            const vec3 n = side * std::cos(a) + up * std::sin(a);
            append(m, {centre + (c + n * 0.22f) * scale,
                       n,
                       {float(i) / segments, float(j) / sides},
                       color});
        }
    }
    for (int i = 0; i < segments; ++i)
        for (int j = 0; j < sides; ++j) {
            const uint32_t a = i * (sides + 1) + j, b = a + sides + 1;
            add_quad_indices(m, a, b, b + 1, a + 1);
        }
    return m;
}

Mesh make_sphere(const vec3& centre, float radius, const vec3& color, int rings, int segments) {
    Mesh m;
    for (int i = 0; i <= rings; ++i) {
        const float phi = kPi * i / rings;
        for (int j = 0; j <= segments; ++j) {
            const float theta = 2 * kPi * j / segments;
            const vec3 n{std::sin(phi) * std::cos(theta), std::cos(phi),
                         -std::sin(phi) * std::sin(theta)};
            append(m, {centre + n * radius, n, {float(j) / segments, float(i) / rings}, color});
        }
    }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const uint32_t a = i * (segments + 1) + j, b = a + segments + 1;
            add_quad_indices(m, a, b, b + 1, a + 1);
        }
    return m;
}

Mesh make_box(const vec3& centre, const vec3& half, const vec3& color) {
    Mesh m;
    const vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int f = 0; f < 6; ++f) {
        const vec3 n = axes[f / 2] * (f % 2 ? -1.0f : 1.0f);
        const vec3 u = axes[(f / 2 + 1) % 3] * (f % 2 ? -1.0f : 1.0f), v = cross(n, u);
        const uint32_t base = uint32_t(m.vertices.size());
        const vec2 uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int k = 0; k < 4; ++k) {
            const float su = (k == 1 || k == 2) ? 1.0f : -1.0f, sv = (k >= 2) ? 1.0f : -1.0f;
            append(m, {centre + (n + u * su + v * sv) * half, n, uvs[k], color});
        }
        add_quad_indices(m, base, base + 1, base + 2, base + 3);
    }
    return m;
}

Texture make_floor_texture() {
    const int size = 256;
    std::vector<Rgba8> texels(size * size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const bool dark = ((x / 32) + (y / 32)) % 2 != 0;
            // Thin grout lines between the tiles.
            const bool grout = x % 32 == 0 || y % 32 == 0;
            const uint8_t v = grout ? 60 : dark ? 95 : 225;
            texels[y * size + x] = {uint8_t(v), uint8_t(v * 0.95f), uint8_t(v * 0.85f), 255};
        }
    return std::move(
        Texture::create(TextureFormat::rgba8, size, size, texels.data(), true).value());
}

}  // namespace

Scene make_demo_scene() {
    Scene scene;
    scene.floor_texture = make_floor_texture();
    scene.meshes.push_back(make_floor(8, 4, &scene.floor_texture));
    scene.meshes.push_back(
        make_torus_knot({0, 1.35f, 0}, 1.0f, {0.85f, 0.55f, 0.3f}, 2, 3, 512, 24));
    scene.meshes.push_back(make_sphere({-2.6f, 0.8f, 1.2f}, 0.8f, {0.35f, 0.55f, 0.9f}, 48, 96));
    scene.meshes.push_back(make_box({2.5f, 0.6f, 1.4f}, {0.6f, 0.6f, 0.6f}, {0.6f, 0.85f, 0.45f}));
    scene.eye = {5.2f, 3.6f, 7.4f};
    scene.target = {0.0f, 0.9f, 0.0f};
    scene.bounds_min = vec3(1e30f);
    scene.bounds_max = vec3(-1e30f);
    for (const Mesh& m : scene.meshes)
        for (const MeshVertex& v : m.vertices) {
            scene.bounds_min = min(scene.bounds_min, v.position);
            scene.bounds_max = max(scene.bounds_max, v.position);
        }
    return scene;
}

}  // namespace tessera::demo
