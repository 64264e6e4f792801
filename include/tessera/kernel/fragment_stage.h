// The fragment stage (seed section 3.4): after rasterization, each tile's coverage masks in
// order; for every pixel group with covered pixels, the early depth test, interpolation with
// one perspective divide per lane, the user's shader on a full lane, and masked writes. The
// few pixels of small faces are interpolated at once and queued (fragment_queue.h), several
// faces' pixels to one register, so that the shader runs on full lanes there too.
// The depth mode (none, less, any, with the stencil test), the depth write and the colour mode
// (none, write, blend by source alpha, blend) are template parameters, any depth function but
// the default four lane masks (DepthTest), any blend factors and stencil state constants made
// once a tile (Blender, blend.h; StencilLanes, stencil.h): the loop carries no branch on any
// of them.
#pragma once

#include <bit>
#include <cstddef>
#include <cstring>
#include <span>
#include <type_traits>

#include "tessera/image.h"
#include "tessera/kernel/blend.h"
#include "tessera/kernel/color_targets.h"
#include "tessera/kernel/face_shading.h"
#include "tessera/kernel/fragment_queue.h"
#include "tessera/kernel/stage_io.h"
#include "tessera/kernel/stencil.h"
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

// Samples: the target's samples a pixel (1, or kMultisampleCount with Depth none or any and
// Color none, write or blend: shade_group_samples).
template <Shader S, DepthMode Depth, bool DepthWrite, ColorMode Color, int Samples = 1>
class TileShader {
    static_assert(Depth != DepthMode::none || !DepthWrite);
    static_assert(Depth != DepthMode::stencil || !DepthWrite);  // from TileJob::depth_write
    static_assert(Samples == 1 || (Samples == kMultisampleCount &&
                                   (Depth == DepthMode::none || Depth == DepthMode::any) &&
                                   Color != ColorMode::blend_by_source_alpha));

  public:
    static constexpr int N = simd::kWidth;
    static constexpr int K = S::varying_count;
    static constexpr bool kBlends =
        Color == ColorMode::blend_by_source_alpha || Color == ColorMode::blend;
    // The shader's colour outputs. One RGBA8 target (a shader that declares none) has its own
    // path, packed ints a group; other declarations write through color_targets.h.
    static constexpr auto kFormats = color_formats_of<S>();
    static constexpr int T = int(kFormats.size());
    static constexpr bool kOneRgba8 = T == 1 && kFormats[0] == ColorFormat::rgba8;
    static_assert(kOneRgba8 || Color != ColorMode::blend_by_source_alpha);
    // Small faces' pixels are queued to fill the shader's lanes (not with the stencil test: the
    // queue does not carry its updates). Not for a shader with neither varyings nor colour to
    // write (a depth or shadow pass): it has next to nothing to run on full lanes, and queueing
    // (a gather of the stored depth, lane by lane writes) would cost more than it saves.
    static constexpr bool kQueuesSmallFaces = N > 1 && Depth != DepthMode::stencil &&
                                              (K > 0 || Color != ColorMode::none);
    using F = Float<N>;
    using G = simd::PixelGroup<N>;
    using Output = FragmentOutputOf<S, N>;

    TileShader(const S& shader, const TileJob& job)
        : shader_(shader),
          job_(job),
          target_(*job.target),
          depth_test_(job.depth_func),
          blender_(*job.blend[0]),
          target_blenders_(job.blend),
          stencil_(job.stencil),
          depth_min_(job.fragment_depth.min),
          depth_max_(job.fragment_depth.max),
          tile_mask_(job.tile_size - 1),
          queued_pixels_(job.tile_size) {
        const ColorTarget first = target_.color_target(0);
        color_width_ = first.width();
        color_plane_ = ptrdiff_t(first.width()) * first.height();
        for (int t = 0; t < T; ++t) target_texels_[size_t(t)] = target_.color_target(t).data();
        for (int l = 0; l < N; ++l)
            group_offsets_[l] = int32_t((l / G::width) * color_width_ + l % G::width);
        if constexpr (Samples > 1) {
            // Depths at the centre: no offsets.
            const float at = job.depth_at_samples ? 1.0f / kSubPixelScale : 0.0f;
            for (int s = 0; s < Samples; ++s) {
                sample_enabled_[s] = (job.sample_mask >> s) & 1u ? ~0u : 0u;
                sample_x_[s] = F(float(kSamplePositions[s].x - kPixelCentre) * at);
                sample_y_[s] = F(float(kSamplePositions[s].y - kPixelCentre) * at);
            }
            plane_ = target_.depth ? ptrdiff_t(target_.depth->width()) * target_.depth->height()
                                   : color_plane_;
        }
    }

