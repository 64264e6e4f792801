// tessera-bench-scene: writes the benchmark scenes as binary glTF, each with an explicit camera
// so that tessera-render and tessera-gl-render draw exactly the same view:
//
//   small-triangles --triangles N   a finely tessellated wavy surface filling the view: most
//                                   triangles cover under 4 pixels (the vertex, setup and
//                                   binning stages dominate)
//   instanced --triangles N --instances M
//                                   the same view filled by M copies of one wavy tile of N / M
//                                   triangles (nodes sharing a mesh: instanced draws, see
//                                   render::flatten_scene; defaults 1000000, 1000)
//   fill --layers K [--blend]       K screen-filling quads, drawn back to front so that every
//                                   layer passes the depth test: overdraw K (the fragment stage
//                                   dominates); with --blend a BLEND material of alpha 0.5, so
//                                   that every layer is blended over the ones behind it
//   triangles --triangles N         a UV sphere of about N triangles whose screen coverage does
//                                   not depend on N (the triangle-count scaling curve)
//   textured --triangles N --texture-size T
//                                   that sphere, wrapped in a T x T RGBA texture of smooth
//                                   noise (a large textured model: decoding and mipmapping the
//                                   texture weigh in a whole run's time; defaults 500000, 4096)
//   lines --lines N                 the wireframe of a UV sphere in N one-pixel lines (default
//                                   10000, coloured by position), a point above each of its
//                                   vertices, before a lit backdrop of two triangles (the line
//                                   and point setup dominates)
//   alpha --lines N                 contract v2's alpha modes and lines together: rows of
//                                   cut-out (MASK) cards with a round leaf texture on a lit
//                                   floor, six translucent (BLEND) panes across the view, and
//                                   the wireframe sphere of `lines` above them (default 10000)
//
// After writing, it projects every triangle with the camera tessera-render will use
// (render::flatten_scene + render::choose_view_camera, the render contract's rules) and prints
// the distribution of screen areas and the overdraw factor for the --size given.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/draw_batches.h"
#include "scene/scene.h"
#include "scene/scene_io.h"

namespace {

using namespace tessera;

constexpr float kPi = 3.14159265358979f;
constexpr float kFov = 45.0f * kPi / 180.0f;

struct Args {
    std::string kind, out;
    long long triangles = 1'000'000;
    long long lines = 10'000;
    long long instances = 1'000;
    int layers = 64;
    bool blend = false;  // fill: the layers' material is BLEND with alpha 0.5
    int width = 1920, height = 1080;
    int texture_size = 4096;
    bool triangles_given = false;
};

[[noreturn]] void usage(const char* message) {
    std::fprintf(stderr,
                 "tessera-bench-scene: %s\n"
                 "usage: tessera-bench-scene small-triangles [--triangles N] OUT.glb\n"
                 "       tessera-bench-scene instanced [--triangles N] [--instances M] OUT.glb\n"
                 "       tessera-bench-scene fill [--layers K] [--blend] OUT.glb\n"
                 "       tessera-bench-scene triangles [--triangles N] OUT.glb\n"
                 "       tessera-bench-scene textured [--triangles N] [--texture-size T] OUT.glb\n"
                 "       tessera-bench-scene lines [--lines N] OUT.glb\n"
                 "       tessera-bench-scene alpha [--lines N] OUT.glb\n"
                 "options: --size WxH (the target the statistics are computed for, and whose\n"
                 "         aspect ratio the scene is laid out for; default 1920x1080)\n"
                 "defaults: --triangles 1000000, --layers 64, --lines 10000, --instances 1000\n",
                 message);
    std::exit(2);
}

Args parse(int argc, char** argv) {
    Args a;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto next = [&]() -> const char* {
            if (i + 1 >= argc) usage(("missing value after " + arg).c_str());
            return argv[++i];
        };
        if (arg == "--help" || arg == "-h") {
            usage("writes a benchmark scene");
        } else if (arg == "--triangles") {
            a.triangles = std::atoll(next());
            a.triangles_given = true;
        } else if (arg == "--lines") {
            a.lines = std::atoll(next());
        } else if (arg == "--instances") {
            a.instances = std::atoll(next());
        } else if (arg == "--texture-size") {
            a.texture_size = std::atoi(next());
        } else if (arg == "--layers") {
            a.layers = std::atoi(next());
        } else if (arg == "--blend") {
            a.blend = true;
        } else if (arg == "--size") {
            if (std::sscanf(next(), "%dx%d", &a.width, &a.height) != 2) usage("bad --size");
        } else if (!arg.empty() && arg[0] == '-') {
            usage(("unknown option " + arg).c_str());
        } else if (a.kind.empty()) {
            a.kind = arg;
        } else if (a.out.empty()) {
            a.out = arg;
        } else {
            usage("too many arguments");
        }
    }
    if (a.kind.empty() || a.out.empty()) usage("a scene kind and an output file are required");
    if (a.kind != "small-triangles" && a.kind != "instanced" && a.kind != "fill" &&
        a.kind != "triangles" && a.kind != "textured" && a.kind != "lines" && a.kind != "alpha")
        usage(("unknown scene kind " + a.kind).c_str());
    if (a.triangles < 2 || a.triangles > 50'000'000) usage("--triangles must be 2 to 50000000");
    if (a.layers < 1 || a.layers > 4096) usage("--layers must be 1 to 4096");
    if (a.lines < 4 || a.lines > 50'000'000) usage("--lines must be 4 to 50000000");
    if (a.instances < 1 || a.instances > 1'000'000 || a.triangles / a.instances < 2)
        usage("--instances must be 1 to 1000000, with at least 2 triangles each");
    if (a.texture_size < 1 || a.texture_size > 8192) usage("--texture-size must be 1 to 8192");
    if (a.width < 1 || a.height < 1) usage("bad --size");
    return a;
}

