// Watertightness as a property: random meshes built from shared edges cover every pixel centre
// inside their outline exactly once and none outside, through the fast pipeline, at every
// thread count and several tile and batch sizes.
//
// A mesh is a jittered grid over the square [-1, 1]^2 with a random diagonal per cell (border
// vertices slide only along the border, so the outline stays the square), put in the world by a
// random rotation, scale and translation and seen through a perspective camera; some cross the
// near plane and reach behind the eye. The outline is the projected square, cut by the near
// plane: the homogeneous oracle decides it from the square's four corners alone, independently
// of the mesh and of the library.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/homogeneous_oracle.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

// Pixel centres within this distance of the outline may go either way (see
// extreme_geometry_test.cpp: vertex snapping moves an edge by under 1/256 pixel).
constexpr Real kMargin = 1.0L / 256.0L;

struct CountShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 0;
    PixelRecord* record = nullptr;

    VertexOutput<0> vertex(const Vertex& v) const { return {v.position, {}}; }
    template <int N>
    void fragment(const FragmentInput<N, 0>& in, FragmentOutput<N>& out) const {
        for (int l = 0; l < N; ++l)
            if (in.active.lane(l)) record->add(in.position.x.lane(l), in.position.y.lane(l), 0);
        out.color = {Float<N>(1.0f), Float<N>(1.0f), Float<N>(1.0f), Float<N>(1.0f)};
    }
};

struct RandomMesh {
    int width, height;
    std::vector<SceneVertex> vertices;
    std::vector<uint32_t> indices;
    vec4 corner[4];  // clip positions of the square's corners, counter-clockwise
};

RandomMesh make_mesh(uint32_t seed) {
    std::mt19937 rng(seed);
    auto uniform = [&](float lo, float hi) {
        return std::uniform_real_distribution<float>(lo, hi)(rng);
    };
    auto integer = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    RandomMesh m;
    m.width = integer(17, 90);
    m.height = integer(17, 90);
    const int columns = integer(1, 12), rows = integer(1, 12);

    // Every third mesh close to the eye and large, so that the near plane cuts it.
    const bool near = seed % 3 == 0;
    const float size = near ? 4.0f : 1.0f;
    const vec3 axis = normalize(vec3(uniform(-1, 1), uniform(-1, 1), uniform(0.1f, 1)));
    const mat4 model = mat4::translate({uniform(-1.5f, 1.5f), uniform(-1.5f, 1.5f),
                                        near ? uniform(-1.0f, 0.2f) : uniform(-9.0f, -1.5f)}) *
                       mat4::rotate(axis, uniform(0.0f, float(2 * M_PI))) *
                       mat4::scale({size * uniform(0.3f, 3.0f), size * uniform(0.3f, 3.0f), 1.0f});
    const mat4 vp = mat4::perspective(1.1f, float(m.width) / float(m.height), 0.1f, 100.0f);
    const mat4 mvp = vp * model;
    auto clip = [&](float u, float v) { return mvp * vec4(u, v, 0.0f, 1.0f); };

    const float du = 2.0f / float(columns), dv = 2.0f / float(rows);
    for (int j = 0; j <= rows; ++j) {
        for (int i = 0; i <= columns; ++i) {
            float u = -1.0f + du * float(i), v = -1.0f + dv * float(j);
            if (i == columns) u = 1.0f;
            if (j == rows) v = 1.0f;
            // Under a third of a cell, so every cell stays convex and both diagonals work.
            if (i > 0 && i < columns) u += uniform(-du / 3, du / 3);
            if (j > 0 && j < rows) v += uniform(-dv / 3, dv / 3);
            m.vertices.push_back({clip(u, v), {}});
        }
    }
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < columns; ++i) {
            const uint32_t a = uint32_t(j * (columns + 1) + i), b = a + 1,
                           c = a + uint32_t(columns) + 1, d = c + 1;
            if (integer(0, 1))
                m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
            else
                m.indices.insert(m.indices.end(), {a, b, c, b, d, c});
        }
    }
    m.corner[0] = clip(-1, -1);
    m.corner[1] = clip(1, -1);
    m.corner[2] = clip(1, 1);
    m.corner[3] = clip(-1, 1);
    return m;
}

// Inside the outline (the square as two triangles, split along either diagonal: a centre near
// one diagonal is far from the other unless it is near the middle or the outline).
Oracle outline_oracle(const RandomMesh& m, int x, int y) {
    const vec4* c = m.corner;
    const int w = m.width, h = m.height;
    auto halves = [&](const HomogeneousTriangle& p, const HomogeneousTriangle& q) {
        const Oracle a = p.classify(x, y, kMargin), b = q.classify(x, y, kMargin);
        if (a == Oracle::covered || b == Oracle::covered) return Oracle::covered;
        if (a == Oracle::outside && b == Oracle::outside) return Oracle::outside;
        return Oracle::ambiguous;
    };
    const Oracle first = halves(HomogeneousTriangle(c[0], c[1], c[2], w, h),
                                HomogeneousTriangle(c[0], c[2], c[3], w, h));
    if (first != Oracle::ambiguous) return first;
    return halves(HomogeneousTriangle(c[0], c[1], c[3], w, h),
                  HomogeneousTriangle(c[1], c[2], c[3], w, h));
}

TEST(WatertightProperty, RandomMeshesCoverTheirOutlineExactlyOnce) {
    constexpr int kMeshes = 50;
    const int threads[] = {1, 2, 3, 4, 8};
    const int tiles[] = {8, 16, 32, 64};
    int64_t inside_total = 0, checked_total = 0;
    uint64_t clipped_total = 0;
    for (int i = 0; i < kMeshes; ++i) {
        const uint32_t seed = 0x5eed0000u + uint32_t(i);
        const PipelineConfig config{threads[i % 5], tiles[(i / 5) % 4], i % 2 ? 7 : 0};
        SCOPED_TRACE("mesh seed " + std::to_string(seed) + " " + describe(config));
        const RandomMesh m = make_mesh(seed);
        std::optional<Pipeline> pipeline = make_pipeline(config);
        ASSERT_TRUE(pipeline);
        const Frame frame = render_fast(
            *pipeline, m.width, m.height,
            [&](auto& canvas) {
                CountShader s;
                s.record = canvas.record();
                canvas.draw(s, m.vertices, m.indices, counting_state());
            },
            /*ids=*/false);
        ASSERT_TRUE(frame.status.ok()) << frame.status.message();
        ASSERT_EQ(frame.record.outside, 0u);
        clipped_total += frame.stats.triangles_clipped;
        int bad = 0;
        for (int y = 0; y < m.height; ++y) {
            for (int x = 0; x < m.width; ++x) {
                const Oracle expected = outline_oracle(m, x, y);
                if (expected == Oracle::ambiguous) continue;
                ++checked_total;
                inside_total += expected == Oracle::covered;
                const uint32_t want = expected == Oracle::covered ? 1 : 0;
                const uint32_t got = frame.record.count[frame.record.index(x, y)];
                if (got != want && bad++ < 3)
                    ADD_FAILURE() << "pixel (" << x << ", " << y << ") of " << m.width << "x"
                                  << m.height << ": shaded " << got << " times, expected " << want;
            }
        }
        EXPECT_EQ(bad, 0);
    }
    // The meshes are seen: most checked pixels of most meshes are inside.
    EXPECT_GT(inside_total, checked_total / 5);
    // And some of them are cut by the near plane.
    EXPECT_GT(clipped_total, 0u);
}

}  // namespace
}  // namespace tessera::test
