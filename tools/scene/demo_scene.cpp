#include "scene/demo_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "scene/demo_figure.h"
#include "scene/sdf_mesher.h"
#include "tessera/io/image_io.h"

namespace tessera::scene {
namespace {

constexpr float kPi = 3.14159265358979f;

// --- deterministic noise ------------------------------------------------------------------

uint32_t hash(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}
float fade(float t) { return t * t * (3.0f - 2.0f * t); }

// Value noise on a period x period lattice that wraps, so that it tiles: fractal sums of
// `octaves` octaves, each twice the frequency of the one before, in about [0, 1].
class TilingNoise {
  public:
    TilingNoise(int period, int octaves, uint32_t seed) {
        for (int o = 0; o < octaves; ++o) {
            const int n = period << o;
            std::vector<float> lattice(size_t(n) * size_t(n));
            for (size_t i = 0; i < lattice.size(); ++i)
                lattice[i] =
                    float(hash(uint32_t(i) * 0x9E3779B1U ^ hash(seed + uint32_t(o))) >> 8) *
                    (1.0f / 16777216.0f);
            octaves_.push_back({n, std::move(lattice)});
        }
    }
    // u, v in [0, 1): one period.
    float operator()(float u, float v) const {
        float sum = 0.0f, amplitude = 0.5f, norm = 0.0f;
        for (const Octave& o : octaves_) {
            const float x = u * float(o.n), y = v * float(o.n);
            const int ix = int(x), iy = int(y);
            const float tx = fade(x - float(ix)), ty = fade(y - float(iy));
            const int x0 = ix % o.n, x1 = (ix + 1) % o.n, y0 = iy % o.n, y1 = (iy + 1) % o.n;
            const float* l = o.lattice.data();
            const float a = l[y0 * o.n + x0] + (l[y0 * o.n + x1] - l[y0 * o.n + x0]) * tx;
            const float b = l[y1 * o.n + x0] + (l[y1 * o.n + x1] - l[y1 * o.n + x0]) * tx;
            sum += amplitude * (a + (b - a) * ty);
            norm += amplitude;
            amplitude *= 0.5f;
        }
        return sum / norm;
    }