// A camera at (0, 0, distance) looking down -Z, +Y up.
scene::Camera camera_at(float distance, float znear, float zfar) {
    scene::Camera c;
    c.world = mat4::translate({0.0f, 0.0f, distance});
    c.yfov_radians = kFov;
    c.znear = znear;
    c.zfar = zfar;
    return c;
}

scene::Material material(const char* name, vec4 color) {
    scene::Material m;
    m.name = name;
    m.base_color_factor = color;
    return m;
}

// A height field's value and slopes at a point.
struct Height {
    float z, dzdx, dzdy;
};

// The (cols + 1) x (rows + 1) vertices of the height field `height` over [x0, x0 + w] x
// [y0, y0 + h], row by row, with its analytic normals.
template <class HeightField>
void add_height_field(int cols, int rows, float x0, float y0, float w, float h, scene::Primitive& p,
                      HeightField&& height) {
    p.positions.reserve(size_t(cols + 1) * size_t(rows + 1));
    p.normals.reserve(p.positions.capacity());
    for (int j = 0; j <= rows; ++j) {
        const float y = y0 + h * float(j) / float(rows);
        for (int i = 0; i <= cols; ++i) {
            const float x = x0 + w * float(i) / float(cols);
            const Height at = height(x, y);
            p.positions.push_back({x, y, at.z});
            p.normals.push_back(normalize(vec3(-at.dzdx, -at.dzdy, 1.0f)));
        }
    }
}

// The triangles of a grid of cols x rows quads over its (cols + 1) x (rows + 1) vertices, row by
// row, two counter-clockwise (seen from +Z) a quad: exactly `triangles` of them, the last quad
// maybe half.
void add_grid_triangles(int cols, int rows, long long triangles, std::vector<uint32_t>& indices) {
    indices.reserve(size_t(triangles) * 3);
    const uint32_t stride = uint32_t(cols + 1);
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < cols; ++i) {
            const uint32_t a = uint32_t(j) * stride + uint32_t(i), b = a + 1, c = a + stride,
                           d = c + 1;
            if (indices.size() / 3 < size_t(triangles)) indices.insert(indices.end(), {a, b, d});
            if (indices.size() / 3 < size_t(triangles)) indices.insert(indices.end(), {a, d, c});
        }
    }
}