    void shade(std::span<const CoverageSpan> tile_masks, ShadeCounters& counters) {
        for (const CoverageSpan& span : tile_masks) {
            for (uint32_t i = 0; i < span.count; ++i) {
                const CoverageMask& m = span.masks[i];
                if (i + kPrefetchDistance < span.count)
                    prefetch_depth(span.masks[i + kPrefetchDistance]);
                const FaceBuffer& owner = *job_.faces[m.face >> kFaceIndexBits];
                const size_t index = m.face & (kMaxFacesPerChunk - 1);
                const auto& face = *reinterpret_cast<const FaceShading<K>*>(owner.shading.data() +
                                                                            index * owner.stride);
                if constexpr (Samples > 1) {
                    // Each sample's pixels: the masks after a samples mask, else the mask's.
                    uint64_t sample_bits[Samples];
                    const uint64_t bits = m.kind == MaskKind::tile ? ~0ull : m.bits;
                    for (int s = 0; s < Samples; ++s)
                        sample_bits[s] =
                            m.kind == MaskKind::samples ? span.masks[i + 1 + s].bits : bits;
                    if (m.kind == MaskKind::samples) i += Samples;
                    const int blocks = m.kind == MaskKind::tile ? job_.tile_size : kBlockSize;
                    for (int by = 0; by < blocks; by += kBlockSize)
                        for (int bx = 0; bx < blocks; bx += kBlockSize)
                            shade_block_samples(face, m.block_x + bx, m.block_y + by, bits,
                                                sample_bits, counters);
                } else if (m.kind == MaskKind::tile) {
                    shade_queue(counters);  // the tile covers every queued pixel
                    // Whole tiles are walked block by block, to stay in the L1 cache.
                    for (int by = 0; by < job_.tile_size; by += kBlockSize)
                        for (int bx = 0; bx < job_.tile_size; bx += kBlockSize)
                            shade_block(face, m.block_x + bx, m.block_y + by, ~0ull, counters);
                } else {
                    shade_block(face, m.block_x, m.block_y, m.bits, counters);
                }
            }
        }
        shade_queue(counters);
    }

  private:
    // The depth rows under a mask are fetched this many masks ahead: a batch's faces reach a
    // tile in submission order, scattered over it, and the tile's depth has left the cache
    // since the last batch. (Fetching the colour rows too measured slower: they are written
    // only when the queue is shaded.)
    static constexpr uint32_t kPrefetchDistance = 8;

    // The first and last rows of the mask's pixels (a small face's pixels span a row or two).
    void prefetch_depth(const CoverageMask& m) const {
        if (Depth == DepthMode::none || Depth == DepthMode::stencil || m.kind == MaskKind::tile ||
            m.kind == MaskKind::sample)  // (a sample's mask may be empty)
            return;
        const int first = m.block_y + std::countr_zero(m.bits) / kBlockSize;
        const int last = m.block_y + (63 - std::countl_zero(m.bits)) / kBlockSize;
        // Every sample plane's rows (each plane is a separate stretch of memory).
        for (int s = 0; s < Samples; ++s) {
            __builtin_prefetch(depth_at(m.block_x, first) + s * plane_);
            __builtin_prefetch(depth_at(m.block_x, last) + s * plane_);
        }
    }

    void shade_block(const FaceShading<K>& face, int bx, int by, uint64_t bits,
                     ShadeCounters& counters) {
        if constexpr (kQueuesSmallFaces && Samples == 1) {
            // A face's few pixels (a small face) wait in the queue for other faces' pixels.
            if (std::popcount(bits) <= N) {
                queue_face(face, bx, by, bits, counters);
                return;
            }
            if (queue_.count > 0 && queued_pixels_.overlaps(bx, by, bits)) shade_queue(counters);
        }
        constexpr uint64_t kGroupBits = N == 64 ? ~0ull : (1ull << N) - 1;
        const float z_block = block_depth(face, bx, by);
        for (int gy = 0; gy < kBlockSize; gy += G::height) {
            for (int gx = 0; gx < kBlockSize; gx += G::width) {
                const uint64_t group = (bits >> (gy * kBlockSize + gx)) & kGroupBits;
                if (!group) continue;
                if constexpr (Depth == DepthMode::stencil)
                    shade_group_with_stencil(face, bx, by, gx, gy, z_block, uint32_t(group),
                                             counters);
                else
                    shade_group(face, bx, by, gx, gy, z_block, uint32_t(group), counters);
            }
        }
    }