  private:
    struct Octave {
        int n;
        std::vector<float> lattice;
    };
    std::vector<Octave> octaves_;
};

// Smooth 3D value noise in [0, 1] for the statue's stone.
float value_noise(const vec3& p, uint32_t seed) {
    const float fx = std::floor(p.x), fy = std::floor(p.y), fz = std::floor(p.z);
    const int ix = int(fx), iy = int(fy), iz = int(fz);
    const float tx = fade(p.x - fx), ty = fade(p.y - fy), tz = fade(p.z - fz);
    auto at = [&](int dx, int dy, int dz) {
        const uint32_t h =
            hash(uint32_t(ix + dx) * 0x9E3779B1U ^
                 hash(uint32_t(iy + dy) * 0x85EBCA77U ^ hash(uint32_t(iz + dz) ^ seed)));
        return float(h >> 8) * (1.0f / 16777216.0f);
    };
    auto mix = [](float a, float b, float t) { return a + (b - a) * t; };
    const float y0 = mix(mix(at(0, 0, 0), at(1, 0, 0), tx), mix(at(0, 1, 0), at(1, 1, 0), tx), ty);
    const float y1 = mix(mix(at(0, 0, 1), at(1, 0, 1), tx), mix(at(0, 1, 1), at(1, 1, 1), tx), ty);
    return mix(y0, y1, tz);
}

// --- layout -------------------------------------------------------------------------------

constexpr float kPedestalTop = kDemoPedestalTop;
constexpr float kStatueYaw = kDemoStatueYaw;
constexpr float kFloorHalf = 4.0f;
constexpr float kTileSize = 1.0f / 3.0f;  // one marble tile; the texture holds 2 x 2 tiles
constexpr int kTextureSize = 512;
// The figure's polygonization grid: sized for about 33,000 triangles.
constexpr float kCell = 0.0153f;

vec3 yaw(const vec3& v, float radians) {
    const float c = std::cos(radians), s = std::sin(radians);
    return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}

// --- the statue ---------------------------------------------------------------------------

// Ambient occlusion of a point on the figure from the field itself (the figure and the
// pedestal's top), in [0, 1]: 1 where nothing is near along the normal.
float occlusion(const vec3& p, const vec3& n) {
    float occ = 0.0f, weight = 1.0f;
    for (int i = 1; i <= 4; ++i) {
        const float h = 0.012f + 0.035f * float(i);
        const vec3 q = p + n * h;
        const float d = std::min(demo_figure_distance(q), q.y);
        occ += weight * std::max(h - d, 0.0f);
        weight *= 0.75f;
    }
    return std::clamp(1.0f - 3.2f * occ, 0.35f, 1.0f);
}

// Marble's faint grey veins and mottling, as a brightness factor near 1.
float stone_variation(const vec3& p) {
    const float warp = 0.6f * value_noise(p * 6.0f, 7U) + 0.4f * value_noise(p * 12.0f, 8U);
    const float vein =
        std::fabs(std::sin((p.x * 0.8f + p.y * 1.7f + p.z * 0.6f) * 9.0f + warp * 7.0f));
    const float x1 = 1.0f - vein, x2 = x1 * x1, x8 = x2 * x2 * x2 * x2;
    const float line = x8 * x2;  // x^10
    return 0.97f + 0.05f * (value_noise(p * 23.0f, 11U) - 0.5f) - 0.11f * line;
}

Primitive make_statue(int material) {
    const SdfMesh m = polygonize_sdf(demo_figure_distance, {kDemoFigureLo, kDemoFigureHi, kCell});
    Primitive prim;
    prim.material = material;
    prim.indices = m.indices;
    prim.positions.reserve(m.positions.size());
    prim.normals.reserve(m.positions.size());
    prim.colors.reserve(m.positions.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const vec3 p = m.positions[i], n = m.normals[i];
        const float shade = occlusion(p, n) * stone_variation(p);
        prim.colors.push_back({shade, shade, shade * 0.99f, 1.0f});
        prim.positions.push_back(yaw(p, kStatueYaw) + vec3(0.0f, kPedestalTop, 0.0f));
        prim.normals.push_back(yaw(n, kStatueYaw));
    }
    return prim;
}

// An axis-aligned box (in the statue's turned frame), four vertices per face for flat normals.
void add_box(Primitive& prim, const vec3& lo, const vec3& hi, float shade) {
    const vec3 centre = (lo + hi) * 0.5f, half = (hi - lo) * 0.5f;
    const vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int f = 0; f < 6; ++f) {
        const vec3 n = axes[f / 2] * (f % 2 ? -1.0f : 1.0f);
        const vec3 u = axes[(f / 2 + 1) % 3] * (f % 2 ? -1.0f : 1.0f), v = cross(n, u);
        const uint32_t base = uint32_t(prim.positions.size());
        for (int k = 0; k < 4; ++k) {
            const float su = (k == 1 || k == 2) ? 1.0f : -1.0f, sv = k >= 2 ? 1.0f : -1.0f;
            const vec3 p = centre + (n + u * su + v * sv) * half;
            prim.positions.push_back(yaw(p, kStatueYaw));
            prim.normals.push_back(yaw(n, kStatueYaw));
            // The lower faces a shade darker, as if dusty.
            const float s = shade * (0.94f + 0.06f * std::clamp(p.y / kPedestalTop, 0.0f, 1.0f));
            prim.colors.push_back({s, s, s, 1.0f});
        }
        prim.indices.insert(prim.indices.end(),
                            {base, base + 1, base + 2, base, base + 2, base + 3});
    }
}

// A pedestal of receding blocks: a footing, a step and the die the statue stands on (nothing
// overhangs, so the light leaves no jagged shadow edges on its sides).
Primitive make_pedestal(int material) {
    Primitive prim;
    prim.material = material;
    add_box(prim, {-0.44f, 0.0f, -0.38f}, {0.44f, 0.05f, 0.38f}, 0.9f);
    add_box(prim, {-0.4f, 0.05f, -0.34f}, {0.4f, 0.09f, 0.34f}, 0.95f);
    add_box(prim, {-0.36f, 0.09f, -0.3f}, {0.36f, kPedestalTop, 0.3f}, 1.0f);
    return prim;
}

// --- the floor ----------------------------------------------------------------------------

// 2 x 2 marble tiles, light and dark in a checker, with grout lines; it tiles seamlessly.
ColorImage make_floor_image() {
    ColorImage image = std::move(ColorImage::create(kTextureSize, kTextureSize).value());
    const TilingNoise light_warp(4, 4, 5U), dark_warp(4, 4, 21U), mottle_noise(16, 3, 33U);
    const int tile = kTextureSize / 2;
    for (int y = 0; y < kTextureSize; ++y)
        for (int x = 0; x < kTextureSize; ++x) {
            const float u = (float(x) + 0.5f) / float(kTextureSize),
                        v = (float(y) + 0.5f) / float(kTextureSize);
            const bool dark = ((x / tile) + (y / tile)) % 2 != 0;
            // Veins: a warped sine across the texture, periodic in both directions.
            const float warp = dark ? dark_warp(u, v) : light_warp(u, v);
            const float s =
                std::sin((u + v * (dark ? -1.0f : 1.0f)) * 2.0f * kPi * 2.0f + warp * 9.0f);
            const float x1 = 1.0f - std::fabs(s), x2 = x1 * x1, x4 = x2 * x2, x8 = x4 * x4;
            const float vein = dark ? x8 * x4 * x2 : x8 * x1;  // x^14 or x^9: thin veins
            const float mottle = mottle_noise(u, v) - 0.5f;
            vec3 c = dark ? vec3(0.4f, 0.43f, 0.46f) + vec3(0.34f, 0.33f, 0.3f) * vein
                          : vec3(0.9f, 0.87f, 0.8f) - vec3(0.3f, 0.3f, 0.28f) * vein;
            c = c * (1.0f + 0.16f * mottle);
            // Grout between the tiles, and a slight darkening toward each tile's edge.
            const int tx = x % tile, ty = y % tile;
            const int edge = std::min(std::min(tx, tile - 1 - tx), std::min(ty, tile - 1 - ty));
            if (edge < 3)
                c = vec3(0.1f, 0.095f, 0.09f);
            else if (edge < 10)
                c = c * (0.88f + 0.012f * float(edge));
            image.at(x, y) = to_rgba8(vec4(c, 1.0f));
        }
    return image;
}

// A grid of quads at y = 0 whose texture repeats once per 2 x 2 tiles.
Primitive make_floor(int material) {
    Primitive prim;
    prim.material = material;
    const int n = 8;
    const float repeat = 2.0f * kTileSize;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float x = -kFloorHalf + 2.0f * kFloorHalf * float(i) / float(n);
            const float z = -kFloorHalf + 2.0f * kFloorHalf * float(j) / float(n);
            prim.positions.push_back({x, 0.0f, z});
            prim.normals.push_back({0.0f, 1.0f, 0.0f});
            prim.uvs.push_back({(x + kFloorHalf) / repeat, (z + kFloorHalf) / repeat});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1),
                           d = c + 1;
            // Counter-clockwise seen from above (+y): a (x0,z0), c (x0,z1), d (x1,z1), b.
            prim.indices.insert(prim.indices.end(), {a, c, d, a, d, b});
        }
    return prim;
}

}  // namespace

