#include "scene/demo_figure.h"

#include <algorithm>
#include <cmath>

namespace tessera::scene {
namespace {

constexpr float kPi = 3.14159265358979f;

// A plain 3-vector for the field's inner loops: the generic vec3 goes through memory at -O2.
struct V3 {
    float x, y, z;
    constexpr V3() : x(0), y(0), z(0) {}
    constexpr V3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
    explicit constexpr V3(float s) : x(s), y(s), z(s) {}
};
constexpr V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr V3 operator*(const V3& a, const V3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
constexpr V3 operator*(const V3& a, float s) { return {a.x * s, a.y * s, a.z * s}; }
constexpr float dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float length(const V3& a) { return std::sqrt(dot(a, a)); }
inline V3 max(const V3& a, const V3& b) {
    return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}

// Polynomial smooth minimum: blends a and b over a band of width k.
[[gnu::always_inline]] inline float smin(float a, float b, float k) {
    const float h = std::max(k - std::fabs(a - b), 0.0f) / k;
    return std::min(a, b) - h * h * k * 0.25f;
}
[[gnu::always_inline]] inline float smax(float a, float b, float k) { return -smin(-a, -b, k); }
// Smooth subtraction of b from a.
float ssub(float a, float b, float k) { return -smin(-a, b, k); }

[[gnu::always_inline]] inline float sphere(const V3& p, const V3& c, float r) {
    return length(p - c) - r;
}

// An ellipsoid's approximate distance (exact on the surface, a bound near it).
[[gnu::always_inline]] inline float ellipsoid(const V3& p, const V3& c, const V3& r) {
    const V3 inv{1.0f / r.x, 1.0f / r.y, 1.0f / r.z};  // folded where r is a constant
    const V3 q = p - c;
    const float k0 = length(q * inv), k1 = length(q * inv * inv);
    return k1 > 0.0f ? k0 * (k0 - 1.0f) / k1 : -std::min(r.x, std::min(r.y, r.z));
}

// A capsule whose radius goes from ra at a to rb at b (a "round cone").
[[gnu::always_inline]] inline float limb(const V3& p, const V3& a, const V3& b, float ra,
                                         float rb) {
    const V3 ba = b - a;
    const float l2 = dot(ba, ba), rr = ra - rb, a2 = l2 - rr * rr, il2 = 1.0f / l2;
    const V3 pa = p - a;
    const float y = dot(pa, ba), z = y - l2;
    const V3 xv = pa * l2 - ba * y;
    const float x2 = dot(xv, xv), y2 = y * y * l2, z2 = z * z * l2;
    const float k = (rr > 0 ? 1.0f : rr < 0 ? -1.0f : 0.0f) * rr * rr * x2;
    if ((z > 0 ? 1.0f : z < 0 ? -1.0f : 0.0f) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - rb;
    if ((y > 0 ? 1.0f : y < 0 ? -1.0f : 0.0f) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - ra;
    return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - ra;
}

// A limb whose middle swells (a muscle belly) by `bulge` around fraction `at` of its length.
float muscle(const V3& p, const V3& a, const V3& b, float ra, float rb, float bulge, float at) {
    const V3 ba = b - a;
    const float t = std::clamp(dot(p - a, ba) / dot(ba, ba), 0.0f, 1.0f);
    const float s = std::max(0.0f, 1.0f - std::fabs(t - at) / std::max(at, 1.0f - at));
    return limb(p, a, b, ra, rb) - bulge * s * s * (3.0f - 2.0f * s);
}

// An axis-aligned box, for skipping the parts a point is far from.
struct Bounds {
    V3 lo, hi;
    float distance(const V3& p) const {
        const V3 q = max(max(lo - p, p - hi), V3(0.0f));
        return length(q);
    }
};

// --- the figure's parts, each with its bounds ---------------------------------------------

// The head turns toward his right (-x), over the weight-bearing leg.
constexpr V3 kNeckPivot{0.0f, 1.565f, 0.0f};
constexpr float kHeadYawCos = 0.96638f, kHeadYawSin = -0.25708f;  // -0.26 rad
constexpr V3 kHead{0.0f, 1.675f, 0.014f};

float head(const V3& world) {
    // Into the head's own frame: the inverse of its turn about the neck.
    const V3 w = world - kNeckPivot;
    const V3 p = kNeckPivot + V3(kHeadYawCos * w.x - kHeadYawSin * w.z, w.y,
                                 kHeadYawSin * w.x + kHeadYawCos * w.z);
    const V3 h = kHead;
    float d = ellipsoid(p, h + V3(0, 0.012f, -0.01f), {0.076f, 0.096f, 0.092f});
    d = smin(d, ellipsoid(p, h + V3(0, -0.05f, 0.028f), {0.057f, 0.064f, 0.06f}), 0.04f);
    d = smin(d, ellipsoid(p, h + V3(0, -0.093f, 0.052f), {0.03f, 0.022f, 0.027f}), 0.03f);
    d = smin(d, limb(p, h + V3(0, 0.008f, 0.078f), h + V3(0, -0.032f, 0.098f), 0.012f, 0.017f),
             0.015f);
    d = smin(d, ellipsoid(p, h + V3(0, 0.022f, 0.07f), {0.06f, 0.017f, 0.025f}), 0.02f);
    for (float sx : {-1.0f, 1.0f}) {
        // Ears, eye sockets.
        d = smin(d, ellipsoid(p, h + V3(sx * 0.075f, -0.012f, -0.006f), {0.014f, 0.03f, 0.02f}),
                 0.012f);
        d = ssub(d, sphere(p, h + V3(sx * 0.031f, 0.001f, 0.096f), 0.017f), 0.016f);
    }
    // The mouth line.
    d = ssub(d, ellipsoid(p, h + V3(0, -0.064f, 0.092f), {0.02f, 0.003f, 0.008f}), 0.006f);
    // Hair: a cap of short curls down to the nape, off the forehead.
    const V3 q = p - h;
    const float curls =
        std::sin(q.x * 95.0f) * std::sin(q.y * 95.0f + 1.3f) * std::sin(q.z * 95.0f + 0.7f);
    float hair = ellipsoid(p, h + V3(0, 0.03f, -0.02f), {0.084f, 0.09f, 0.096f});
    hair = std::max(hair, -(q.y - 0.004f + 0.4f * std::max(q.z - 0.02f, 0.0f)));
    hair = std::max(hair, -(q.y + 0.075f - 0.4f * std::max(-q.z, 0.0f)));
    hair -= 0.006f * curls;
    return smin(d, hair, 0.012f);
}
constexpr Bounds kHeadBounds{{-0.13f, 1.52f, -0.14f}, {0.13f, 1.83f, 0.15f}};

// The chest, shoulders and neck.
float chest(const V3& p) {
    float d = ellipsoid(p, {0.0f, 1.325f, 0.0f}, {0.145f, 0.17f, 0.1f});
    d = smin(d, ellipsoid(p, {0.0f, 1.31f, -0.035f}, {0.16f, 0.155f, 0.08f}), 0.05f);
    for (float sx : {-1.0f, 1.0f}) {
        const float shoulder_y = sx < 0 ? 1.432f : 1.442f;
        d = smin(d, ellipsoid(p, {sx * 0.07f, 1.36f, 0.05f}, {0.078f, 0.058f, 0.046f}), 0.045f);
        d = smin(d, ellipsoid(p, {sx * 0.185f, shoulder_y, -0.006f}, {0.06f, 0.082f, 0.066f}),
                 0.07f);
    }
    // Neck and the trapezius.
    d = smin(d, limb(p, {0.0f, 1.45f, -0.016f}, {0.0f, 1.615f, 0.0f}, 0.064f, 0.05f), 0.04f);
    d = smin(d, ellipsoid(p, {0.0f, 1.47f, -0.032f}, {0.15f, 0.055f, 0.06f}), 0.06f);
    // The groove down the chest.
    return ssub(d, ellipsoid(p, {0.0f, 1.32f, 0.105f}, {0.006f, 0.08f, 0.012f}), 0.02f);
}
constexpr Bounds kChestBounds{{-0.27f, 1.12f, -0.14f}, {0.27f, 1.67f, 0.16f}};

// The belly, the pelvis, the flanks and the buttocks.
float belly(const V3& p) {
    float d = ellipsoid(p, {0.0f, 1.14f, 0.012f}, {0.125f, 0.14f, 0.09f});
    d = smin(d, ellipsoid(p, {0.004f, 0.975f, -0.008f}, {0.155f, 0.11f, 0.1f}), 0.07f);
    for (float sx : {-1.0f, 1.0f}) {
        d = smin(d, ellipsoid(p, {sx * 0.105f, 1.045f, 0.0f}, {0.06f, 0.09f, 0.08f}), 0.05f);
        d = smin(d, ellipsoid(p, {sx * 0.07f, 0.9f, -0.058f}, {0.085f, 0.1f, 0.07f}), 0.04f);
        // The abdominal blocks.
        for (int row = 0; row < 3; ++row)
            d = smin(
                d,
                ellipsoid(p,
                          {sx * 0.034f, 1.225f - 0.058f * float(row), 0.085f - 0.004f * float(row)},
                          {0.03f, 0.026f, 0.016f}),
                0.022f);
    }
    return d;
}
constexpr Bounds kBellyBounds{{-0.17f, 0.79f, -0.14f}, {0.17f, 1.29f, 0.12f}};

// A cloth wrapped about the hips, its hem lower on the left, with folds all around.
float hip_cloth(const V3& p) {
    const V3 c{0.003f, 0.0f, -0.008f};
    const V3 q = p - c;
    const float angle = std::atan2(q.z, q.x);
    const float flare = std::clamp((1.0f - q.y) / 0.24f, 0.0f, 1.2f);
    const float rx = 0.168f + 0.03f * flare, rz = 0.118f + 0.028f * flare;
    const float folds = 0.008f * std::sin(angle * 11.0f + q.y * 6.0f) +
                        0.003f * std::sin(angle * 19.0f - q.y * 10.0f);
    const float k0 = std::sqrt((q.x * q.x) / (rx * rx) + (q.z * q.z) / (rz * rz));
    float d = (k0 - 1.0f) * std::min(rx, rz) - folds * std::min(flare + 0.3f, 1.0f);
    const float hem = 0.8f + 0.055f * q.x / 0.2f + 0.008f * std::sin(angle * 11.0f);
    const float top = 1.0f - 0.04f * q.x / 0.2f;
    d = smax(d, smax(hem - q.y, q.y - top, 0.012f), 0.012f);
    // A roll of cloth along the top edge.
    const float roll_r = 0.018f;
    const float roll = std::sqrt(std::pow(std::max((k0 - 1.0f) * std::min(rx, rz), -0.01f), 2.0f) +
                                 (q.y - top) * (q.y - top)) -
                       roll_r;
    return smin(d, roll, 0.015f);
}
constexpr Bounds kHipClothBounds{{-0.26f, 0.72f, -0.2f}, {0.26f, 1.06f, 0.2f}};

// Shoulder, elbow and wrist of each arm: the right hangs relaxed, the left is bent with the
// forearm forward.
constexpr V3 kShoulderR{-0.195f, 1.425f, -0.012f}, kElbowR{-0.24f, 1.145f, -0.045f},
    kWristR{-0.255f, 0.895f, -0.005f};
constexpr V3 kShoulderL{0.195f, 1.435f, -0.012f}, kElbowL{0.255f, 1.155f, -0.04f},
    kWristL{0.29f, 1.075f, 0.195f};

float arm(const V3& p, const V3& s, const V3& e, const V3& w) {
    float d = muscle(p, s, e, 0.052f, 0.038f, 0.01f, 0.45f);
    return smin(d, muscle(p, e, w, 0.042f, 0.026f, 0.008f, 0.28f), 0.02f);
}

float right_arm(const V3& p) {
    float d = arm(p, kShoulderR, kElbowR, kWristR);
    d = smin(d, ellipsoid(p, kWristR + V3(-0.004f, -0.072f, 0.01f), {0.022f, 0.066f, 0.042f}),
             0.025f);
    // The thumb.
    return smin(d,
                limb(p, kWristR + V3(0.012f, -0.03f, 0.035f), kWristR + V3(0.014f, -0.078f, 0.042f),
                     0.011f, 0.009f),
                0.01f);
}
constexpr Bounds kRightArmBounds{{-0.33f, 0.74f, -0.12f}, {-0.12f, 1.52f, 0.09f}};

float left_arm(const V3& p) {
    float d = arm(p, kShoulderL, kElbowL, kWristL);
    // The hand half open, palm up, and its thumb.
    d = smin(d, ellipsoid(p, kWristL + V3(0.006f, -0.006f, 0.066f), {0.04f, 0.02f, 0.06f}), 0.025f);
    return smin(d,
                limb(p, kWristL + V3(-0.032f, 0.0f, 0.03f), kWristL + V3(-0.046f, 0.014f, 0.075f),
                     0.011f, 0.009f),
                0.01f);
}
constexpr Bounds kLeftArmBounds{{0.12f, 0.98f, -0.12f}, {0.37f, 1.52f, 0.32f}};

// The cloth hanging over the left forearm: folds on both sides of it, longest near the
// middle, each a tube that widens as it falls.
struct Fold {
    V3 top, bottom;
    float r_top, r_bottom;
};
constexpr int kFoldCount = 9;
struct Folds {
    Fold fold[kFoldCount];
    Folds() {
        const V3 along = kWristL - kElbowL;
        for (int i = 0; i < kFoldCount; ++i) {
            const float t = (float(i) + 0.5f) / float(kFoldCount);
            const float side = i % 2 ? -1.0f : 1.0f;  // outside (+x) or inside the forearm
            const V3 top = kElbowL + along * (0.1f + 0.78f * t) + V3(side * 0.028f, -0.03f, 0.0f);
            const float length = 0.36f + 0.3f * std::sin(kPi * (0.15f + 0.7f * t)) +
                                 0.05f * std::sin(float(i) * 2.3f + 0.4f);
            const V3 swing{side * 0.02f + 0.015f * std::sin(float(i) * 1.9f), -length,
                           -0.04f + 0.03f * std::cos(float(i) * 1.4f) + 0.03f * t};
            fold[i] = {top, top + swing, 0.024f, 0.036f + 0.006f * float(i % 3)};
        }
    }
};

float drapery(const V3& p) {
    static const Folds folds;
    float d = 1e9f;
    for (const Fold& f : folds.fold)
        d = smin(d, limb(p, f.top, f.bottom, f.r_top, f.r_bottom), 0.028f);
    // Over the forearm.
    return smin(d,
                limb(p, kElbowL + (kWristL - kElbowL) * 0.06f, kElbowL + (kWristL - kElbowL) * 0.9f,
                     0.052f, 0.05f),
                0.03f);
}
constexpr Bounds kDraperyBounds{{0.11f, 0.3f, -0.17f}, {0.43f, 1.23f, 0.28f}};

// Hip, knee and ankle of each leg: the right bears the weight, the left is relaxed with its
// knee forward and its heel raised.
constexpr V3 kHipR{-0.085f, 0.92f, 0.0f}, kKneeR{-0.092f, 0.5f, 0.018f},
    kAnkleR{-0.088f, 0.085f, -0.02f};
constexpr V3 kHipL{0.085f, 0.905f, 0.0f}, kKneeL{0.118f, 0.505f, 0.075f},
    kAnkleL{0.15f, 0.105f, -0.075f};

float leg(const V3& p, const V3& hip, const V3& knee, const V3& ankle, float side) {
    float d = muscle(p, hip, knee, 0.092f, 0.052f, 0.012f, 0.35f);
    const V3 thigh = knee - hip;
    // Quadriceps, the inner thigh, the knee cap.
    d = smin(d, ellipsoid(p, hip + thigh * 0.55f + V3(0, 0, 0.032f), {0.062f, 0.15f, 0.06f}),
             0.04f);
    d = smin(d,
             ellipsoid(p, hip + thigh * 0.3f + V3(-side * 0.035f, 0, 0.0f), {0.06f, 0.13f, 0.07f}),
             0.05f);
    d = smin(d, sphere(p, knee + V3(0, 0.0f, 0.036f), 0.032f), 0.03f);
    // Shin and calf.
    d = smin(d, limb(p, knee, ankle, 0.049f, 0.03f), 0.03f);
    const V3 shin = ankle - knee;
    d = smin(
        d, ellipsoid(p, knee + shin * 0.3f + V3(side * 0.006f, 0, -0.03f), {0.05f, 0.115f, 0.05f}),
        0.04f);
    return d;
}
constexpr Bounds kRightLegBounds{{-0.22f, 0.02f, -0.14f}, {0.03f, 1.03f, 0.13f}};
constexpr Bounds kLeftLegBounds{{-0.03f, 0.04f, -0.15f}, {0.26f, 1.02f, 0.18f}};

float feet(const V3& p) {
    // Right foot flat on the ground.
    float d = limb(p, kAnkleR, kAnkleR + V3(-0.005f, -0.05f, -0.035f), 0.032f, 0.03f);
    d = smin(d, ellipsoid(p, {-0.095f, 0.025f, 0.05f}, {0.047f, 0.035f, 0.115f}), 0.03f);
    // Left foot: heel up, the ball and toes on the ground.
    d = smin(d, limb(p, kAnkleL, kAnkleL + V3(0.0f, -0.035f, -0.03f), 0.031f, 0.028f), 0.02f);
    d = smin(d,
             limb(p, kAnkleL + V3(0.0f, -0.04f, -0.02f), {0.165f, 0.022f, 0.11f}, 0.036f, 0.032f),
             0.03f);
    return smin(d, ellipsoid(p, {0.168f, 0.018f, 0.13f}, {0.045f, 0.03f, 0.05f}), 0.02f);
}
constexpr Bounds kFeetBounds{{-0.17f, -0.04f, -0.15f}, {0.24f, 0.18f, 0.2f}};

// A tree stump behind the right leg, joined to the thigh by a strut, as marble copies have.
float stump(const V3& p) {
    const V3 base{-0.22f, -0.05f, -0.11f}, top{-0.205f, 0.56f, -0.095f};
    const V3 q = p - base;
    const float angle = std::atan2(q.z, q.x);
    const float bark = 0.006f * std::sin(angle * 11.0f + q.y * 9.0f) +
                       0.004f * std::sin(q.y * 40.0f + angle * 3.0f);
    float d = limb(p, base, top, 0.085f, 0.06f) - bark;
    // A broken-off branch and the strut to the leg.
    d = smin(d, limb(p, {-0.23f, 0.36f, -0.1f}, {-0.32f, 0.43f, -0.05f}, 0.032f, 0.026f), 0.03f);
    return smin(d, limb(p, top + V3(0.02f, -0.04f, 0.0f), {-0.11f, 0.44f, -0.03f}, 0.025f, 0.02f),
                0.02f);
}
constexpr Bounds kStumpBounds{{-0.38f, -0.06f, -0.22f}, {-0.07f, 0.64f, 0.02f}};

// The parts in the order they are joined, with each join's blend width.
struct Part {
    float (*distance)(const V3&);
    Bounds bounds;
    float blend;
};
float right_leg(const V3& p) { return leg(p, kHipR, kKneeR, kAnkleR, -1.0f); }
float left_leg(const V3& p) { return leg(p, kHipL, kKneeL, kAnkleL, 1.0f); }

constexpr Part kParts[] = {
    {chest, kChestBounds, 0.0f},          {belly, kBellyBounds, 0.07f},
    {head, kHeadBounds, 0.025f},          {right_arm, kRightArmBounds, 0.035f},
    {left_arm, kLeftArmBounds, 0.035f},   {right_leg, kRightLegBounds, 0.06f},
    {left_leg, kLeftLegBounds, 0.06f},    {feet, kFeetBounds, 0.03f},
    {hip_cloth, kHipClothBounds, 0.012f}, {drapery, kDraperyBounds, 0.02f},
    {stump, kStumpBounds, 0.03f},
};
constexpr int kPartCount = int(sizeof(kParts) / sizeof(kParts[0]));

// Parts whose bounds are farther than this beyond the nearest part's distance are skipped:
// they cannot change the blend near the surface.
constexpr float kSkipMargin = 0.2f;

}  // namespace

float demo_figure_distance(const vec3& world) {
    const V3 p{world.x, world.y, world.z};
    float bound[kPartCount];
    int nearest = 0;
    for (int i = 0; i < kPartCount; ++i) {
        bound[i] = kParts[i].bounds.distance(p);
        if (bound[i] < bound[nearest]) nearest = i;
    }
    const float nearest_value = kParts[nearest].distance(p);
    float d = 1e9f;
    bool first = true;
    for (int i = 0; i < kPartCount; ++i) {
        if (i != nearest && bound[i] > nearest_value + kSkipMargin) continue;
        const float v = i == nearest ? nearest_value : kParts[i].distance(p);
        d = first ? v : smin(d, v, kParts[i].blend);
        first = false;
    }
    // Cut flat a little below the soles, where it sinks into the pedestal.
    return std::max(d, -(p.y + 0.03f));
}

float demo_figure_distance_unbounded(const vec3& world) {
    const V3 p{world.x, world.y, world.z};
    float d = kParts[0].distance(p);
    for (int i = 1; i < kPartCount; ++i) d = smin(d, kParts[i].distance(p), kParts[i].blend);
    return std::max(d, -(p.y + 0.03f));
}

}  // namespace tessera::scene
