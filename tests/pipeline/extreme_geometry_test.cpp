// Extreme geometry, correct pictures: vertices far beyond the guard band (up to 1e30), huge and
// tiny w, triangles grazing the near plane, slivers, sub-pixel and target-covering triangles on
// odd target sizes. Expected coverage comes from the homogeneous oracle (homogeneous_oracle.h),
// which shares no code with the library's clipping and setup; the fast pipeline must then match
// the reference pipeline exactly at several thread counts and tile sizes.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline/compare.h"
#include "pipeline/homogeneous_oracle.h"
#include "pipeline/scenes.h"

namespace tessera::test {
namespace {

// How far from the covered region's boundary a pixel centre may be and still go either way:
// 1/256 pixel. Snapping moves a vertex by at most sqrt(2)/2 of 1/256 pixel, so an edge moves by
// at most that much wherever it is; window coordinates (in double) and clip points (rounded to
// float, exact on their plane, within float precision of the edge's line) add far less. With
// half this margin the cases below still pass: the bound is not tuned to them.
constexpr Real kMargin = 1.0L / 256.0L;

using Triangle = std::array<vec4, 3>;

struct Case {
    std::string name;
    int width, height;
    std::vector<Triangle> triangles;
    // At least this many (triangle, pixel) pairs must be certainly covered, so that a case
    // cannot pass by being invisible or ambiguous everywhere.
    int min_covered = 1;
};

// The clip position that lands at window pixel position (x, y) with NDC depth z and this w.
vec4 at_pixel(double x, double y, int width, int height, double z = 0.0, double w = 1.0) {
    const double nx = 2.0 * x / width - 1.0, ny = 1.0 - 2.0 * y / height;
    return {float(nx * w), float(ny * w), float(z * w), float(w)};
}

vec4 scaled(const vec4& v, float s) { return {v.x * s, v.y * s, v.z * s, v.w * s}; }

// Records which draw shaded each pixel, without varyings: at w near the float limits 1 / w does
// not fit a float, and varyings are not what these tests are about.
struct DrawIdShader {
    using Vertex = SceneVertex;
    static constexpr int varying_count = 0;

    PixelRecord* record = nullptr;
    uint32_t id = 0;

    VertexOutput<0> vertex(const Vertex& v) const { return {v.position, {}}; }