    // Row pointers of the targets at pixel (x, y), null for a target that is not used.
    float* depth_at(int x, int y) const {
        if constexpr (Depth == DepthMode::stencil)  // the stencil kernels run without one too
            return target_.depth ? target_.depth->row(y) + x : nullptr;
        if constexpr (Depth != DepthMode::none) return target_.depth->row(y) + x;
        return nullptr;
    }
    int32_t* color_at(int x, int y) const {
        if constexpr (Color != ColorMode::none && kOneRgba8)
            return reinterpret_cast<int32_t*>(target_texels_[0]) + y * color_width_ + x;
        return nullptr;
    }
    ptrdiff_t depth_stride() const { return target_.depth ? target_.depth->width() : 0; }
    ptrdiff_t color_stride() const { return color_width_; }
    // The texel of pixel (x, y) in sample plane s of every colour target, counted from texel 0.
    size_t texel_index(int s, int x, int y) const {
        return size_t(s) * size_t(color_plane_) + size_t(y) * size_t(color_width_) + size_t(x);
    }

    // Depth at the first pixel of the block at (bx, by), from the double-precision plane.
    static float block_depth(const FaceShading<K>& face, int bx, int by) {
        return float(face.z_ref + face.z_ref_dx * (double(bx) + 0.5 - double(face.x0)) +
                     face.z_ref_dy * (double(by) + 0.5 - double(face.y0)));
    }

    // Window depth of the lanes at (lx, ly) in the block at (bx, by), clamped to the draw's
    // bounds ([0, 1], or the depth range with depth clamp).
    F lane_depth(const FaceShading<K>& face, int bx, int by, F lx, F ly, float z_block) const {
        F z_plane = F(z_block) + F(face.z_dx) * lx + F(face.z_dy) * ly;
        if (face.steep_depth) z_plane = steep_depth(face, bx, by, lx, ly);
        return min(max(z_plane, depth_min_), depth_max_);
    }

    // 1/q and the perspective-correct varyings at the pixel centres (px, py). Every lane's
    // arithmetic depends on its own pixel alone, so a pixel gets the same bits whichever lane
    // and whichever register shades it.
    static void interpolate(const FaceShading<K>& face, F px, F py, F& w,
                            std::array<F, K>& varyings) {
        const F dx = px - F(face.x0), dy = py - F(face.y0);
        const VaryingGradients<K>& g = face.gradients;
        const F q = F(face.q0) + F(g.dq_dx) * dx + F(g.dq_dy) * dy;
        w = F(1.0f) / q;
        for (int j = 0; j < K; ++j)
            varyings[j] = (F(face.p0[j]) + F(g.dx[j]) * dx + F(g.dy[j]) * dy) * w;
    }

    // The shader on the lanes of in.active, counted; returns the lanes to write (not discarded).
    Mask<N> run_shader(const FragmentInput<N, K>& in, Output& out, ShadeCounters& counters) const {
        shader_.template fragment<N>(in, out);
        counters.fragments += uint64_t(popcount(in.active));
        counters.discarded += uint64_t(popcount(in.active & out.discarded));
        ++counters.calls;
        counters.lanes += N;
        return and_not(out.discarded, in.active);
    }

    // The covered lanes of one pixel group: early depth test, interpolation, the shader,
    // masked writes.
    void shade_group(const FaceShading<K>& face, int bx, int by, int gx, int gy, float z_block,
                     uint32_t group_bits, ShadeCounters& counters) {
        const int x = bx + gx, y = by + gy;
        const F lx = F(float(gx)) + lanes_.x, ly = F(float(gy)) + lanes_.y;  // in the block
        float* const depth = depth_at(x, y);
        int32_t* const color = color_at(x, y);
        const F z = lane_depth(face, bx, by, lx, ly, z_block);
        const Mask<N> covered = Mask<N>::from_bits(group_bits);
        Mask<N> pass = covered;
        if constexpr (Depth != DepthMode::none) {
            const F stored = simd::load_group<N>(depth, depth_stride(), covered);
            pass = pass & depth_test_.template passes<Depth>(z, stored);
            if (none(pass)) return;
        }

        const FragmentInput<N, K> in = group_input(face, bx, by, lx, ly, z, pass);
        Output out;
        const Mask<N> write = run_shader(in, out, counters);
        if constexpr (DepthWrite) simd::store_group<N>(depth, depth_stride(), write, z);
        write_group(color, x, y, 0, write, out);
    }

    // The shader's input for the lanes `active` of a pixel group at (lx, ly) in the block at
    // (bx, by), of depth z. Always inlined: a call would return the varyings through memory.
    [[gnu::always_inline]] static FragmentInput<N, K> group_input(const FaceShading<K>& face,
                                                                  int bx, int by, F lx, F ly, F z,
                                                                  Mask<N> active) {
        FragmentInput<N, K> in;
        in.position = {F(float(bx) + 0.5f) + lx, F(float(by) + 0.5f) + ly};
        in.depth = z;
        interpolate(face, in.position.x, in.position.y, in.w, in.varyings);
        in.gradients = &face.gradients;
        in.front_facing = face.front_facing;
        in.active = active;
        return in;
    }