// A cols x rows grid of quads (two triangles each) over [-hx, hx] x [-hy, hy] at z = the
// wave's height, counter-clockwise seen from +Z, with analytic normals.
scene::Scene wavy_surface(long long triangles, float aspect) {
    const float distance = 10.0f;
    const float hy = 0.97f * distance * std::tan(0.5f * kFov), hx = hy * aspect;
    const long long quads = (triangles + 1) / 2;
    const int cols = std::max(1, int(std::lround(std::sqrt(double(quads) * hx / hy))));
    const int rows = std::max(1, int((quads + cols - 1) / cols));
    const float amplitude = 0.12f, kx = 2.0f * kPi / 1.7f, ky = 2.0f * kPi / 2.3f;

    scene::Primitive p;
    add_height_field(cols, rows, -hx, -hy, 2.0f * hx, 2.0f * hy, p, [&](float x, float y) {
        return Height{amplitude * std::sin(kx * x) * std::cos(ky * y),
                      amplitude * kx * std::cos(kx * x) * std::cos(ky * y),
                      -amplitude * ky * std::sin(kx * x) * std::sin(ky * y)};
    });
    add_grid_triangles(cols, rows, triangles, p.indices);
    p.material = 0;
    scene::Scene s;
    s.materials.push_back(material("wavy surface", {0.75f, 0.62f, 0.45f, 1.0f}));
    s.meshes.push_back({"small triangles", {std::move(p)}});
    s.instances.push_back({0, mat4::identity(), "small triangles"});
    s.camera = camera_at(distance, distance - 2.0f, distance + 2.0f);
    return s;
}

// The view of wavy_surface tiled by `instances` nodes of one mesh: a tile of triangles /
// instances triangles whose wave repeats with the tile, so that neighbouring copies join.
scene::Scene instanced_tiles(long long triangles, long long instances, float aspect) {
    const float distance = 10.0f;
    const float hy = 0.97f * distance * std::tan(0.5f * kFov), hx = hy * aspect;
    const int tiles_x = std::max(1, int(std::lround(std::sqrt(double(instances) * hx / hy))));
    const int tiles_y = int((instances + tiles_x - 1) / tiles_x);
    const float tw = 2.0f * hx / float(tiles_x), th = 2.0f * hy / float(tiles_y);
    const long long per_tile = triangles / instances;
    const long long quads = (per_tile + 1) / 2;
    const int cols = std::max(1, int(std::lround(std::sqrt(double(quads) * tw / th))));
    const int rows = std::max(1, int((quads + cols - 1) / cols));
    const float amplitude = 0.12f * std::min(1.0f, tw), kx = 2.0f * kPi / tw, ky = 2.0f * kPi / th;

    scene::Primitive p;
    add_height_field(cols, rows, 0.0f, 0.0f, tw, th, p, [&](float x, float y) {
        return Height{amplitude * std::sin(kx * x) * std::sin(ky * y),
                      amplitude * kx * std::cos(kx * x) * std::sin(ky * y),
                      amplitude * ky * std::sin(kx * x) * std::cos(ky * y)};
    });
    add_grid_triangles(cols, rows, per_tile, p.indices);
    p.material = 0;
    scene::Scene s;
    s.materials.push_back(material("tiles", {0.45f, 0.62f, 0.75f, 1.0f}));
    s.meshes.push_back({"tile", {std::move(p)}});
    for (long long n = 0; n < instances; ++n) {
        const int tx = int(n % tiles_x), ty = int(n / tiles_x);
        const vec3 at{-hx + tw * float(tx), -hy + th * float(ty), 0.0f};
        s.instances.push_back({0, mat4::translate(at), "tile " + std::to_string(n)});
    }
    s.camera = camera_at(distance, distance - 2.0f, distance + 2.0f);
    return s;
}

