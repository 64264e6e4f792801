// The built-in demo scene: a valid scene whose statue is a closed, outward-wound mesh of about
// 33,000 triangles on a tiled floor, framed by the scene's own camera, the same on every call;
// and the signed-distance mesher it is built with.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <utility>

#include "scene/demo_figure.h"
#include "scene/demo_scene.h"
#include "scene/sdf_mesher.h"

namespace {

using namespace tessera;
using namespace tessera::scene;

const Scene& demo() {
    static const Scene scene = make_demo_scene();
    return scene;
}

const Mesh* find_mesh(const Scene& s, const std::string& name) {
    for (const Mesh& m : s.meshes)
        if (m.name == name) return &m;
    return nullptr;
}

// Every undirected edge is used by exactly two triangles, once in each direction (so the
// surface is closed and consistently wound). Returns the number of bad edges.
size_t open_or_inconsistent_edges(const std::vector<uint32_t>& indices) {
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t t = 0; t + 2 < indices.size(); t += 3)
        for (int e = 0; e < 3; ++e) ++directed[{indices[t + e], indices[t + (e + 1) % 3]}];
    size_t bad = 0;
    for (const auto& [edge, count] : directed) {
        const auto reverse = directed.find({edge.second, edge.first});
        if (count != 1 || reverse == directed.end() || reverse->second != 1) ++bad;
    }
    return bad;
}

// The volume enclosed by a closed mesh: positive when its triangles wind counter-clockwise
// seen from outside.
double signed_volume(const std::vector<vec3>& p, const std::vector<uint32_t>& indices) {
    double v = 0.0;
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        const vec3 a = p[indices[t]], b = p[indices[t + 1]], c = p[indices[t + 2]];
        v += double(dot(a, cross(b, c))) / 6.0;
    }
    return v;
}

// The share of triangles whose geometric normal cross(b - a, c - a) points the same way as
// their stored vertex normals.
double agreeing_share(const std::vector<vec3>& p, const std::vector<vec3>& n,
                      const std::vector<uint32_t>& indices) {
    size_t agree = 0, count = 0;
    for (size_t t = 0; t + 2 < indices.size(); t += 3, ++count) {
        const uint32_t i = indices[t], j = indices[t + 1], k = indices[t + 2];
        const vec3 g = cross(p[j] - p[i], p[k] - p[i]);
        if (dot(g, n[i] + n[j] + n[k]) > 0.0f) ++agree;
    }
    return count ? double(agree) / double(count) : 0.0;
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

TEST(DemoScene, Validates) {
    const Status s = validate(demo());
    EXPECT_TRUE(s.ok()) << s.message();
    EXPECT_TRUE(demo().warnings.empty());
}

TEST(DemoScene, HasAStatueAPedestalAndAFloor) {
    const Scene& s = demo();
    ASSERT_NE(find_mesh(s, "statue"), nullptr);
    ASSERT_NE(find_mesh(s, "pedestal"), nullptr);
    ASSERT_NE(find_mesh(s, "floor"), nullptr);
    // Every mesh is drawn once, where it was built.
    ASSERT_EQ(s.instances.size(), s.meshes.size());
    for (const Instance& inst : s.instances)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) EXPECT_EQ(inst.world.col[c][r], c == r ? 1.0f : 0.0f);
}

TEST(DemoScene, StatueHasAbout33000Triangles) {
    const Mesh* statue = find_mesh(demo(), "statue");
    ASSERT_NE(statue, nullptr);
    size_t triangles = 0;
    for (const Primitive& p : statue->primitives) triangles += p.indices.size() / 3;
    std::printf("statue: %zu triangles\n", triangles);
    EXPECT_GE(triangles, 30000u);
    EXPECT_LE(triangles, 36000u);
}