    // The colours of a pixel group at (x, y) of sample plane s (color: the one RGBA8 target's
    // pixel there) into the lanes `write`.
    void write_group(int32_t* color, int x, int y, int s, Mask<N> write, const Output& out) const {
        if constexpr (Color != ColorMode::none) {
            if constexpr (kOneRgba8)
                write_color(color, write, out.color);
            else
                write_targets<true>(texel_index(s, x, y), group_offsets_, write, out);
        }
    }

    // Every target's colour of the lanes `lanes`, lane l's at texel first + offsets[l]; with
    // Group, the lanes are a pixel group (offsets: group_offsets_).
    template <bool Group>
    void write_targets(size_t first, const int32_t* offsets, Mask<N> lanes,
                       const Output& out) const {
        [&]<size_t... I>(std::index_sequence<I...>) {
            (write_target<Group, I>(first, offsets, lanes, out.target(int(I))), ...);
        }
        (std::make_index_sequence<size_t(T)>{});
    }
    template <bool Group, size_t I>
    void write_target(size_t first, const int32_t* offsets, Mask<N> lanes, const Vec4<F>& c) const {
        constexpr ColorFormat format = kFormats[I];
        using Texels = TargetTexels<N, format>;
        std::byte* const texels = target_texels_[I] + first * Texels::kBytes;
        const auto load = [&] {
            if constexpr (Group)
                return load_group_texels<N, format>(texels, color_width_, offsets, lanes);
            else
                return Texels::load(texels, offsets, lanes);
        };
        const auto store = [&](const typename Texels::Stored& value) {
            if constexpr (Group)
                store_group_texels<N, format>(texels, color_width_, offsets, lanes, value);
            else
                Texels::store(texels, offsets, lanes, value);
        };
        if constexpr (kBlends)
            store(target_blenders_.template get<I>().blend(c, load()));
        else
            store(Texels::from_colour(c));
    }

    void write_color(int32_t* color, Mask<N> write, const Vec4<F>& c) const {
        if constexpr (Color == ColorMode::write)
            simd::store_group<N>(color, color_stride(), write, pack_rgba8(c));
        if constexpr (kBlends) {
            const Int<N> stored = simd::load_group<N>(color, color_stride(), write);
            simd::store_group<N>(color, color_stride(), write, blend(c, stored));
        }
    }

    // A block of a multisampled target: `bits` the pixels with a covered sample, sample_bits[s]
    // those covering sample s.
    void shade_block_samples(const FaceShading<K>& face, int bx, int by, uint64_t bits,
                             const uint64_t (&sample_bits)[Samples], ShadeCounters& counters) {
        if constexpr (kQueuesSmallFaces) {
            if (std::popcount(bits) <= N) {
                queue_face_samples(face, bx, by, bits, sample_bits, counters);
                return;
            }
            if (queue_.count > 0 && queued_pixels_.overlaps(bx, by, bits)) shade_queue(counters);
        }
        constexpr uint64_t kGroupBits = N == 64 ? ~0ull : (1ull << N) - 1;
        const float z_block = block_depth(face, bx, by);
        for (int gy = 0; gy < kBlockSize; gy += G::height) {
            for (int gx = 0; gx < kBlockSize; gx += G::width) {
                const int shift = gy * kBlockSize + gx;
                if (!((bits >> shift) & kGroupBits)) continue;
                uint32_t group[Samples];
                for (int s = 0; s < Samples; ++s)
                    group[s] =
                        uint32_t((sample_bits[s] >> shift) & kGroupBits) & sample_enabled_[s];
                shade_group_samples(face, bx, by, gx, gy, z_block, group, counters);
            }
        }
    }