// K quads at distances from the camera of 2 + 0.5 (K - 1) (drawn first) down to 2 (drawn
// last), each 10% larger than the view there: every layer covers every pixel and passes LESS.
scene::Scene fill_layers(int layers, bool blend, float aspect) {
    const float distance = 10.0f, step = 0.5f, closest = 2.0f;
    scene::Primitive p;
    for (int k = 0; k < layers; ++k) {
        const float d = closest + step * float(layers - 1 - k);  // from the camera
        const float hy = 1.1f * d * std::tan(0.5f * kFov), hx = hy * aspect;
        const float z = distance - d;
        const float hue = float(k) / float(layers);
        const vec4 color{0.5f + 0.5f * std::cos(2.0f * kPi * hue),
                         0.5f + 0.5f * std::cos(2.0f * kPi * (hue - 1.0f / 3.0f)),
                         0.5f + 0.5f * std::cos(2.0f * kPi * (hue - 2.0f / 3.0f)), 1.0f};
        const uint32_t b = uint32_t(p.positions.size());
        for (const vec2 c : {vec2{-hx, -hy}, vec2{hx, -hy}, vec2{hx, hy}, vec2{-hx, hy}}) {
            p.positions.push_back({c.x, c.y, z});
            p.normals.push_back({0.0f, 0.0f, 1.0f});
            p.colors.push_back(color);
        }
        p.indices.insert(p.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
    }
    p.material = 0;
    scene::Scene s;
    s.materials.push_back(material("layers", {1.0f, 1.0f, 1.0f, blend ? 0.5f : 1.0f}));
    if (blend) s.materials.back().alpha_mode = scene::AlphaMode::blend;
    s.meshes.push_back({"fill layers", {std::move(p)}});
    s.instances.push_back({0, mat4::identity(), "fill layers"});
    const float farthest = closest + step * float(layers - 1);
    s.camera = camera_at(distance, 1.0f, farthest + 1.0f);
    return s;
}

// A UV sphere of radius 1 with `rings` latitude bands and 2 * rings segments: 2 * segments *
// (rings - 1) triangles, about N. It fills about 60% of the view height whatever N is.
scene::Scene sphere(long long triangles) {
    const int rings = std::max(3, int(std::lround(0.5 + std::sqrt(double(triangles) / 4.0))));
    const int segments = 2 * rings;
    scene::Primitive p;
    p.positions.reserve(size_t(rings + 1) * size_t(segments + 1));
    p.normals.reserve(p.positions.capacity());
    for (int r = 0; r <= rings; ++r) {
        const float theta = kPi * float(r) / float(rings);  // 0 at the north pole
        for (int s = 0; s <= segments; ++s) {
            const float phi = 2.0f * kPi * float(s) / float(segments);
            const vec3 n{std::sin(theta) * std::sin(phi), std::cos(theta),
                         std::sin(theta) * std::cos(phi)};
            p.positions.push_back(n);
            p.normals.push_back(n);
        }
    }
    p.indices.reserve(size_t(2) * size_t(segments) * size_t(rings - 1) * 3);
    const uint32_t stride = uint32_t(segments + 1);
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const uint32_t a = uint32_t(r) * stride + uint32_t(s), b = a + 1, c = a + stride,
                           d = c + 1;
            // Counter-clockwise seen from outside: a (top left), c (bottom left), d, b.
            if (r != 0) p.indices.insert(p.indices.end(), {a, c, b});
            if (r != rings - 1) p.indices.insert(p.indices.end(), {b, c, d});
        }
    }
    p.material = 0;
    scene::Scene s;
    s.materials.push_back(material("sphere", {0.55f, 0.7f, 0.85f, 1.0f}));
    s.meshes.push_back({"sphere", {std::move(p)}});
    s.instances.push_back({0, mat4::identity(), "sphere"});
    const float distance = 1.0f / (0.6f * std::tan(0.5f * kFov));  // radius = 60% of half-height
    s.camera = camera_at(distance, distance - 1.5f, distance + 1.5f);
    return s;
}

