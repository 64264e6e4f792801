// The fragment stage (seed section 3.4): after rasterization, each tile's coverage masks in
// order; for every pixel group with covered pixels, the early depth test, interpolation with
// one perspective divide per lane, the user's shader on a full lane, and masked writes. A mask
// with at most N covered pixels spread over several groups (a small face) has them packed into
// one register instead (simd::PackedPixels).
// The depth mode and the write masks are template parameters, any depth function but the
// default four lane masks (DepthTest): the loop carries no branch on any of them.
#pragma once

#include <bit>
#include <cstddef>
#include <span>

#include "tessera/image.h"
#include "tessera/kernel/face_shading.h"
#include "tessera/kernel/stage_io.h"
#include "tessera/shader.h"
#include "tessera/simd/pixel_group.h"

namespace tessera::detail {

// Compiled once per lane width (lanes.h): each width's kernels are distinct functions.
inline namespace TESSERA_KERNEL_NAMESPACE {

// The depth test of any function, without a branch: each function is the set of orderings it
// passes (<, ==, >, or unordered for a NaN), held as four uniform lane masks made once a draw.
// Exactly the IEEE comparison the function names, lane for lane, for a few mask operations per
// pixel group; the seven functions other than less then share one compiled fragment loop.
template <int N>
struct DepthTest {
    Mask<N> less, equal, greater, unordered;

    explicit DepthTest(DepthFunc f)
        : less(f == DepthFunc::less || f == DepthFunc::lequal || f == DepthFunc::notequal ||
               f == DepthFunc::always),
          equal(f == DepthFunc::equal || f == DepthFunc::lequal || f == DepthFunc::gequal ||
                f == DepthFunc::always),
          greater(f == DepthFunc::greater || f == DepthFunc::gequal || f == DepthFunc::notequal ||
                  f == DepthFunc::always),
          unordered(f == DepthFunc::notequal || f == DepthFunc::always) {}

    template <DepthMode M>
    Mask<N> passes(Float<N> fragment, Float<N> stored) const {
        if constexpr (M == DepthMode::less) return fragment < stored;
        const Mask<N> lt = fragment<stored, eq = fragment == stored, gt = fragment> stored;
        return (lt & less) | (eq & equal) | (gt & greater) | and_not(lt | eq | gt, unordered);
    }
};

// RGBA8 packed as one int per pixel: round(clamp(c, 0, 1) * 255) per channel, NaN as 0, the
// same arithmetic as to_rgba8.
template <int N>
inline Int<N> pack_rgba8(const Vec4<Float<N>>& c) {
    Int<N> packed(0);
    for (int i = 0; i < 4; ++i) {
        const Float<N> unit = min(max(c[i], Float<N>(0.0f)), Float<N>(1.0f));
        packed = packed | (round_to_int(unit * Float<N>(255.0f)) << (8 * i));
    }
    return packed;
}

template <int N>
struct LaneOffsets {
    Float<N> x, y;  // each lane's pixel position within its group
    LaneOffsets() {
        alignas(64) float ox[N], oy[N];
        for (int l = 0; l < N; ++l) {
            ox[l] = float(l % simd::PixelGroup<N>::width);
            oy[l] = float(l / simd::PixelGroup<N>::width);
        }
        x = Float<N>::load(ox);
        y = Float<N>::load(oy);
    }
};

template <Shader S, DepthMode Depth, bool DepthWrite, bool ColorWrite>
class TileShader {
    static_assert(Depth != DepthMode::none || !DepthWrite);

  public:
    static constexpr int N = simd::kWidth;
    static constexpr int K = S::varying_count;
    using F = Float<N>;
    using G = simd::PixelGroup<N>;

    TileShader(const S& shader, const TileJob& job)
        : shader_(shader), job_(job), target_(*job.target), depth_test_(job.depth_func) {}

    void shade(std::span<const CoverageSpan> tile_masks, ShadeCounters& counters) {
        for (const CoverageSpan& span : tile_masks) {
            for (uint32_t i = 0; i < span.count; ++i) {
                const CoverageMask& m = span.masks[i];
                const FaceBuffer& owner = *job_.faces[m.face >> kFaceIndexBits];
                const size_t index = m.face & (kMaxFacesPerWorker - 1);
                const auto& face = *reinterpret_cast<const FaceShading<K>*>(owner.shading.data() +
                                                                            index * owner.stride);
                if (m.kind == MaskKind::tile) {
                    // Whole tiles are walked block by block, to stay in the L1 cache.
                    for (int by = 0; by < job_.tile_size; by += kBlockSize)
                        for (int bx = 0; bx < job_.tile_size; bx += kBlockSize)
                            shade_block(face, m.block_x + bx, m.block_y + by, ~0ull, counters);
                } else {
                    shade_block(face, m.block_x, m.block_y, m.bits, counters);
                }
            }
        }
    }

  private:
    void shade_block(const FaceShading<K>& face, int bx, int by, uint64_t bits,
                     ShadeCounters& counters) {
        constexpr uint64_t kGroupBits = N == 64 ? ~0ull : (1ull << N) - 1;
        const float z_block =
            float(face.z_ref + face.z_ref_dx * (double(bx) + 0.5 - double(face.x0)) +
                  face.z_ref_dy * (double(by) + 0.5 - double(face.y0)));
        if constexpr (N > 1) {
            // A few pixels spread over several groups (a small face across a group's rows):
            // shaded in one register, not one mostly idle register per group.
            if (std::popcount(bits) <= N &&
                std::countr_zero(bits) / N != (63 - std::countl_zero(bits)) / N) {
                shade_packed(face, bx, by, bits, z_block, counters);
                return;
            }
        }
        for (int gy = 0; gy < kBlockSize; gy += G::height) {
            for (int gx = 0; gx < kBlockSize; gx += G::width) {
                const uint64_t group = (bits >> (gy * kBlockSize + gx)) & kGroupBits;
                if (group) shade_group(face, bx, by, gx, gy, z_block, uint32_t(group), counters);
            }
        }
    }

    // Depth and colour of a pixel group: its rows of the targets, read and written with masks.
    struct GroupPixels {
        float* depth;
        int32_t* color;
        ptrdiff_t depth_stride, color_stride;
        F load_depth(Mask<N> m) const { return simd::load_group<N>(depth, depth_stride, m); }
        void store_depth(Mask<N> m, F z) const { simd::store_group<N>(depth, depth_stride, m, z); }
        void store_color(Mask<N> m, Int<N> c) const {
            simd::store_group<N>(color, color_stride, m, c);
        }
    };
    // The same for pixels of one block packed into lanes, one pixel at a time.
    struct BlockPixels {
        float* depth;
        int32_t* color;
        ptrdiff_t depth_stride, color_stride;
        const simd::PackedPixels<N>& pixels;
        F load_depth(Mask<N> m) const {
            return simd::load_packed<N>(depth, depth_stride, pixels, m);
        }
        void store_depth(Mask<N> m, F z) const {
            simd::store_packed<N>(depth, depth_stride, pixels, m, z);
        }
        void store_color(Mask<N> m, Int<N> c) const {
            simd::store_packed<N>(color, color_stride, pixels, m, c);
        }
    };

    // Row pointers of the targets at pixel (x, y), null for a target that is not used.
    float* depth_at(int x, int y) const {
        if constexpr (Depth != DepthMode::none) return target_.depth->row(y) + x;
        return nullptr;
    }
    int32_t* color_at(int x, int y) const {
        if constexpr (ColorWrite) return reinterpret_cast<int32_t*>(target_.color->row(y) + x);
        return nullptr;
    }
    ptrdiff_t depth_stride() const { return target_.depth ? target_.depth->width() : 0; }
    ptrdiff_t color_stride() const { return target_.color ? target_.color->width() : 0; }

    void shade_group(const FaceShading<K>& face, int bx, int by, int gx, int gy, float z_block,
                     uint32_t group_bits, ShadeCounters& counters) {
        const int x = bx + gx, y = by + gy;
        const F lx = F(float(gx)) + lanes_.x, ly = F(float(gy)) + lanes_.y;  // in the block
        const GroupPixels pixels{depth_at(x, y), color_at(x, y), depth_stride(), color_stride()};
        shade_lanes(face, bx, by, lx, ly, Mask<N>::from_bits(group_bits), z_block, pixels,
                    counters);
    }

    void shade_packed(const FaceShading<K>& face, int bx, int by, uint64_t bits, float z_block,
                      ShadeCounters& counters) {
        const simd::PackedPixels<N> packed = simd::pack_pixels<N>(bits);
        const BlockPixels pixels{depth_at(bx, by), color_at(bx, by), depth_stride(), color_stride(),
                                 packed};
        shade_lanes(face, bx, by, F::load(packed.column), F::load(packed.row),
                    Mask<N>::from_bits((1u << packed.count) - 1u), z_block, pixels, counters);
    }

    // The covered lanes, at (lx, ly) in the block at (bx, by): early depth test, interpolation,
    // the shader, masked writes. Every lane's arithmetic depends on its own pixel alone, so a
    // pixel gets the same bits in a group as packed with others.
    template <class Pixels>
    void shade_lanes(const FaceShading<K>& face, int bx, int by, F lx, F ly, Mask<N> covered,
                     float z_block, const Pixels& pixels, ShadeCounters& counters) {
        const F px = F(float(bx) + 0.5f) + lx, py = F(float(by) + 0.5f) + ly;
        const F dx = px - F(face.x0), dy = py - F(face.y0);
        F z_plane = F(z_block) + F(face.z_dx) * lx + F(face.z_dy) * ly;
        if (face.steep_depth) z_plane = steep_depth(face, bx, by, lx, ly);
        const F z = min(max(z_plane, F(0.0f)), F(1.0f));

        Mask<N> pass = covered;
        if constexpr (Depth != DepthMode::none) {
            pass = pass & depth_test_.template passes<Depth>(z, pixels.load_depth(covered));
            if (none(pass)) return;
        }

        const VaryingGradients<K>& g = face.gradients;
        const F q = F(face.q0) + F(g.dq_dx) * dx + F(g.dq_dy) * dy;
        FragmentInput<N, K> in;
        in.position = {px, py};
        in.depth = z;
        in.w = F(1.0f) / q;
        for (int j = 0; j < K; ++j)
            in.varyings[j] = (F(face.p0[j]) + F(g.dx[j]) * dx + F(g.dy[j]) * dy) * in.w;
        in.gradients = &g;
        in.front_facing = face.front_facing;
        in.active = pass;

        FragmentOutput<N> out;
        shader_.template fragment<N>(in, out);
        const Mask<N> write = and_not(out.discarded, pass);
        counters.fragments += uint64_t(popcount(pass));
        counters.discarded += uint64_t(popcount(pass & out.discarded));

        if constexpr (DepthWrite) pixels.store_depth(write, z);
        if constexpr (ColorWrite) pixels.store_color(write, pack_rgba8(out.color));
    }

    // Depth of each lane at (lx, ly) in the block at (bx, by) straight from the double-precision
    // plane.
    static F steep_depth(const FaceShading<K>& face, int bx, int by, F lx, F ly) {
        alignas(64) float ox[N], oy[N], z[N];
        lx.store(ox), ly.store(oy);
        for (int l = 0; l < N; ++l) {
            const double px = double(bx + int(ox[l])) + 0.5, py = double(by + int(oy[l])) + 0.5;
            z[l] = float(face.z_ref + face.z_ref_dx * (px - double(face.x0)) +
                         face.z_ref_dy * (py - double(face.y0)));
        }
        return F::load(z);
    }

    const S& shader_;
    const TileJob& job_;
    const Framebuffer& target_;
    DepthTest<N> depth_test_;
    LaneOffsets<N> lanes_;
};

// The fragment stage of one tile: its coverage masks, in order.
template <Shader S, DepthMode Depth, bool DepthWrite, bool ColorWrite>
void shade_tile(const void* shader, const TileJob& job, std::span<const CoverageSpan> tile_masks,
                ShadeCounters& counters) {
    TileShader<S, Depth, DepthWrite, ColorWrite>(*static_cast<const S*>(shader), job)
        .shade(tile_masks, counters);
}

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