    // The covered lanes of one pixel group of a multisampled target: each sample's depth (the
    // plane at the sample) tested against its own stored depth; the shader once, at the pixel
    // centres of the lanes with a sample that passed; each passing sample written.
    void shade_group_samples(const FaceShading<K>& face, int bx, int by, int gx, int gy,
                             float z_block, const uint32_t (&group)[Samples],
                             ShadeCounters& counters) {
        const int x = bx + gx, y = by + gy;
        const F lx = F(float(gx)) + lanes_.x, ly = F(float(gy)) + lanes_.y;
        float* const depth = depth_at(x, y);
        Mask<N> pass[Samples];
        F z[Samples];
        Mask<N> any(false);
        for (int s = 0; s < Samples; ++s) {
            pass[s] = Mask<N>::from_bits(group[s]);
            if constexpr (Depth != DepthMode::none) {
                z[s] = lane_depth(face, bx, by, lx + sample_x_[s], ly + sample_y_[s], z_block);
                const F stored = simd::load_group<N>(depth + s * plane_, depth_stride(), pass[s]);
                pass[s] = pass[s] & depth_test_.template passes<Depth>(z[s], stored);
            }
            any = any | pass[s];
        }
        if (none(any)) return;

        const F z_centre = lane_depth(face, bx, by, lx, ly, z_block);
        const FragmentInput<N, K> in = group_input(face, bx, by, lx, ly, z_centre, any);
        Output out;
        const Mask<N> write = run_shader(in, out, counters);
        int32_t* const color = color_at(x, y);
        [[maybe_unused]] Int<N> packed;
        if constexpr (Color == ColorMode::write && kOneRgba8) packed = pack_rgba8(out.color);
        for (int s = 0; s < Samples; ++s) {
            const Mask<N> w = pass[s] & write;
            if constexpr (DepthWrite)
                simd::store_group<N>(depth + s * plane_, depth_stride(), w, z[s]);
            if constexpr (!kOneRgba8)
                write_group(color, x, y, s, w, out);
            else if constexpr (Color == ColorMode::write)
                simd::store_group<N>(color + s * plane_, color_stride(), w, packed);
            else if constexpr (Color == ColorMode::blend)
                write_color(color + s * plane_, w, out.color);
        }
    }

    // queue_face for a multisampled target: each pixel's covered samples depth tested now at
    // their own positions, the lanes with a passing sample shaded with the queue, and the
    // passing samples' depths kept for its writes (sample_queue_).
    void queue_face_samples(const FaceShading<K>& face, int bx, int by, uint64_t bits,
                            const uint64_t (&sample_bits)[Samples], ShadeCounters& counters) {
        if (queued_pixels_.overlaps(bx, by, bits)) shade_queue(counters);
        const QueuedLanes q = queued_lanes(bx, by, bits);
        const float z_block = block_depth(face, bx, by);
        // Lane l is the l-th pixel of `bits`: which of its samples are covered.
        uint32_t lane_bits[Samples] = {};
        int lane = 0;
        for (uint64_t b = bits; b != 0; b &= b - 1, ++lane) {
            const uint64_t pixel = b & (~b + 1);
            for (int s = 0; s < Samples; ++s)
                lane_bits[s] |= uint32_t((sample_bits[s] & pixel) != 0) << lane;
        }
        Mask<N> pass[Samples];
        F z[Samples];
        Mask<N> any(false);
        for (int s = 0; s < Samples; ++s) {
            pass[s] = Mask<N>::from_bits(lane_bits[s] & sample_enabled_[s]);
            if constexpr (Depth != DepthMode::none) {
                z[s] = lane_depth(face, bx, by, q.lx + sample_x_[s], q.ly + sample_y_[s], z_block);
                const F stored =
                    gather(depth_at(q.tile_x, q.tile_y) + s * plane_, q.depth_offset, pass[s]);
                pass[s] = pass[s] & depth_test_.template passes<Depth>(z[s], stored);
            }
            any = any | pass[s];
        }
        if (none(any)) return;
        const int at = make_room(face, q.pixels.count, counters);
        for (int s = 0; s < Samples; ++s) {
            if constexpr (Depth != DepthMode::none) z[s].store(sample_queue_.depth[s] + at);
            sample_queue_.active[s] |= pass[s].bits() << at;
        }
        enqueue(face, bx, by, bits, q, at, lane_depth(face, bx, by, q.lx, q.ly, z_block),
                any.bits(), counters);
    }