// The edges of a UV sphere of radius 1 (rings latitude bands, 2 * rings segments: about 4 rings^2
// edges, so about `lines` of them) as a line list, a point above every vertex, and behind them a
// lit quad of two triangles; vertex colours run with the position.
scene::Scene wireframe_sphere(long long lines, float aspect) {
    const int rings = std::max(2, int(std::lround(std::sqrt(double(lines) / 4.0))));
    const int segments = 2 * rings;
    scene::Primitive wire, dots;
    wire.topology = scene::Topology::lines;
    dots.topology = scene::Topology::points;
    for (int r = 0; r <= rings; ++r) {
        const float theta = kPi * float(r) / float(rings);
        for (int k = 0; k < segments; ++k) {
            const float phi = 2.0f * kPi * float(k) / float(segments);
            const vec3 n{std::sin(theta) * std::sin(phi), std::cos(theta),
                         std::sin(theta) * std::cos(phi)};
            wire.positions.push_back(n);
            wire.colors.push_back({0.5f + 0.5f * n.x, 0.5f + 0.5f * n.y, 0.5f + 0.5f * n.z, 1.0f});
        }
    }
    const auto at = [&](int r, int k) { return uint32_t(r * segments + (k % segments)); };
    for (int r = 0; r <= rings; ++r)
        for (int k = 0; k < segments; ++k) {
            if (r > 0 && r < rings)
                wire.indices.insert(wire.indices.end(), {at(r, k), at(r, k + 1)});
            if (r < rings) wire.indices.insert(wire.indices.end(), {at(r, k), at(r + 1, k)});
        }
    // On a shell a little outside the wire, so that no point meets a line at equal depth.
    for (const vec3& v : wire.positions) dots.positions.push_back(v * 1.15f);
    for (vec4 c : wire.colors) dots.colors.push_back({1.0f - c.x, 1.0f - c.y, 1.0f - c.z, 1.0f});
    for (uint32_t i = 0; i < dots.positions.size(); ++i) dots.indices.push_back(i);
    wire.material = dots.material = 0;

    const float distance = 1.0f / (0.6f * std::tan(0.5f * kFov));
    const float back = -1.5f, d = distance - back;
    const float hy = 1.1f * d * std::tan(0.5f * kFov), hx = hy * aspect;
    scene::Primitive backdrop;
    backdrop.positions = {{-hx, -hy, back}, {hx, -hy, back}, {hx, hy, back}, {-hx, hy, back}};
    backdrop.normals.assign(4, vec3(0.0f, 0.0f, 1.0f));
    backdrop.indices = {0, 1, 2, 0, 2, 3};
    backdrop.material = 1;

    scene::Scene s;
    s.materials.push_back(material("wire", {1.0f, 1.0f, 1.0f, 1.0f}));
    s.materials.push_back(material("backdrop", {0.35f, 0.4f, 0.45f, 1.0f}));
    s.meshes.push_back({"wireframe sphere", {std::move(wire), std::move(dots)}});
    s.meshes.push_back({"backdrop", {std::move(backdrop)}});
    s.instances.push_back({0, mat4::identity(), "wireframe sphere"});
    s.instances.push_back({1, mat4::identity(), "backdrop"});
    s.camera = camera_at(distance, distance - 1.5f, d + 1.0f);
    return s;
}

// A quad of two triangles over [x0, x1] x [y0, y1] in the plane z = `z` (facing +Z), UVs 0..1
// with v = 0 on top.
scene::Primitive card(float x0, float x1, float y0, float y1, float z, int material) {
    scene::Primitive p;
    p.positions = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
    p.normals.assign(4, vec3(0.0f, 0.0f, 1.0f));
    p.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    p.indices = {0, 1, 2, 0, 2, 3};
    p.material = material;
    return p;
}