TEST(DemoScene, StatueIsClosedAndWoundOutward) {
    const Mesh* statue = find_mesh(demo(), "statue");
    ASSERT_NE(statue, nullptr);
    ASSERT_EQ(statue->primitives.size(), 1u);
    const Primitive& p = statue->primitives[0];
    EXPECT_EQ(open_or_inconsistent_edges(p.indices), 0u);
    // A figure of about 2 units: its volume is a small fraction of a cubic unit, and positive.
    const double volume = signed_volume(p.positions, p.indices);
    EXPECT_GT(volume, 0.02);
    EXPECT_LT(volume, 0.5);
    const double share = agreeing_share(p.positions, p.normals, p.indices);
    std::printf("statue: %.4f%% of triangles agree with their normals\n", share * 100.0);
    EXPECT_GT(share, 0.995);
}

TEST(DemoScene, StatueNormalsFollowTheFigureField) {
    // The statue is the figure's field polygonized, turned and raised onto the pedestal: back
    // in the figure's frame its vertices lie on the surface, and a step along the stored
    // normal leaves the figure while a step against it enters.
    const Primitive& p = find_mesh(demo(), "statue")->primitives[0];
    const float c = std::cos(kDemoStatueYaw), s = std::sin(kDemoStatueYaw);
    auto unturn = [&](const vec3& v) { return vec3(c * v.x - s * v.z, v.y, s * v.x + c * v.z); };
    size_t agree = 0, count = 0;
    float worst_distance = 0.0f;
    for (size_t i = 0; i < p.positions.size(); i += 5, ++count) {
        const vec3 local = unturn(p.positions[i] - vec3(0, kDemoPedestalTop, 0));
        const vec3 n = unturn(p.normals[i]);
        worst_distance = std::max(worst_distance, std::fabs(demo_figure_distance(local)));
        if (demo_figure_distance(local + n * 0.01f) > 0.0f &&
            demo_figure_distance(local - n * 0.01f) < 0.0f)
            ++agree;
    }
    EXPECT_LT(worst_distance, 0.004f) << "vertices are not on the figure's surface";
    EXPECT_GT(double(agree) / double(count), 0.97);
}

TEST(DemoScene, NormalsAreUnitLength) {
    for (const Mesh& m : demo().meshes)
        for (const Primitive& p : m.primitives) {
            ASSERT_EQ(p.normals.size(), p.positions.size()) << m.name;
            for (const vec3& n : p.normals) ASSERT_NEAR(length(n), 1.0f, 1e-4f) << m.name;
        }
}

TEST(DemoScene, StatueStandsOnTheFloorAboutTwoUnitsTall) {
    vec3 lo(1e30f), hi(-1e30f);
    for (const char* name : {"statue", "pedestal"})
        for (const Primitive& p : find_mesh(demo(), name)->primitives)
            for (const vec3& v : p.positions) lo = min(lo, v), hi = max(hi, v);
    EXPECT_NEAR(lo.y, 0.0f, 1e-6f);
    EXPECT_GT(hi.y, 1.8f);
    EXPECT_LT(hi.y, 2.3f);
    // The floor is at y = 0, faces up, and holds the statue with room to spare.
    const Primitive& floor = find_mesh(demo(), "floor")->primitives[0];
    vec3 flo(1e30f), fhi(-1e30f);
    for (const vec3& v : floor.positions) flo = min(flo, v), fhi = max(fhi, v);
    EXPECT_EQ(flo.y, 0.0f);
    EXPECT_EQ(fhi.y, 0.0f);
    EXPECT_LT(flo.x, lo.x - 2.0f);
    EXPECT_GT(fhi.x, hi.x + 2.0f);
    EXPECT_LT(flo.z, lo.z - 2.0f);
    EXPECT_GT(fhi.z, hi.z + 2.0f);
    for (size_t t = 0; t < floor.indices.size(); t += 3) {
        const vec3 a = floor.positions[floor.indices[t]], b = floor.positions[floor.indices[t + 1]],
                   c = floor.positions[floor.indices[t + 2]];
        EXPECT_GT(cross(b - a, c - a).y, 0.0f) << "floor triangle " << t / 3 << " faces down";
    }
}