    // shade_group with the stencil test before the depth test (StencilState, draw.h). Lanes
    // that fail either test still run the shader when their stencil op would change the stored
    // value, so that a discard keeps it, as the reference does.
    void shade_group_with_stencil(const FaceShading<K>& face, int bx, int by, int gx, int gy,
                                  float z_block, uint32_t group_bits, ShadeCounters& counters) {
        const int x = bx + gx, y = by + gy;
        const F lx = F(float(gx)) + lanes_.x, ly = F(float(gy)) + lanes_.y;
        const F z = lane_depth(face, bx, by, lx, ly, z_block);
        const Mask<N> covered = Mask<N>::from_bits(group_bits);
        const StencilFaceLanes<N>& st = face.front_facing ? stencil_.front : stencil_.back;
        uint8_t* const stencil = target_.stencil->row(y) + x;
        const ptrdiff_t stencil_stride = target_.stencil->width();
        const Int<N> stored = load_stencil<N>(stencil, stencil_stride, covered);
        const Mask<N> stencil_passed = covered & st.passes(stored);
        Mask<N> passed = stencil_passed;
        float* const depth = depth_at(x, y);
        if (depth) {
            const F stored_depth = simd::load_group<N>(depth, depth_stride(), stencil_passed);
            passed = passed & depth_test_.template passes<DepthMode::any>(z, stored_depth);
        }
        const Mask<N> run = passed | (and_not(stencil_passed, covered) & st.fail_writes) |
                            (and_not(passed, stencil_passed) & st.depth_fail_writes);
        if (none(run)) return;

        const FragmentInput<N, K> in = group_input(face, bx, by, lx, ly, z, run);
        Output out;
        const Mask<N> kept = run_shader(in, out, counters);
        store_stencil<N>(stencil, stencil_stride, kept, st.update(stored, stencil_passed, passed));
        const Mask<N> write = kept & passed;
        if (depth && job_.depth_write) simd::store_group<N>(depth, depth_stride(), write, z);
        write_group(color_at(x, y), x, y, 0, write, out);
    }

    // The pixels `bits` (at most N) of a face in the block at (bx, by): early depth test and
    // interpolation now, in one register; the shader when the queue is full or must be
    // emptied. Lanes that fail the depth test stay queued, idle.
    void queue_face(const FaceShading<K>& face, int bx, int by, uint64_t bits,
                    ShadeCounters& counters) {
        // The face's depth test must see the writes of the queued faces before it.
        if (queued_pixels_.overlaps(bx, by, bits)) shade_queue(counters);
        const QueuedLanes q = queued_lanes(bx, by, bits);
        const F z = lane_depth(face, bx, by, q.lx, q.ly, block_depth(face, bx, by));
        const Mask<N> covered = Mask<N>::from_bits(uint32_t((uint64_t(1) << q.pixels.count) - 1));
        Mask<N> pass = covered;
        if constexpr (Depth != DepthMode::none) {
            const F stored = gather(depth_at(q.tile_x, q.tile_y), q.depth_offset, covered);
            pass = pass & depth_test_.template passes<Depth>(z, stored);
            if (none(pass)) return;
        }
        enqueue(face, bx, by, bits, q, make_room(face, q.pixels.count, counters), z, pass.bits(),
                counters);
    }

    // A small face's pixels as lanes: where each lies in its block and in the tile.
    struct QueuedLanes {
        simd::PixelLanes<N> pixels;
        F lx, ly;                      // in the block
        Int<N> tile_column, tile_row;  // from the tile's first pixel
        Int<N> depth_offset;           // from the tile's first pixel, in the depth target
        int tile_x, tile_y;            // the tile's first pixel
    };
    [[gnu::always_inline]] QueuedLanes queued_lanes(int bx, int by, uint64_t bits) const {
        QueuedLanes q;
        q.pixels = simd::pixel_lanes<N>(bits);
        const Int<N> column = q.pixels.bit & Int<N>(kBlockSize - 1), row = q.pixels.bit >> 3;
        q.lx = to_float(column), q.ly = to_float(row);
        q.tile_column = Int<N>(bx & tile_mask_) + column;
        q.tile_row = Int<N>(by & tile_mask_) + row;
        q.depth_offset = q.tile_row * Int<N>(int32_t(depth_stride())) + q.tile_column;
        q.tile_x = bx & ~tile_mask_, q.tile_y = by & ~tile_mask_;
        return q;
    }

    // The lane where `count` lanes of `face` go, the queue shaded first when they do not fit or
    // it holds the other facing.
    [[gnu::always_inline]] int make_room(const FaceShading<K>& face, int count,
                                         ShadeCounters& counters) {
        if (queue_.count + count > N ||
            (queue_.count > 0 && queue_.front_facing != face.front_facing))
            shade_queue(counters);
        return queue_.count;
    }

    // The face's pixels q at lane `at` (make_room's): interpolated at their centres, depth z,
    // the lanes `active` to shade; the queue is shaded when full.
    [[gnu::always_inline]] void enqueue(const FaceShading<K>& face, int bx, int by, uint64_t bits,
                                        const QueuedLanes& q, int at, F z, uint32_t active,
                                        ShadeCounters& counters) {
        const F px = F(float(bx) + 0.5f) + q.lx, py = F(float(by) + 0.5f) + q.ly;
        F w;
        std::array<F, K> varyings;
        interpolate(face, px, py, w, varyings);
        px.store(queue_.x + at);
        py.store(queue_.y + at);
        z.store(queue_.depth + at);
        w.store(queue_.w + at);
        for (int j = 0; j < K; ++j) varyings[j].store(queue_.varyings[j].data() + at);
        q.depth_offset.store(queue_.depth_offset + at);
        (q.tile_row * Int<N>(int32_t(color_stride())) + q.tile_column)
            .store(queue_.color_offset + at);
        Int<N>(queue_.faces).store(queue_.face + at);
        queue_.gradients[queue_.faces++] = face.gradients;
        queue_.active |= active << at;
        queue_.count += q.pixels.count;
        queue_.front_facing = face.front_facing;
        queued_pixels_.add(bx, by, bits);
        tile_x_ = q.tile_x, tile_y_ = q.tile_y;
        if (queue_.count == N) shade_queue(counters);
    }