// Contract v2's alpha modes with lines: a floor (y = -1.2), 12 x 6 MASK cards standing on it
// with a round leaf texture (alpha 0 outside the leaf, cut at 0.5), six BLEND panes of
// different tints and alphas across the view, and the wireframe sphere of `lines` lines above.
scene::Scene alpha_scene(long long lines, float aspect) {
    scene::Scene s = wireframe_sphere(lines, aspect);
    // The wireframe sphere's backdrop stays as the far wall; the sphere floats higher.
    for (scene::Primitive& p : s.meshes[0].primitives)
        for (vec3& v : p.positions) v = v * 0.45f + vec3(0.0f, 0.55f, 0.0f);
    scene::SceneImage leaf;
    leaf.name = "leaf";
    constexpr int kLeaf = 64;
    leaf.pixels = ColorImage::create(kLeaf, kLeaf).value();
    for (int y = 0; y < kLeaf; ++y)
        for (int x = 0; x < kLeaf; ++x) {
            const float u = (float(x) + 0.5f) / kLeaf - 0.5f, v = (float(y) + 0.5f) / kLeaf - 0.5f;
            const float r = std::sqrt(u * u * 2.2f + v * v);  // an ellipse, narrower than tall
            const float vein = std::fabs(u) < 0.02f ? 0.7f : 1.0f;
            leaf.pixels.at(x, y) = {uint8_t(60 * vein), uint8_t((150 + 80 * (0.5f - r)) * vein),
                                    uint8_t(50 * vein), uint8_t(r < 0.48f ? 255 : 0)};
        }
    s.images.push_back(std::move(leaf));
    const int leaf_material = int(s.materials.size());
    scene::Material m = material("leaf", {1.0f, 1.0f, 1.0f, 1.0f});
    m.base_color_image = int(s.images.size()) - 1;
    m.alpha_mode = scene::AlphaMode::mask;
    m.double_sided = true;
    s.materials.push_back(m);
    const int floor_material = int(s.materials.size());
    s.materials.push_back(material("floor", {0.55f, 0.5f, 0.45f, 1.0f}));
    const int first_pane = int(s.materials.size());
    const vec4 tints[6] = {{0.9f, 0.2f, 0.2f, 0.35f}, {0.2f, 0.8f, 0.3f, 0.25f},
                           {0.2f, 0.4f, 0.9f, 0.45f}, {0.9f, 0.8f, 0.2f, 0.3f},
                           {0.7f, 0.3f, 0.8f, 0.4f},  {0.3f, 0.8f, 0.8f, 0.2f}};
    for (const vec4& tint : tints) {
        scene::Material pane = material("pane", tint);
        pane.alpha_mode = scene::AlphaMode::blend;
        pane.double_sided = true;
        s.materials.push_back(pane);
    }

    scene::Mesh cards{"leaf cards", {}};
    for (int row = 0; row < 6; ++row)
        for (int col = 0; col < 12; ++col) {
            const float x = -2.2f + 0.4f * float(col) + 0.2f * float(row % 2);
            const float z = 0.9f - 0.45f * float(row);
            cards.primitives.push_back(card(x - 0.22f, x + 0.22f, -1.2f, -0.45f, z, leaf_material));
        }
    scene::Primitive floor = card(-3.0f, 3.0f, -1.6f, 1.6f, 0.0f, floor_material);
    // Into the plane y = -1.2, still counter-clockwise seen from above.
    for (vec3& v : floor.positions) v = vec3(v.x, -1.2f, -v.y - 0.5f);
    floor.normals.assign(4, vec3(0.0f, 1.0f, 0.0f));
    cards.primitives.push_back(std::move(floor));
    scene::Mesh panes{"panes", {}};
    for (int i = 0; i < 6; ++i) {
        const float x = -1.9f + 0.65f * float(i);
        panes.primitives.push_back(card(x - 0.45f, x + 0.45f, -1.0f + 0.1f * float(i % 3), 0.9f,
                                        1.1f - 0.3f * float(i), first_pane + i));
    }
    s.meshes.push_back(std::move(cards));
    s.meshes.push_back(std::move(panes));
    s.instances.push_back({int(s.meshes.size()) - 2, mat4::identity(), "leaf cards and floor"});
    s.instances.push_back({int(s.meshes.size()) - 1, mat4::identity(), "panes"});
    return s;
}

// Smooth value noise in [0, 1): a lattice of hashed values every `cell` texels, blended with
// smoothstep weights, over `octaves` halving cells. Wraps at `size` (a multiple of `cell`).
float value_noise(int x, int y, int size, int cell, int octaves, uint32_t seed) {
    auto hash = [seed](uint32_t i, uint32_t j) {
        uint32_t h = i * 0x8da6b343u ^ j * 0xd8163841u ^ seed * 0xcb1ab31fu;
        h ^= h >> 13;
        h *= 0x5bd1e995u;
        h ^= h >> 15;
        return float(h & 0xffffff) / float(0x1000000);
    };
    float sum = 0.0f, weight = 0.5f, total = 0.0f;
    for (int o = 0; o < octaves && cell >= 1; ++o, cell /= 2, weight *= 0.5f) {
        const uint32_t cells = uint32_t(std::max(1, size / cell));
        const float fx = float(x) / float(cell), fy = float(y) / float(cell);
        const uint32_t i = uint32_t(fx), j = uint32_t(fy);
        float tx = fx - float(i), ty = fy - float(j);
        tx = tx * tx * (3.0f - 2.0f * tx);
        ty = ty * ty * (3.0f - 2.0f * ty);
        const uint32_t i1 = (i + 1) % cells, j1 = (j + 1) % cells;
        const float top = hash(i % cells, j % cells) * (1 - tx) + hash(i1, j % cells) * tx;
        const float bottom = hash(i % cells, j1) * (1 - tx) + hash(i1, j1) * tx;
        sum += weight * (top * (1 - ty) + bottom * ty);
        total += weight;
    }
    return sum / total;
}