Scene make_demo_scene() {
    Scene scene;

    SceneImage tiles;
    tiles.name = "marble_tiles";
    tiles.pixels = make_floor_image();
    if (auto png = io::encode_png(tiles.pixels); png.ok()) tiles.encoded = std::move(png.value());
    tiles.mime_type = "image/png";
    scene.images.push_back(std::move(tiles));

    Material marble;
    marble.name = "statue_marble";
    marble.base_color_factor = {0.93f, 0.9f, 0.84f, 1.0f};
    Material pedestal;
    pedestal.name = "pedestal_stone";
    pedestal.base_color_factor = {0.74f, 0.72f, 0.68f, 1.0f};
    Material floor;
    floor.name = "floor_tiles";
    floor.base_color_image = 0;
    scene.materials = {marble, pedestal, floor};

    scene.meshes.push_back({"statue", {make_statue(0)}});
    scene.meshes.push_back({"pedestal", {make_pedestal(1)}});
    scene.meshes.push_back({"floor", {make_floor(2)}});
    for (int i = 0; i < 3; ++i)
        scene.instances.push_back({i, mat4::identity(), scene.meshes[size_t(i)].name});

    // A little above and in front of the statue, looking down at its middle: the lit front,
    // the shadow falling back and to the left, and the tiles running off to the far edge.
    Camera camera;
    const vec3 target{0.0f, 0.98f, 0.0f};
    const vec3 eye = target + yaw(vec3(0.0f, 0.3f, 1.0f), 0.3f) * 3.5f;
    camera.world = inverse(mat4::look_at(eye, target, {0.0f, 1.0f, 0.0f}));
    camera.yfov_radians = 45.0f * kPi / 180.0f;
    camera.znear = 0.1f;
    scene.camera = camera;
    return scene;
}

}  // namespace tessera::scene