    // The queued fragments: the shader on one register, writes one pixel at a time.
    void shade_queue(ShadeCounters& counters) {
        // A kernel that queues nothing (one lane, a stencil or a depth-only pass) compiles it
        // out: otherwise GCC cannot tell the empty queue is never read, and warns that it may
        // be read uninitialised (an error with TESSERA_WERROR in a Release build).
        if constexpr (!kQueuesSmallFaces) return;
        if (queue_.count == 0) return;
        FragmentInput<N, K> in;
        in.position = {F::load(queue_.x), F::load(queue_.y)};
        in.depth = F::load(queue_.depth);
        in.w = F::load(queue_.w);
        for (int j = 0; j < K; ++j) in.varyings[j] = F::load(queue_.varyings[j].data());
        in.gradients = queue_.gradients.data();
        in.gradient_index = Int<N>::load(queue_.face);
        in.one_face = queue_.faces == 1;
        in.front_facing = queue_.front_facing;
        in.active = Mask<N>::from_bits(queue_.active);

        Output out;
        const Mask<N> write = run_shader(in, out, counters);
        if constexpr (Samples == 1) {
            write_queue(write, out);
        } else {
            write_queue_samples(write, out);
        }
        queue_.count = queue_.faces = 0;
        queue_.active = 0;
        queued_pixels_.clear();
    }

    // The queue's writes on a one-sample target, one pixel at a time. (Kept apart from
    // write_queue_samples: with one loop for both, GCC stopped inlining the shader into
    // shade_queue, 6% slower on a million small triangles.)
    void write_queue(Mask<N> write, const Output& out) {
        if constexpr (DepthWrite) {
            float* const depth = depth_at(tile_x_, tile_y_);
            for (uint32_t b = write.bits(); b != 0; b &= b - 1) {
                const int l = std::countr_zero(b);
                depth[queue_.depth_offset[l]] = queue_.depth[l];
            }
        }
        if constexpr (Color != ColorMode::none && !kOneRgba8) {
            // The queued pixels are distinct, so each blends over what the faces before it left.
            write_targets<false>(texel_index(0, tile_x_, tile_y_), queue_.color_offset, write, out);
        } else if constexpr (Color != ColorMode::none) {
            int32_t* const color = color_at(tile_x_, tile_y_);
            alignas(64) int32_t packed[N];
            if constexpr (Color == ColorMode::write) {
                pack_rgba8(out.color).store(packed);
            } else {
                // The queued pixels are distinct, so each reads what the faces before it left.
                alignas(64) int32_t stored[N] = {};
                for (uint32_t b = write.bits(); b != 0; b &= b - 1) {
                    const int l = std::countr_zero(b);
                    std::memcpy(&stored[l], color + queue_.color_offset[l], sizeof(int32_t));
                }
                blend(out.color, Int<N>::load(stored)).store(packed);
            }
            for (uint32_t b = write.bits(); b != 0; b &= b - 1) {
                const int l = std::countr_zero(b);
                // memcpy: the colour target holds Rgba8.
                std::memcpy(color + queue_.color_offset[l], &packed[l], sizeof(int32_t));
            }
        }
    }