// The sphere with uvs (u around, v from the north pole) and a texture of colourful noise, about
// as compressible as a photograph.
scene::Scene textured_sphere(long long triangles, int texture_size) {
    scene::Scene s = sphere(triangles);
    scene::Primitive& p = s.meshes[0].primitives[0];
    const int rings = std::max(3, int(std::lround(0.5 + std::sqrt(double(triangles) / 4.0))));
    const int segments = 2 * rings;
    p.uvs.reserve(p.positions.size());
    for (int r = 0; r <= rings; ++r)
        for (int k = 0; k <= segments; ++k)
            p.uvs.push_back({float(k) / float(segments), float(r) / float(rings)});
    scene::SceneImage image;
    image.name = "noise";
    image.pixels = ColorImage::create(texture_size, texture_size).value();
    const int cell = std::max(1, texture_size / 16);
    for (int y = 0; y < texture_size; ++y) {
        Rgba8* row = image.pixels.row(y);
        for (int x = 0; x < texture_size; ++x) {
            const float a = value_noise(x, y, texture_size, cell, 8, 1);
            const float b = value_noise(x, y, texture_size, cell, 6, 2);
            const float g =
                value_noise(x, y, texture_size, cell * 2 > texture_size ? cell : cell * 2, 7, 3);
            row[x] = {uint8_t(40 + 200 * a), uint8_t(30 + 210 * g), uint8_t(50 + 190 * b), 255};
        }
    }
    s.images.push_back(std::move(image));
    s.materials[0].base_color_factor = {1.0f, 1.0f, 1.0f, 1.0f};
    s.materials[0].base_color_image = 0;
    return s;
}

double percentile(std::vector<float>& v, double q) {
    if (v.empty()) return 0.0;
    const size_t k = std::min(v.size() - 1, size_t(q * double(v.size())));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    return v[k];
}

// Area of the polygon clipped to [0, w] x [0, h] (Sutherland-Hodgman), in pixels.
double clipped_area(std::vector<vec2> poly, float w, float h) {
    auto clip = [&](auto inside, auto cut) {
        std::vector<vec2> out;
        for (size_t i = 0; i < poly.size(); ++i) {
            const vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
            const bool ia = inside(a), ib = inside(b);
            if (ia) out.push_back(a);
            if (ia != ib) out.push_back(cut(a, b));
        }
        poly.swap(out);
    };
    auto cut_x = [](float x) {
        return [x](vec2 a, vec2 b) { return vec2{x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)}; };
    };
    auto cut_y = [](float y) {
        return [y](vec2 a, vec2 b) { return vec2{a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y), y}; };
    };
    clip([](vec2 p) { return p.x >= 0.0f; }, cut_x(0.0f));
    clip([w](vec2 p) { return p.x <= w; }, cut_x(w));
    clip([](vec2 p) { return p.y >= 0.0f; }, cut_y(0.0f));
    clip([h](vec2 p) { return p.y <= h; }, cut_y(h));
    double area = 0.0;
    for (size_t i = 0; i < poly.size(); ++i) {
        const vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
        area += double(a.x) * double(b.y) - double(b.x) * double(a.y);
    }
    return std::fabs(area) * 0.5;
}