TEST(DemoScene, FloorTextureTilesManyTimes) {
    const Scene& s = demo();
    const Primitive& floor = find_mesh(s, "floor")->primitives[0];
    ASSERT_EQ(floor.uvs.size(), floor.positions.size());
    vec2 lo(1e30f), hi(-1e30f);
    for (const vec2& uv : floor.uvs) lo = min(lo, uv), hi = max(hi, uv);
    EXPECT_GE(hi.x - lo.x, 8.0f);
    EXPECT_GE(hi.y - lo.y, 8.0f);
    ASSERT_GE(floor.material, 0);
    const Material& m = s.materials[size_t(floor.material)];
    EXPECT_EQ(m.wrap_u, Wrap::repeat);
    EXPECT_EQ(m.wrap_v, Wrap::repeat);
    ASSERT_GE(m.base_color_image, 0);
    const SceneImage& image = s.images[size_t(m.base_color_image)];
    EXPECT_EQ(image.pixels.width(), 512);
    EXPECT_EQ(image.pixels.height(), 512);
    EXPECT_EQ(image.mime_type, "image/png");
    ASSERT_GE(image.encoded.size(), 8u);
    const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    EXPECT_EQ(std::memcmp(image.encoded.data(), signature, 8), 0);
    // The texture is not flat: light and dark tiles.
    int lightest = 0, darkest = 255;
    for (const Rgba8& px : image.pixels.pixels()) {
        lightest = std::max(lightest, int(px.r));
        darkest = std::min(darkest, int(px.r));
    }
    EXPECT_GT(lightest - darkest, 120);
}

TEST(DemoScene, StatueIsMarble) {
    const Scene& s = demo();
    const Primitive& p = find_mesh(s, "statue")->primitives[0];
    ASSERT_GE(p.material, 0);
    const vec4 f = s.materials[size_t(p.material)].base_color_factor;
    // A light, warm stone: bright, red >= green >= blue.
    EXPECT_GT(f.z, 0.7f);
    EXPECT_GE(f.x, f.y);
    EXPECT_GE(f.y, f.z);
    EXPECT_LE(f.x, 1.0f);
    EXPECT_EQ(s.materials[size_t(p.material)].base_color_image, -1);
    ASSERT_EQ(p.colors.size(), p.positions.size());
    for (const vec4& c : p.colors) {
        ASSERT_GE(c.x, 0.0f);
        ASSERT_LE(c.x, 1.05f);
        ASSERT_EQ(c.w, 1.0f);
    }
}

TEST(DemoScene, CameraFramesTheStatue) {
    const Scene& s = demo();
    ASSERT_TRUE(s.camera.has_value());
    const Camera& cam = *s.camera;
    EXPECT_NEAR(cam.yfov_radians, 45.0f * 3.14159265f / 180.0f, 1e-6f);
    // A rigid placement: orthonormal axes, no scale.
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(length(cam.world.col[a].xyz()), 1.0f, 1e-5f);
        for (int b = a + 1; b < 3; ++b)
            EXPECT_NEAR(dot(cam.world.col[a].xyz(), cam.world.col[b].xyz()), 0.0f, 1e-5f);
    }
    EXPECT_NEAR(determinant(cam.world), 1.0f, 1e-5f);
    // The camera's up is the world's up side, tilted down toward the statue.
    EXPECT_GT(cam.world.col[1].y, 0.8f);

    vec3 lo(1e30f), hi(-1e30f);
    for (const char* name : {"statue", "pedestal"})
        for (const Primitive& p : find_mesh(s, name)->primitives)
            for (const vec3& v : p.positions) lo = min(lo, v), hi = max(hi, v);
    const mat4 vp =
        mat4::perspective(cam.yfov_radians, 16.0f / 9.0f, cam.znear, cam.zfar.value_or(100.0f)) *
        inverse(cam.world);
    auto ndc = [&](const vec3& p) {
        const vec4 c = vp * vec4(p, 1.0f);
        EXPECT_GT(c.w, cam.znear);
        return vec3(c.x / c.w, c.y / c.w, c.z / c.w);
    };
    const vec3 centre = ndc((lo + hi) * 0.5f);
    EXPECT_LT(std::fabs(centre.x), 0.3f);
    EXPECT_LT(std::fabs(centre.y), 0.5f);
    EXPECT_LT(std::fabs(centre.z), 1.0f);
    // All of it in the picture, filling a good part of its height.
    float top = -1e30f, bottom = 1e30f;
    for (int c = 0; c < 8; ++c) {
        const vec3 corner(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
        const vec3 q = ndc(corner);
        EXPECT_LT(std::fabs(q.x), 1.0f);
        EXPECT_LT(std::fabs(q.y), 1.0f);
        top = std::max(top, q.y);
        bottom = std::min(bottom, q.y);
    }
    EXPECT_GT((top - bottom) / 2.0f, 0.4f);
    EXPECT_LT((top - bottom) / 2.0f, 0.8f);
}