    // The same on a multisampled target: each sample plane's lanes whose sample passed.
    void write_queue_samples(Mask<N> write, const Output& out) {
        alignas(64) int32_t packed[N];
        if constexpr (Color == ColorMode::write && kOneRgba8) pack_rgba8(out.color).store(packed);
        for (int s = 0; s < Samples; ++s) {
            const uint32_t lanes = write.bits() & sample_queue_.active[s];
            const float* const z = sample_queue_.depth[s];
            if constexpr (DepthWrite) {
                float* const depth = depth_at(tile_x_, tile_y_) + s * plane_;
                for (uint32_t b = lanes; b != 0; b &= b - 1) {
                    const int l = std::countr_zero(b);
                    depth[queue_.depth_offset[l]] = z[l];
                }
            }
            if constexpr (Color != ColorMode::none && !kOneRgba8) {
                write_targets<false>(texel_index(s, tile_x_, tile_y_), queue_.color_offset,
                                     Mask<N>::from_bits(lanes), out);
            } else if constexpr (Color != ColorMode::none) {
                int32_t* const color = color_at(tile_x_, tile_y_) + s * plane_;
                if constexpr (kBlends) {
                    // The queued pixels are distinct: each reads what the faces before it left.
                    alignas(64) int32_t stored[N] = {};
                    for (uint32_t b = lanes; b != 0; b &= b - 1) {
                        const int l = std::countr_zero(b);
                        std::memcpy(&stored[l], color + queue_.color_offset[l], sizeof(int32_t));
                    }
                    blend(out.color, Int<N>::load(stored)).store(packed);
                }
                for (uint32_t b = lanes; b != 0; b &= b - 1) {
                    const int l = std::countr_zero(b);
                    // memcpy: the colour target holds Rgba8.
                    std::memcpy(color + queue_.color_offset[l], &packed[l], sizeof(int32_t));
                }
            }
            sample_queue_.active[s] = 0;
        }
    }

    Int<N> blend(const Vec4<F>& colour, Int<N> stored) const {
        return blender_.template blend<Color == ColorMode::blend_by_source_alpha>(colour, stored);
    }

    // Depth of each lane at (lx, ly) in the block at (bx, by) straight from the double-precision
    // plane.
    static F steep_depth(const FaceShading<K>& face, int bx, int by, F lx, F ly) {
        alignas(64) float ox[N], oy[N], z[N];
        lx.store(ox), ly.store(oy);
        for (int l = 0; l < N; ++l) {
            // (ox, oy: whole pixels, or with a sample's offset)
            const double px = double(bx) + double(ox[l]) + 0.5;
            const double py = double(by) + double(oy[l]) + 0.5;
            z[l] = float(face.z_ref + face.z_ref_dx * (px - double(face.x0)) +
                         face.z_ref_dy * (py - double(face.y0)));
        }
        return F::load(z);
    }

    const S& shader_;
    const TileJob& job_;
    const Framebuffer& target_;
    DepthTest<N> depth_test_;
    // Made only by the kernels that blend (a few hundred bytes of constants a tile).
    struct NoBlender {
        explicit NoBlender(const BlendState&) {}
    };
    [[no_unique_address]] std::conditional_t<kBlends && kOneRgba8, Blender<N>, NoBlender> blender_;
    struct NoTargetBlenders {
        explicit NoTargetBlenders(const std::array<const BlendState*, kMaxColorTargets>&) {}
    };
    [[no_unique_address]] std::conditional_t<kBlends && !kOneRgba8, TargetBlenders<N, kFormats>,
                                             NoTargetBlenders>
        target_blenders_;
    struct NoStencil {
        explicit NoStencil(const StencilState*) {}
    };
    struct Stencil : StencilLanes<N> {
        explicit Stencil(const StencilState* s) : StencilLanes<N>(*s) {}
    };
    [[no_unique_address]] std::conditional_t<Depth == DepthMode::stencil, Stencil, NoStencil>
        stencil_;
    LaneOffsets<N> lanes_;
    const F depth_min_, depth_max_;
    const int tile_mask_;
    // The colour targets' texel 0, their width (the row stride) and one sample plane's texels;
    // each lane's texel from its group's first (PixelGroup's layout).
    std::array<std::byte*, kMaxColorTargets> target_texels_{};
    ptrdiff_t color_width_ = 0, color_plane_ = 0;
    alignas(64) int32_t group_offsets_[N];
    // Multisampled targets: the samples DrawState::sample_mask keeps (all bits or none), where
    // each sample's depth is taken (its offset from the pixel centre, or 0: TileJob), and the
    // distance between two sample planes.
    uint32_t sample_enabled_[Samples] = {};
    F sample_x_[Samples], sample_y_[Samples];
    ptrdiff_t plane_ = 0;
    // The queued lanes' sample depths and which samples passed (multisampled targets only).
    struct SampleQueue {
        alignas(64) float depth[Samples][2 * N];
        uint32_t active[Samples] = {};
    };
    SampleQueue sample_queue_;
    int tile_x_ = 0, tile_y_ = 0;  // the tile's first pixel
    FragmentQueue<N, K> queue_;
    QueuedPixels queued_pixels_;
};

// The fragment stage of one tile: its coverage masks, in order.
template <Shader S, DepthMode Depth, bool DepthWrite, ColorMode Color, int Samples = 1>
void shade_tile(const void* shader, const TileJob& job, std::span<const CoverageSpan> tile_masks,
                ShadeCounters& counters) {
    TileShader<S, Depth, DepthWrite, Color, Samples>(*static_cast<const S*>(shader), job)
        .shade(tile_masks, counters);
}

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