// Projects every triangle with the camera the render contract gives this scene and prints the
// distribution of front-facing on-screen areas and the overdraw factor.
int print_statistics(const scene::Scene& s, int width, int height) {
    // Flattened without instancing: every triangle where it is drawn.
    const render::FlatScene flat = render::flatten_scene(s, false);
    Result<render::ViewCamera> cam = render::choose_view_camera(s, flat.bounds, {}, width, height);
    if (!cam.ok()) {
        std::fprintf(stderr, "tessera-bench-scene: %s\n", cam.status().message().c_str());
        return 1;
    }
    const mat4 vp = cam->projection * cam->view;
    const float w = float(width), h = float(height);
    std::vector<float> areas;
    areas.reserve(size_t(flat.triangle_count));
    uint64_t back = 0, offscreen = 0, near_cut = 0, under4 = 0, under1 = 0;
    double covered = 0.0;
    for (const render::DrawBatch& batch : flat.batches) {
        if (batch.topology != scene::Topology::triangles) continue;
        for (size_t t = 0; t + 2 < batch.indices.size(); t += 3) {
            vec2 win[3];
            bool behind = false;
            for (int k = 0; k < 3; ++k) {
                const vec3& p = batch.vertices[batch.indices[t + size_t(k)]].position;
                const vec4 c = vp * vec4(p, 1.0f);
                if (!(c.w > 0.0f)) behind = true;
                win[k] = {(c.x / c.w * 0.5f + 0.5f) * w, (0.5f - c.y / c.w * 0.5f) * h};
            }
            if (behind) {
                ++near_cut;
                continue;
            }
            // Row 0 on top: counter-clockwise in the picture has a negative cross product here.
            const double cross = double(win[1].x - win[0].x) * double(win[2].y - win[0].y) -
                                 double(win[2].x - win[0].x) * double(win[1].y - win[0].y);
            if (cross >= 0.0 && !batch.double_sided) {
                ++back;
                continue;
            }
            const double on_screen = clipped_area({win[0], win[1], win[2]}, w, h);
            if (on_screen <= 0.0) {
                ++offscreen;
                continue;
            }
            const float area = float(0.5 * std::fabs(cross));
            areas.push_back(area);
            under4 += area < 4.0f;
            under1 += area < 1.0f;
            covered += on_screen;
        }
    }
    const double total = double(flat.triangle_count), front = double(areas.size());
    if (flat.line_count > 0 || flat.point_count > 0)
        std::printf("%llu lines, %llu points in the scene\n", (unsigned long long)flat.line_count,
                    (unsigned long long)flat.point_count);
    std::printf("%llu triangles, %zu vertices in the scene; at %dx%d with the scene's camera:\n",
                (unsigned long long)flat.triangle_count,
                flat.batches.empty() ? size_t(0) : flat.batches[0].vertices.size(), width, height);
    std::printf(
        "  front-facing on screen %.0f (%.1f%%), back-facing %llu, off screen %llu, "
        "behind the eye %llu\n",
        front, total > 0 ? 100.0 * front / total : 0.0, (unsigned long long)back,
        (unsigned long long)offscreen, (unsigned long long)near_cut);
    const double mean = front > 0 ? covered / front : 0.0;
    const double p50 = percentile(areas, 0.5), p90 = percentile(areas, 0.9),
                 p99 = percentile(areas, 0.99);
    std::printf(
        "  area of the drawn triangles: under 4 px %.1f%%, under 1 px %.1f%%; median "
        "%.2f px, p90 %.2f px, p99 %.2f px; mean on screen %.2f px\n",
        front > 0 ? 100.0 * double(under4) / front : 0.0,
        front > 0 ? 100.0 * double(under1) / front : 0.0, p50, p90, p99, mean);
    std::printf("  share of all triangles under 4 px: %.1f%%\n",
                total > 0 ? 100.0 * double(under4) / total : 0.0);
    std::printf("  covered area / screen area (overdraw factor): %.2f\n",
                covered / (double(width) * double(height)));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const Args a = parse(argc, argv);
    const float aspect = float(a.width) / float(a.height);
    scene::Scene s;
    if (a.kind == "small-triangles")
        s = wavy_surface(a.triangles, aspect);
    else if (a.kind == "instanced")
        s = instanced_tiles(a.triangles, a.instances, aspect);
    else if (a.kind == "fill")
        s = fill_layers(a.layers, a.blend, aspect);
    else if (a.kind == "lines")
        s = wireframe_sphere(a.lines, aspect);
    else if (a.kind == "alpha")
        s = alpha_scene(a.lines, aspect);
    else if (a.kind == "textured")
        s = textured_sphere(a.triangles_given ? a.triangles : 500'000, a.texture_size);
    else
        s = sphere(a.triangles_given ? a.triangles : 1'000'000);
    if (Status st = scene::validate(s); !st.ok()) {
        std::fprintf(stderr, "tessera-bench-scene: generated scene is invalid: %s\n",
                     st.message().c_str());
        return 1;
    }
    if (Status st = scene::save_glb(s, a.out); !st.ok()) {
        std::fprintf(stderr, "tessera-bench-scene: %s\n", st.message().c_str());
        return 1;
    }
    std::printf("tessera-bench-scene: wrote %s (%s)\n", a.out.c_str(), a.kind.c_str());
    // Flattening copies the vertices once more: above a few million triangles only the
    // counts are printed, to keep the generator's memory near the scene's own size.
    uint64_t triangles = 0;
    for (const scene::Mesh& m : s.meshes)
        for (const scene::Primitive& p : m.primitives)
            if (p.topology == scene::Topology::triangles) triangles += p.indices.size() / 3;
    if (triangles > 4'000'000) {
        std::printf("%llu triangles; area statistics are computed up to 4M triangles only\n",
                    (unsigned long long)triangles);
        return 0;
    }
    return print_statistics(s, a.width, a.height);
}