    template <int N>
    void fragment(const FragmentInput<N, 0>& in, FragmentOutput<N>& out) const {
        for (int l = 0; l < N; ++l)
            if (in.active.lane(l)) record->add(in.position.x.lane(l), in.position.y.lane(l), id);
        const Rgba8 c = id_colour(id);
        out.color = {Float<N>(float(c.r) / 255.0f), Float<N>(float(c.g) / 255.0f), Float<N>(0.0f),
                     Float<N>(1.0f)};
    }
};

// One draw per triangle, so that each pixel's record names the triangles that covered it.
auto draw_each(const Case& c) {
    return [&c](auto& canvas) {
        std::vector<SceneVertex> vertices;
        for (const Triangle& t : c.triangles)
            for (const vec4& v : t) vertices.push_back({v, {}});
        DrawIdShader shader;
        shader.record = canvas.record();
        for (size_t t = 0; t < c.triangles.size(); ++t) {
            shader.id = uint32_t(t + 1);
            const std::vector<uint32_t> indices = {uint32_t(3 * t), uint32_t(3 * t + 1),
                                                   uint32_t(3 * t + 2)};
            canvas.draw(shader, vertices, indices, counting_state());
        }
    };
}

std::string describe(const Triangle& t) {
    std::ostringstream s;
    s.precision(9);
    for (const vec4& v : t) s << "(" << v.x << ", " << v.y << ", " << v.z << ", " << v.w << ") ";
    return s.str();
}

// The reference pipeline against the oracle: every pixel the oracle is certain of must match,
// no triangle may shade a pixel twice (a clipped triangle is a fan of several), and the
// ambiguous pixels are few: a line crossing the target passes within kMargin of a pixel centre
// about 2 kMargin times per pixel of its length, and each triangle has five lines.
void expect_matches_oracle(const Case& c) {
    SCOPED_TRACE(c.name + " on " + std::to_string(c.width) + "x" + std::to_string(c.height));
    const Frame frame = render_reference(c.width, c.height, draw_each(c));
    ASSERT_TRUE(frame.status.ok()) << frame.status.message();
    ASSERT_EQ(frame.record.outside, 0u);

    int covered = 0, wrong = 0;
    for (size_t t = 0; t < c.triangles.size(); ++t) {
        const Triangle& tri = c.triangles[t];
        const HomogeneousTriangle oracle(tri[0], tri[1], tri[2], c.width, c.height);
        int ambiguous = 0;
        for (int y = 0; y < c.height; ++y) {
            for (int x = 0; x < c.width; ++x) {
                const std::vector<uint32_t>& ids = frame.record.ids[frame.record.index(x, y)];
                const int shaded = int(std::count(ids.begin(), ids.end(), uint32_t(t + 1)));
                EXPECT_LE(shaded, 1) << "triangle " << t << " shaded pixel (" << x << ", " << y
                                     << ") " << shaded << " times: " << describe(tri);
                const Oracle expected = oracle.classify(x, y, kMargin);
                if (expected == Oracle::ambiguous) {
                    ++ambiguous;
                    continue;
                }
                covered += expected == Oracle::covered;
                if ((expected == Oracle::covered) != (shaded > 0) && wrong++ < 5)
                    ADD_FAILURE() << "triangle " << t << " " << describe(tri) << "at pixel (" << x
                                  << ", " << y << "): the oracle says "
                                  << (expected == Oracle::covered ? "covered" : "not covered")
                                  << ", the reference pipeline "
                                  << (shaded ? "covers it" : "does not")
                                  << "; nearest boundary line " << double(oracle.nearest_line(x, y))
                                  << " px away";
            }
        }
        const int allowed = int(5 * 4 * kMargin * (c.width + c.height)) + 12;
        EXPECT_LE(ambiguous, allowed) << "triangle " << t << " " << describe(tri);
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_GE(covered, c.min_covered);
}

// Both pipelines, one and several threads, tile sizes from 8 to 128: pictures, per-pixel
// triangle ids and DrawStats exactly equal.
void expect_fast_matches_reference(const Case& c) {
    const std::vector<PipelineConfig> configs = {
        {1, 64, 0}, {1, 8, 1}, {2, 16, 7}, {4, 128, 1}, {8, 8, 0}};
    expect_matches_reference(c.name, c.width, c.height, draw_each(c), configs,
                             {kExact, true, /*ids=*/true});
}

void check(const Case& c) {
    expect_matches_oracle(c);
    expect_fast_matches_reference(c);
}

// ---------------------------------------------------------------------------------------------

TEST(ExtremeGeometry, VerticesFarBeyondTheGuardBand) {
    for (const auto& [w, h] : {std::pair{37, 23}, std::pair{61, 45}, std::pair{1, 1}}) {
        Case c{"far vertices", w, h, {}, w * h / 8};
        for (const float far : {1e6f, 1e12f, 1e20f, 1e30f}) {
            // One vertex far away in x, in y, in both, and in each direction.
            c.triangles.push_back({vec4(far, 0.2f, 0, 1), at_pixel(3.3, 2.7, w, h),
                                   at_pixel(w - 4.1, h - 1.6, w, h)});
            c.triangles.push_back({at_pixel(1.7, 0.4, w, h), vec4(-0.3f, -far, 0.1f, 1),
                                   at_pixel(w * 0.8, h * 0.3, w, h)});
            c.triangles.push_back({vec4(-far, far, 0, 1), at_pixel(w * 0.6, h * 0.9, w, h),
                                   at_pixel(w * 0.2, h * 0.55, w, h)});
            // Two far vertices: a wedge through the target.
            c.triangles.push_back({vec4(far, far, 0, 1), vec4(-far, far * 0.999f, 0, 1),
                                   at_pixel(w * 0.5 + 0.3, h * 0.7, w, h)});
            // A far vertex with a far depth too: it crosses the near and far planes.
            c.triangles.push_back({vec4(far * 0.3f, 0.1f, -far, 1),
                                   at_pixel(w * 0.1, h * 0.2, w, h),
                                   at_pixel(w * 0.9, h * 0.6, w, h, 0.5)});
        }
        check(c);
    }
}

TEST(ExtremeGeometry, HugeTrianglesCoverTheWholeTarget) {
    for (const auto& [w, h] : {std::pair{127, 65}, std::pair{1, 97}, std::pair{211, 3}}) {
        Case c{"huge", w, h, {}, 0};
        c.triangles.push_back(
            {vec4(-1e30f, -1e30f, 0, 1), vec4(1e30f, -1e30f, 0, 1), vec4(0, 1e30f, 0, 1)});
        // One vertex at 1e30, two that are merely far.
        c.triangles.push_back(
            {vec4(-1e30f, 3e29f, 0.2f, 1), vec4(1e4f, -1e4f, 0, 1), vec4(1e4f, 2e4f, 0, 1)});
        // Several at 1e20, around the target.
        std::mt19937 rng(uint32_t(w * 1000 + h));
        std::uniform_real_distribution<float> angle(0.0f, float(2 * M_PI));
        for (int i = 0; i < 6; ++i) {
            const float a = angle(rng);
            Triangle t;
            for (int k = 0; k < 3; ++k) {
                const float b = a + float(k) * float(2 * M_PI / 3);
                t[k] = vec4(1e20f * std::cos(b), 1e20f * std::sin(b), 0.1f * float(k), 1);
            }
            c.triangles.push_back(t);
        }
        c.min_covered = int(c.triangles.size()) * w * h * 9 / 10;
        check(c);
    }
}

// Regression: a clip point was interpolated as in + (out - in) t from two ends near 1e30 (a
// point an earlier plane had cut far along the guard band, or a vertex), which cancels: the
// triangle (-1e30, -1e30), (1e30, -1e30), (0, 1e30) lost the lower half of the target, and an
// edge from (-1e30, -1e30) to (1e30, 1e30) was cut nowhere near the diagonal it lies on.
TEST(ExtremeGeometry, RegressionClipPointsBetweenTwoHugeEnds) {
    const int w = 127, h = 65;
    {
        Case c{"whole target from three vertices at 1e30", w, h, {}, w * h};
        c.triangles.push_back(
            {vec4(-1e30f, -1e30f, 0, 1), vec4(1e30f, -1e30f, 0, 1), vec4(0, 1e30f, 0, 1)});
        check(c);
    }
    {
        // Half of the target, cut along its NDC diagonal y = x.
        Case c{"half of the target along a diagonal through 1e30", 63, 47, {}, 63 * 47 / 3};
        c.triangles.push_back(
            {vec4(-1e30f, -1e30f, 0, 1), vec4(1e30f, 1e30f, 0, 1), vec4(-1e30f, 1e30f, 0, 1)});
        c.triangles.push_back(
            {vec4(1e30f, 1e30f, 0, 1), vec4(-1e30f, -1e30f, 0, 1), vec4(1e30f, -1e30f, 0, 1)});
        check(c);
    }
}

// Regression: window coordinates were x * (1 / w) in float, and for w below 2^-128 1 / w is
// inf: such a vertex snapped to the corner of the fixed-point range (x = 0 gave NaN).
TEST(ExtremeGeometry, RegressionDenormalW) {
    const int w = 31, h = 29;
    Case c{"denormal w", w, h, {}, 100};
    const vec4 a = at_pixel(1.2, 2.3, w, h), b = at_pixel(29.6, 4.1, w, h),
               d = at_pixel(15.5, 27.7, w, h);
    c.triangles.push_back({scaled(a, 1e-40f), b, d});
    c.triangles.push_back({vec4(0, 0, 0, 1e-41f), b, d});  // x = 0: the centre of the target
    check(c);
}

// The same points in homogeneous coordinates scaled by huge, tiny and denormal factors, per
// vertex: every positive scale projects to the same triangle.
TEST(ExtremeGeometry, HugeAndTinyW) {
    const int w = 53, h = 41;
    Case c{"scaled w", w, h, {}, 0};
    const Triangle base = {at_pixel(2.2, 3.1, w, h, 0.3), at_pixel(49.7, 11.4, w, h, -0.2),
                           at_pixel(17.3, 39.9, w, h, 0.6)};
    const float scales[] = {1e30f, 1e-30f, 1e-38f, 1e-40f, 1e-44f, 1e37f, 1.0f};
    for (const float s0 : scales) {
        for (const float s1 : {1.0f, 1e-40f, 1e30f}) {
            c.triangles.push_back({scaled(base[0], s0), scaled(base[1], s1), scaled(base[2], s0)});
        }
    }
    // A vertex with huge w and small x, y: it projects to the centre of the target.
    c.triangles.push_back(
        {vec4(0.3f, 0.2f, 0, 1e30f), at_pixel(5.5, 40, w, h), at_pixel(50, 36.5, w, h)});
    c.triangles.push_back(
        {vec4(3e28f, 1e-30f, 0, 1e30f), vec4(0.2f, 1, 0, 1), vec4(-1e-35f, -3, 0, 1e-5f)});
    // w of either sign: a triangle reaching behind the eye, and one wholly behind it.
    c.triangles.push_back(
        {vec4(0.2f, 0.1f, 0.5f, -1e-30f), at_pixel(9, 30, w, h), at_pixel(40, 35.2, w, h)});
    c.triangles.push_back(
        {vec4(0.2f, 0.1f, 0.5f, -1), vec4(0.6f, -0.3f, 0.2f, -2), vec4(-0.2f, 0.1f, 0.1f, -1e30f)});
    c.min_covered = int(c.triangles.size()) * 100;
    check(c);
}

// Near-plane crossings at grazing angles: triangles almost parallel to z = -w, and edges almost
// in it, so that the clip points are found from tiny plane distances.
TEST(ExtremeGeometry, GrazingTheNearPlane) {
    const int w = 67, h = 49;
    Case c{"near plane", w, h, {}, 0};
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> px(-20.0, w + 20.0), py(-20.0, h + 20.0);
    std::uniform_real_distribution<double> wd(0.05, 5.0), sign(-1.0, 1.0);
    for (const double delta : {1e-2, 1e-4, 1e-6, 1e-7}) {
        for (int i = 0; i < 6; ++i) {
            Triangle t;
            for (vec4& v : t) {
                const double vw = wd(rng);
                // Distance to the near plane z = -w of either sign, tiny against w.
                v = at_pixel(px(rng), py(rng), w, h, 0.0, vw);
                v.z = float(-vw + delta * sign(rng));
            }
            c.triangles.push_back(t);
        }
        // An edge almost in the plane, with the third vertex well inside or well outside.
        for (const double third : {0.5, -3.0}) {
            c.triangles.push_back({at_pixel(-3.5, 7.2, w, h, -1.0 + delta, 1.0),
                                   at_pixel(w + 5.2, h - 3.1, w, h, -1.0 - delta, 1.0),
                                   at_pixel(w * 0.4, h * 0.1, w, h, third, 1.0)});
            c.triangles.push_back({at_pixel(w * 0.3, -8.0, w, h, 0.0, 2.0),
                                   at_pixel(w * 0.7, h + 9.0, w, h, 0.0, 0.5),
                                   at_pixel(w * 0.9, h * 0.5, w, h, third, 0.01)});
            c.triangles.back()[0].z = float(-2.0 + delta);
            c.triangles.back()[1].z = float(-0.5 + delta * 0.5);
        }
    }
    // A perspective camera near a wall it almost grazes: the near plane cuts the triangle
    // along a line that crosses the whole target.
    const mat4 vp = mat4::perspective(1.2f, float(w) / float(h), 0.1f, 100.0f);
    for (const float tilt : {1e-3f, 1e-5f, 0.0f}) {
        const vec3 a{-50, -40, -0.1f + tilt * 50}, b{50, -40, -0.1f - tilt * 50},
            cc{0, 60, -0.1f + tilt * 20};
        c.triangles.push_back({vp * vec4(a, 1), vp * vec4(b, 1), vp * vec4(cc, 1)});
    }
    c.min_covered = 500;
    check(c);
}

// Long slivers across and beyond the target, one sub-pixel thin; and sub-pixel triangles.
TEST(ExtremeGeometry, SliversAndSubPixelTriangles) {
    for (const auto& [w, h] : {std::pair{71, 43}, std::pair{3, 5}}) {
        Case c{"slivers", w, h, {}, 0};
        std::mt19937 rng(uint32_t(w + 17 * h));
        std::uniform_real_distribution<double> angle(0.0, 2 * M_PI), ux(0.0, w), uy(0.0, h);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        for (const double thickness : {0.5, 0.05, 0.004, 1e-4}) {
            for (int i = 0; i < 4; ++i) {
                const double a = angle(rng), x = ux(rng), y = uy(rng), length = 1e4;
                const double dx = std::cos(a), dy = std::sin(a);
                c.triangles.push_back({at_pixel(x - dx * length, y - dy * length, w, h),
                                       at_pixel(x + dx * length, y + dy * length, w, h),
                                       at_pixel(x - dy * thickness, y + dx * thickness, w, h)});
            }
            // A sliver wedge from a vertex at 1e30.
            const double a = angle(rng);
            const double x = ux(rng), y = uy(rng);
            c.triangles.push_back(
                {vec4(1e30f * float(std::cos(a)), 1e30f * float(std::sin(a)), 0, 1),
                 at_pixel(x, y, w, h), at_pixel(x + thickness, y, w, h)});
        }
        for (int i = 0; i < 30; ++i) {
            const double size = 0.02 + 0.9 * unit(rng);
            // Half of them around a pixel centre.
            const double x = i % 2 ? std::floor(ux(rng)) + 0.5 : ux(rng);
            const double y = i % 2 ? std::floor(uy(rng)) + 0.5 : uy(rng);
            Triangle t;
            for (vec4& v : t) {
                const double a = angle(rng);
                v = at_pixel(x + size * std::cos(a), y + size * std::sin(a), w, h);
            }
            c.triangles.push_back(t);
        }
        c.min_covered = 10;
        check(c);
    }
}

}  // namespace
}  // namespace tessera::test