TEST(DemoScene, IsTheSameOnEveryCall) {
    const auto start = std::chrono::steady_clock::now();
    const Scene again = make_demo_scene();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::printf("make_demo_scene: %.1f ms\n", ms);
    const Scene& first = demo();
    ASSERT_EQ(again.meshes.size(), first.meshes.size());
    for (size_t i = 0; i < first.meshes.size(); ++i) {
        ASSERT_EQ(again.meshes[i].primitives.size(), first.meshes[i].primitives.size());
        for (size_t j = 0; j < first.meshes[i].primitives.size(); ++j) {
            const Primitive& a = first.meshes[i].primitives[j];
            const Primitive& b = again.meshes[i].primitives[j];
            EXPECT_TRUE(same_bytes(a.positions, b.positions));
            EXPECT_TRUE(same_bytes(a.normals, b.normals));
            EXPECT_TRUE(same_bytes(a.uvs, b.uvs));
            EXPECT_TRUE(same_bytes(a.colors, b.colors));
            EXPECT_EQ(a.indices, b.indices);
            EXPECT_EQ(a.material, b.material);
        }
    }
    ASSERT_EQ(again.images.size(), first.images.size());
    for (size_t i = 0; i < first.images.size(); ++i) {
        const auto pa = first.images[i].pixels.pixels(), pb = again.images[i].pixels.pixels();
        ASSERT_EQ(pa.size(), pb.size());
        EXPECT_TRUE(std::equal(pa.begin(), pa.end(), pb.begin()));
        EXPECT_EQ(first.images[i].encoded, again.images[i].encoded);
    }
    ASSERT_TRUE(again.camera && first.camera);
    EXPECT_EQ(std::memcmp(&again.camera->world, &first.camera->world, sizeof(mat4)), 0);
}

// --- the mesher on fields with known answers ------------------------------------------------

TEST(DemoSdfMesher, SphereIsClosedOutwardAndOnTheSurface) {
    const float r = 0.7123f;  // off the grid points, so that no sample is exactly zero
    const SdfMesh m = polygonize_sdf([&](const vec3& p) { return length(p) - r; },
                                     {vec3(-1.0f), vec3(1.0f), 0.05f});
    ASSERT_GT(m.indices.size(), 300u);
    EXPECT_EQ(open_or_inconsistent_edges(m.indices), 0u);
    const double volume = signed_volume(m.positions, m.indices);
    EXPECT_NEAR(volume, 4.0 / 3.0 * 3.14159265 * r * r * r, 0.02);
    EXPECT_GT(agreeing_share(m.positions, m.normals, m.indices), 0.999);
    for (size_t i = 0; i < m.positions.size(); ++i) {
        EXPECT_NEAR(length(m.positions[i]), r, 1e-3f);
        EXPECT_GT(dot(m.normals[i], normalize(m.positions[i])), 0.999f);
    }
    // Welded: a closed genus-0 surface has V - E + F = 2.
    const size_t f = m.indices.size() / 3, e = f * 3 / 2;
    EXPECT_EQ(int64_t(m.positions.size()) - int64_t(e) + int64_t(f), 2);
}

TEST(DemoSdfMesher, TorusHasEulerCharacteristicZero) {
    const SdfMesh m = polygonize_sdf(
        [](const vec3& p) {
            const float q = std::sqrt(p.x * p.x + p.z * p.z) - 0.6f;
            return std::sqrt(q * q + p.y * p.y) - 0.25f;
        },
        {vec3(-1.0f), vec3(1.0f), 0.04f});
    EXPECT_EQ(open_or_inconsistent_edges(m.indices), 0u);
    EXPECT_GT(signed_volume(m.positions, m.indices), 0.0);
    const size_t f = m.indices.size() / 3, e = f * 3 / 2;
    EXPECT_EQ(int64_t(m.positions.size()) - int64_t(e) + int64_t(f), 0);
}

TEST(DemoSdfMesher, SaddlesAndAmbiguousFacesStayClosed) {
    // A gyroid cut by a ball, sampled coarsely: many cubes with ambiguous faces.
    const SdfMesh m = polygonize_sdf(
        [](const vec3& p) {
            const vec3 q = p * 9.0f;
            const float gyroid = (std::sin(q.x) * std::cos(q.y) + std::sin(q.y) * std::cos(q.z) +
                                  std::sin(q.z) * std::cos(q.x)) /
                                 9.0f;
            return std::max(gyroid, length(p) - 0.8f);
        },
        {vec3(-1.0f), vec3(1.0f), 0.045f, 3.0f});
    ASSERT_GT(m.indices.size(), 3000u);
    EXPECT_EQ(open_or_inconsistent_edges(m.indices), 0u);
    // Vertices on grid edges have two coordinates on grid lines; the centre vertices of
    // ambiguous cubes' polygons have none: there are some.
    int centres = 0;
    for (const vec3& v : m.positions) {
        int on_grid = 0;
        for (int a = 0; a < 3; ++a) {
            const float g = (v[a] + 1.0f) / 0.045f;
            on_grid += std::fabs(g - std::round(g)) < 1e-3f;
        }
        centres += on_grid < 2;
    }
    EXPECT_GT(centres, 10);
    EXPECT_GT(signed_volume(m.positions, m.indices), 0.0);
    EXPECT_GT(agreeing_share(m.positions, m.normals, m.indices), 0.97);
}

TEST(DemoSdfMesher, FigureBoundsSkippingChangesNothingNearTheSurface) {
    // The figure skips parts far from a point; near its surface that must give exactly the
    // full blend.
    uint32_t state = 12345;
    auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / 16777216.0f;
    };
    int near = 0;
    for (int i = 0; i < 200000; ++i) {
        const vec3 p(kDemoFigureLo.x + next() * (kDemoFigureHi.x - kDemoFigureLo.x),
                     kDemoFigureLo.y + next() * (kDemoFigureHi.y - kDemoFigureLo.y),
                     kDemoFigureLo.z + next() * (kDemoFigureHi.z - kDemoFigureLo.z));
        const float full = demo_figure_distance_unbounded(p);
        if (std::fabs(full) > 0.05f) continue;
        ++near;
        ASSERT_EQ(demo_figure_distance(p), full) << p.x << " " << p.y << " " << p.z;
    }
    EXPECT_GT(near, 10000);
    // The sampling box holds the surface with a margin: the field is positive on its faces.
    for (int i = 0; i < 20000; ++i) {
        vec3 p(kDemoFigureLo.x + next() * (kDemoFigureHi.x - kDemoFigureLo.x),
               kDemoFigureLo.y + next() * (kDemoFigureHi.y - kDemoFigureLo.y),
               kDemoFigureLo.z + next() * (kDemoFigureHi.z - kDemoFigureLo.z));
        const int axis = i % 3;
        p[axis] = (i / 3) % 2 ? kDemoFigureHi[axis] : kDemoFigureLo[axis];
        ASSERT_GT(demo_figure_distance_unbounded(p), 0.02f) << p.x << " " << p.y << " " << p.z;
    }
}

}  // namespace
