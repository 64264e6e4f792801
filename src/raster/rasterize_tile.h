// Rasterization (seed section 3.3): per tile, the faces of every chunk's bin in chunk order;
// 8x8 blocks trivially rejected or accepted by the three edges; partial blocks tested a lane of
// pixels at a time. Each face's edges are set up once a tile and stepped from block to block
// (EdgeBlockSteps); each block row's rejected blocks are left out exactly, with a division per
// edge. Faces of a few pixels skip the block bounds: their three edges are tested together on
// the lanes that meet the face's box; those of at most 2x2 pixels in one block, in scalar code
// (tiny_face). Output: coverage masks for the fragment stage.
//
// Included once by each rasterizer_<isa>.cpp, after that file has included everything this
// needs and switched the compiler to its instructions, so each gets its own copy for its lane
// width (internal linkage: the copies never meet at link time).
#include <algorithm>

#include "geometry/edge_bounds.h"
#include "pipeline/pipeline_context.h"
#include "tessera/simd/pixel_group.h"

namespace tessera::detail {
namespace {

using simd::PixelGroup;

// The pixels of the block at (bx, by) inside `drawable` (the target, or its scissored part).
uint64_t drawable_mask(int bx, int by, const PixelRect& drawable) {
    const int x0 = std::max(drawable.min_x - bx, 0), x1 = std::min(drawable.max_x - bx, 7);
    const int y0 = std::max(drawable.min_y - by, 0), y1 = std::min(drawable.max_y - by, 7);
    if (x0 > x1 || y0 > y1) return 0;
    const uint64_t row = ((0xFFull >> (7 - x1)) >> x0) << x0;
    uint64_t m = 0;
    for (int y = y0; y <= y1; ++y) m |= row << (y * 8);
    return m;
}

// An edge that crosses a block takes values there within its range over the block, 7 (|A| +
// |B|) with A, B the per-pixel steps; below 2^17 fixed-point units per coefficient that range is
// under 2^28 and every value fits 32-bit lanes. Steeper edges (over 512 pixels long along an
// axis) are tested in 64-bit scalar code.
bool fits_32bit_lanes(const EdgeFunction& e) {
    constexpr int64_t kLimit = int64_t(1) << 17;
    return e.a < kLimit && e.a > -kLimit && e.b < kLimit && e.b > -kLimit;
}

// Each lane's pixel position within its group.
template <int N>
struct GroupLanes {
    Int<N> x, y;
    GroupLanes() {
        alignas(64) int32_t lx[N], ly[N];
        for (int l = 0; l < N; ++l)
            lx[l] = l % PixelGroup<N>::width, ly[l] = l / PixelGroup<N>::width;
        x = Int<N>::load(lx);
        y = Int<N>::load(ly);
    }
};

// Pixels of the block covered by edge e, N lanes at a time in 32-bit lanes; at the pixels'
// centres moved by (dx, dy) fixed-point units (a sample's offset, within the sample reach).
template <int N>
uint64_t edge_block_mask_lanes(const EdgeFunction& e, int bx, int by, int dx = 0, int dy = 0) {
    using G = PixelGroup<N>;
    static const GroupLanes<N> lanes;
    const int64_t step_x = e.a * kSubPixelScale, step_y = e.b * kSubPixelScale;
    const int64_t origin = e.at(centre(bx) + dx, centre(by) + dy) + e.bias;
    // The steps fit 32 bits (|a|, |b| < 2^17, so |step| < 2^25).
    const Int<N> lane_offset =
        Int<N>(int32_t(step_x)) * lanes.x + Int<N>(int32_t(step_y)) * lanes.y;
    uint64_t bits = 0;
    for (int gy = 0; gy < kBlockSize; gy += G::height) {
        for (int gx = 0; gx < kBlockSize; gx += G::width) {
            const Int<N> value = Int<N>(int32_t(origin + step_x * gx + step_y * gy)) + lane_offset;
            const uint64_t group = (value >= Int<N>(0)).bits();
            bits |= group << (gy * kBlockSize + gx);
        }
    }
    return bits;
}

// The same in 64-bit scalar code, for faces whose edges are too steep for 32-bit lanes.
uint64_t edge_block_mask_scalar(const EdgeFunction& e, int bx, int by, int dx = 0, int dy = 0) {
    uint64_t bits = 0;
    for (int y = 0; y < kBlockSize; ++y)
        for (int x = 0; x < kBlockSize; ++x)
            if (e.covers(centre(bx + x) + dx, centre(by + y) + dy))
                bits |= 1ull << (y * kBlockSize + x);
    return bits;
}

// A face of a few pixels (most faces of detailed scenes): edges under 16 pixels long along each
// axis (coefficients below 2^12; the face's box cannot tell, as it is clamped to the target). Over
// any block its box meets, its edges' values are then below 2^26, so 32-bit lanes hold them all.
bool has_short_edges(const RasterFace& face) {
    constexpr int64_t kLimit = int64_t(1) << 12;
    for (const EdgeFunction& e : face.edge) {
        if (e.a >= kLimit || e.a <= -kLimit || e.b >= kLimit || e.b <= -kLimit) return false;
    }
    return true;
}

// One face's edges in 32-bit lanes: each edge's step from pixel to pixel, the lanes' offsets
// within a pixel group and the step from group to group. Meaningful (and used) only for edges
// that fit the lanes: the steps are truncated to 32 bits.
template <int N>
struct EdgeLanes {
    using G = PixelGroup<N>;

    Int<N> lane_offset[3];
    int32_t pixel_dx[3], pixel_dy[3], group_dx[3], group_dy[3];

    explicit EdgeLanes(const RasterFace& face) {
        static const GroupLanes<N> lanes;
        for (int i = 0; i < 3; ++i) {
            const EdgeFunction& e = face.edge[i];
            pixel_dx[i] = int32_t(e.a * kSubPixelScale);
            pixel_dy[i] = int32_t(e.b * kSubPixelScale);
            lane_offset[i] = Int<N>(pixel_dx[i]) * lanes.x;
            if constexpr (G::height > 1)
                lane_offset[i] = lane_offset[i] + Int<N>(pixel_dy[i]) * lanes.y;
            group_dx[i] = int32_t(e.a * kSubPixelScale * G::width);
            group_dy[i] = int32_t(e.b * kSubPixelScale * G::height);
        }
    }

    // The pixels of groups gx0..gx1, gy0..gy1 of a block (pixel offsets, gx0 and gy0 group
    // aligned) where all three edges are at least 0, edge i being at[i] at the block's first
    // pixel centre. Every value over those groups must fit 32 bits.
    [[gnu::always_inline]] uint64_t covered(const int32_t (&at)[3], int gx0, int gx1, int gy0,
                                            int gy1) const {
        constexpr uint32_t kGroupBits = N == 32 ? ~0u : (1u << N) - 1;
        Int<N> row[3];
        for (int i = 0; i < 3; ++i)
            row[i] = Int<N>(int32_t(int64_t(at[i]) + int64_t(pixel_dx[i]) * gx0 +
                                    int64_t(pixel_dy[i]) * gy0)) +
                     lane_offset[i];
        uint64_t bits = 0;
        for (int gy = gy0; gy <= gy1; gy += G::height) {
            Int<N> v0 = row[0], v1 = row[1], v2 = row[2];
            for (int gx = gx0; gx <= gx1; gx += G::width) {
                // A lane is outside where some edge is below 0: the sign of the three ORed.
                const uint32_t outside = ((v0 | v1 | v2) < Int<N>(0)).bits();
                bits |= uint64_t(outside ^ kGroupBits) << (gy * kBlockSize + gx);
                v0 = v0 + Int<N>(group_dx[0]);
                v1 = v1 + Int<N>(group_dx[1]);
                v2 = v2 + Int<N>(group_dx[2]);
            }
            for (int i = 0; i < 3; ++i) row[i] = row[i] + Int<N>(group_dy[i]);
        }
        return bits;
    }
};

// One face's edges stepped over the blocks of one tile, so that each block costs additions
// only: each edge's value (its bias included) at the first pixel centre of the face's first
// block there, its change from one block to the next across and down, and its least and
// largest change from there over a block's pixels (and samples, with a sample reach).
struct EdgeBlockSteps {
    static constexpr int64_t kBlockStep = int64_t(kBlockSize) * kSubPixelScale;
    static constexpr int64_t kBlockSpan = int64_t(kBlockSize - 1) * kSubPixelScale;

    int64_t origin[3], block_dx[3], block_dy[3], least[3], largest[3];

    EdgeBlockSteps(const RasterFace& face, int x0, int y0, int sample_reach) {
        for (int i = 0; i < 3; ++i) {
            const EdgeFunction& e = face.edge[i];
            origin[i] = e.at(centre(x0), centre(y0)) + e.bias;
            block_dx[i] = e.a * kBlockStep;
            block_dy[i] = e.b * kBlockStep;
            const int64_t across = e.a * kBlockSpan, down = e.b * kBlockSpan;
            const int64_t spread = sample_spread(e, sample_reach);
            least[i] = std::min<int64_t>(across, 0) + std::min<int64_t>(down, 0) - spread;
            largest[i] = std::max<int64_t>(across, 0) + std::max<int64_t>(down, 0) + spread;
        }
    }

    // The block columns of the block row whose edge values at its first block (x0) are `row`
    // that no edge rejects: [first, last] narrowed from [x0, last] (block origins). Along a row
    // an edge's largest value on a block changes by block_dx a block, so each edge rejects a
    // run of blocks at one end, found exactly with one division. False: an edge rejects the
    // whole row. The bounds are over whole blocks (beyond the target's ragged border too), so
    // a block kept here may still have no covered pixel there, never the reverse.
    bool columns(const int64_t (&row)[3], int x0, int& first, int& last) const {
        for (int i = 0; i < 3; ++i) {
            const int64_t at_x0 = row[i] + largest[i];
            const int64_t step = block_dx[i];
            if (step >= 0) {
                if (at_x0 >= 0) continue;
                if (step == 0) return false;
                // Blocks k with at_x0 + k * step < 0, k >= 0: ceil(-at_x0 / step) of them.
                const int64_t rejected = (-at_x0 + step - 1) / step;
                if (rejected >= int64_t(1) << 24) return false;
                first = std::max(first, x0 + int(rejected) * kBlockSize);
            } else {
                if (at_x0 < 0) return false;  // the row's first block has the row's largest value
                // Blocks k with at_x0 + k * step >= 0: k <= at_x0 / -step.
                const int64_t kept = at_x0 / -step;
                if (kept < int64_t(1) << 24) last = std::min(last, x0 + int(kept) * kBlockSize);
            }
        }
        return first <= last;
    }
};

// A value for an edge that does not cut a block, in place of its own: positive over the whole
// block whatever the edge's steps there (below 2^28 for edges that fit the lanes).
inline constexpr int32_t kEdgeClear = int32_t(1) << 30;

// Collects one tile's masks as spans of the worker's segmented buffer.
//
// The span being written is kept here and added to the tile's list when it ends (finish): the
// lists of neighbouring tiles, rasterized by other workers at the same time, may share cache
// lines, and counting each mask into the list made every mask wait for the line.
class MaskWriter {
  public:
    MaskWriter(CoverageBuffer& buffer, std::vector<CoverageSpan>& spans)
        : buffer_(buffer), spans_(spans) {}
    void emit(uint64_t bits, uint32_t face, int x, int y, MaskKind kind) {
        CoverageMask& m = buffer_.append();
        m = {bits, face, uint16_t(x), uint16_t(y), kind};
        continue_span(&m, 1);
    }
    // The tile's masks are all written: the last span goes into the tile's list.
    void finish() {
        if (open_.count != 0) spans_.push_back(open_);
        open_ = {};
    }
    // A block of a multisampled target whose pixels cover `samples[s]` (pixels covering sample
    // s); the kind of mask the fragment stage needs (MaskKind): block, partial or samples.
    // Counted in `out`. Nothing when it covers nothing.
    void emit_samples(const uint64_t (&samples)[kMultisampleCount], uint32_t face, int x, int y,
                      WorkerState& out) {
        uint64_t any = 0;
        bool same = true;
        for (const uint64_t bits : samples) any |= bits, same = same && bits == samples[0];
        if (any == 0) return;
        if (same) {
            const MaskKind kind = any == ~0ull ? MaskKind::block : MaskKind::partial;
            emit(any, face, x, y, kind);
            ++(kind == MaskKind::block ? out.masks_block : out.masks_partial);
            return;
        }
        CoverageMask* m = buffer_.append_contiguous(1 + kMultisampleCount);
        m[0] = {any, face, uint16_t(x), uint16_t(y), MaskKind::samples};
        for (int s = 0; s < kMultisampleCount; ++s)
            m[1 + s] = {samples[s], face, uint16_t(x), uint16_t(y), MaskKind::sample};
        continue_span(m, 1 + kMultisampleCount);
        ++out.masks_partial;
    }

  private:
    // `count` masks from `first` on, appended to the buffer: the open span's next ones, or a
    // new span (a new segment of the buffer).
    void continue_span(const CoverageMask* first, uint32_t count) {
        if (open_.masks + open_.count != first) {
            finish();
            open_.masks = first;
        }
        open_.count += count;
    }

    CoverageBuffer& buffer_;
    std::vector<CoverageSpan>& spans_;
    CoverageSpan open_{nullptr, 0};
};

// A sample's offset from its pixel's centre, in fixed point.
inline int sample_dx(int s) { return kSamplePositions[s].x - kPixelCentre; }
inline int sample_dy(int s) { return kSamplePositions[s].y - kPixelCentre; }

// The pixel groups of the block at (bx, by) that a short-edged face's box meets, as offsets in
// the block: [gx0, gx1] x [gy0, gy1], gx0 and gy0 group aligned.
template <int N>
struct GroupsInBox {
    int gx0, gx1, gy0, gy1;
    GroupsInBox(const RasterFace& face, int bx, int by)
        : gx0(std::max(face.min_x - bx, 0) & ~(PixelGroup<N>::width - 1)),
          gx1(std::min(face.max_x - bx, kBlockSize - 1)),
          gy0(std::max(face.min_y - by, 0) & ~(PixelGroup<N>::height - 1)),
          gy1(std::min(face.max_y - by, kBlockSize - 1)) {}
};

// The edges' values at the first pixel centre of the block at (bx, by), moved by (dx, dy)
// fixed-point units (a sample's offset), in 32 bits: for a short-edged face, whose values fit
// them over every block its box meets.
inline void short_edges_at(const RasterFace& face, int bx, int by, int dx, int dy,
                           int32_t (&at)[3]) {
    for (int i = 0; i < 3; ++i) {
        const EdgeFunction& e = face.edge[i];
        at[i] = int32_t(e.at(centre(bx) + dx, centre(by) + dy) + e.bias);
    }
}

// One tile's rasterization: its bins' faces to coverage masks (rasterize_tile_lanes).
// Multisample: triangles on a multisampled target (multisample_block). ExactBoxes: lines and
// points, whose boxes end them (LineSetup), within the drawable rectangle: each face's box takes
// the drawable rectangle's place. A triangle covers no pixel centre outside its box, so its box
// needs no such cut.
template <int N, bool ExactBoxes, bool Multisample>
class TileRasterizer {
  public:
    static_assert(!(ExactBoxes && Multisample));
    static constexpr int kReach = Multisample ? kMultisampleReach : 0;

    TileRasterizer(uint32_t tile, const TileGrid& grid, const PixelRect& drawable, BatchSlot& batch,
                   WorkerState& out)
        : grid_(grid),
          drawable_(drawable),
          writer_(out.coverage, batch.queue.masks[tile]),
          out_(out) {
        const int tx = int(tile) % grid.columns, ty = int(tile) / grid.columns;
        px0_ = tx * grid.tile_size, py0_ = ty * grid.tile_size;
        px1_ = std::min(px0_ + grid.tile_size, grid.width) - 1;
        py1_ = std::min(py0_ + grid.tile_size, grid.height) - 1;
    }

    void whole_tile(uint32_t face_id) {
        writer_.emit(~0ull, face_id, px0_, py0_, MaskKind::tile);
        ++out_.masks_tile;
    }

    [[gnu::always_inline]] void face(const RasterFace& face, uint32_t face_id) {
        const PixelRect face_box{face.min_x, face.min_y, face.max_x, face.max_y};
        const PixelRect& drawable = ExactBoxes ? face_box : drawable_;
        const int x0 = std::max(face.min_x, px0_) & ~(kBlockSize - 1);
        const int y0 = std::max(face.min_y, py0_) & ~(kBlockSize - 1);
        const int x1 = std::min(face.max_x, px1_), y1 = std::min(face.max_y, py1_);
        if constexpr (!Multisample) {
            // The face's pixels here that the drawable rectangle keeps.
            const PixelRect box{std::max({face.min_x, px0_, drawable.min_x}),
                                std::max({face.min_y, py0_, drawable.min_y}),
                                std::min(x1, drawable.max_x), std::min(y1, drawable.max_y)};
            if (box.max_x < box.min_x || box.max_y < box.min_y) return;  // none of its pixels
            if (box.max_x - box.min_x <= 1 && box.max_y - box.min_y <= 1 &&
                ((box.min_x ^ box.max_x) | (box.min_y ^ box.max_y)) < kBlockSize) {
                tiny_face(face, face_id, box);
                return;
            }
        }
        if (has_short_edges(face)) {
            short_face(face, face_id, drawable, x0, y0, x1, y1);
            return;
        }
        const bool lane_edges = fits_32bit_lanes(face.edge[0]) && fits_32bit_lanes(face.edge[1]) &&
                                fits_32bit_lanes(face.edge[2]);
        const EdgeLanes<N> lanes(face);
        const EdgeBlockSteps steps(face, x0, y0, kReach);
        int64_t row[3] = {steps.origin[0], steps.origin[1], steps.origin[2]};
        for (int by = y0; by <= y1; by += kBlockSize, advance(row, steps.block_dy)) {
            int first = x0, last = x1;
            if (!steps.columns(row, x0, first, last)) continue;
            int64_t at[3];  // the edges at the block's first pixel centre
            for (int i = 0; i < 3; ++i)
                at[i] = row[i] + (first - x0) / kBlockSize * steps.block_dx[i];
            for (int bx = first; bx <= last; bx += kBlockSize, advance(at, steps.block_dx)) {
                const bool interior = is_interior(bx, by, drawable);
                if constexpr (Multisample) {
                    multisample_block(face, face_id, bx, by, interior);
                    continue;
                }
                // No edge rejects the block (columns); those that cut it are tested.
                unsigned crossing = 0;
                int32_t at32[3];
                for (int i = 0; i < 3; ++i) {
                    const bool cuts = at[i] + steps.least[i] < 0;
                    crossing |= unsigned(cuts) << i;
                    at32[i] = cuts ? int32_t(at[i]) : kEdgeClear;
                }
                const uint64_t inside = interior ? ~0ull : drawable_mask(bx, by, drawable);
                if (crossing == 0 && inside == ~0ull) {
                    writer_.emit(~0ull, face_id, bx, by, MaskKind::block);
                    ++out_.masks_block;
                    continue;
                }
                uint64_t bits = inside;
                if (lane_edges) {
                    bits &= lanes.covered(at32, 0, kBlockSize - 1, 0, kBlockSize - 1);
                } else {
                    for (int i = 0; i < 3 && bits; ++i) {
                        if (!(crossing & (1u << i))) continue;
                        const EdgeFunction& e = face.edge[i];
                        bits &= fits_32bit_lanes(e) ? edge_block_mask_lanes<N>(e, bx, by)
                                                    : edge_block_mask_scalar(e, bx, by);
                    }
                }
                if (bits == 0) continue;  // never emit a mask of invisible pixels
                writer_.emit(bits, face_id, bx, by, MaskKind::partial);
                ++out_.masks_partial;
            }
        }
    }

    void finish() { writer_.finish(); }

  private:
    static void advance(int64_t (&at)[3], const int64_t (&step)[3]) {
        for (int i = 0; i < 3; ++i) at[i] += step[i];
    }
    static bool is_interior(int bx, int by, const PixelRect& drawable) {
        return bx >= drawable.min_x && by >= drawable.min_y &&
               bx + kBlockSize - 1 <= drawable.max_x && by + kBlockSize - 1 <= drawable.max_y;
    }

    // A face whose pixels here are at most 2x2 within one block (a scene of a million
    // triangles is mostly such faces): its four pixels tested in 64-bit scalar code without
    // branches, at no cost of setting up lanes; those outside `box` left out.
    [[gnu::always_inline]] void tiny_face(const RasterFace& face, uint32_t face_id,
                                          const PixelRect& box) {
        const uint64_t wide = box.max_x > box.min_x, tall = box.max_y > box.min_y;
        uint64_t outside[4] = {};  // sign bits: pixel (0, 0), (1, 0), (0, 1), (1, 1) of the box
        for (int i = 0; i < 3; ++i) {
            const EdgeFunction& e = face.edge[i];
            const int64_t v = e.at(centre(box.min_x), centre(box.min_y)) + e.bias;
            const int64_t dx = e.a * kSubPixelScale, dy = e.b * kSubPixelScale;
            outside[0] |= uint64_t(v);
            outside[1] |= uint64_t(v + dx);
            outside[2] |= uint64_t(v + dy);
            outside[3] |= uint64_t(v + dx + dy);
        }
        auto covered = [&](int p) { return ~outside[p] >> 63; };
        const int bit = (box.min_y % kBlockSize) * kBlockSize + box.min_x % kBlockSize;
        // A pixel past the box may lie past the block (a shift of 64 or more): its bit is 0
        // then, and its shift taken modulo 64 keeps the expression defined.
        auto at = [&](int offset) { return (bit + offset) & 63; };
        const uint64_t bits = covered(0) << bit | (covered(1) & wide) << at(1) |
                              (covered(2) & tall) << at(kBlockSize) |
                              (covered(3) & wide & tall) << at(kBlockSize + 1);
        if (bits == 0) return;
        writer_.emit(bits, face_id, box.min_x & ~(kBlockSize - 1), box.min_y & ~(kBlockSize - 1),
                     MaskKind::partial);
        ++out_.masks_partial;
    }

    // A short-edged face: its three edges tested together on the groups its box meets in each
    // block, without bounds of the edges over the block first. The same pixels as the general
    // walk finds (a triangle covers no pixel centre outside its box).
    [[gnu::always_inline]] void short_face(const RasterFace& face, uint32_t face_id,
                                           const PixelRect& drawable, int x0, int y0, int x1,
                                           int y1) {
        const EdgeLanes<N> lanes(face);
        for (int by = y0; by <= y1; by += kBlockSize) {
            for (int bx = x0; bx <= x1; bx += kBlockSize) {
                const bool interior = is_interior(bx, by, drawable);
                const uint64_t inside = interior ? ~0ull : drawable_mask(bx, by, drawable);
                const GroupsInBox<N> g(face, bx, by);
                if constexpr (Multisample) {
                    uint64_t samples[kMultisampleCount];
                    for (int s = 0; s < kMultisampleCount; ++s) {
                        int32_t at[3];
                        short_edges_at(face, bx, by, sample_dx(s), sample_dy(s), at);
                        samples[s] = lanes.covered(at, g.gx0, g.gx1, g.gy0, g.gy1) & inside;
                    }
                    writer_.emit_samples(samples, face_id, bx, by, out_);
                    continue;
                }
                int32_t at[3];
                short_edges_at(face, bx, by, 0, 0, at);
                const uint64_t bits = lanes.covered(at, g.gx0, g.gx1, g.gy0, g.gy1) & inside;
                if (bits == 0) continue;
                // All 64 pixels: what the general walk calls a block mask.
                const MaskKind kind = bits == ~0ull ? MaskKind::block : MaskKind::partial;
                writer_.emit(bits, face_id, bx, by, kind);
                ++(kind == MaskKind::block ? out_.masks_block : out_.masks_partial);
            }
        }
    }

    // One block of a triangle on a multisampled target: the edges bounded over its samples,
    // each sample's pixels tested as the general walk tests the centres.
    void multisample_block(const RasterFace& face, uint32_t face_id, int bx, int by,
                           bool interior) {
        uint64_t samples[kMultisampleCount];
        const uint64_t inside = interior ? ~0ull : drawable_mask(bx, by, drawable_);
        const int bx1 = std::min(bx + kBlockSize, grid_.width) - 1;
        const int by1 = std::min(by + kBlockSize, grid_.height) - 1;
        unsigned crossing = 0;
        for (int i = 0; i < 3; ++i) {
            const EdgeFunction& e = face.edge[i];
            const int64_t spread = sample_spread(e, kMultisampleReach);
            if (edge_max(e, bx, by, bx1, by1) + spread < 0) return;
            if (edge_min(e, bx, by, bx1, by1) - spread < 0) crossing |= 1u << i;
        }
        for (int s = 0; s < kMultisampleCount; ++s) {
            samples[s] = inside;
            for (int i = 0; i < 3 && samples[s]; ++i) {
                if (!(crossing & (1u << i))) continue;
                const EdgeFunction& e = face.edge[i];
                samples[s] &= fits_32bit_lanes(e)
                                  ? edge_block_mask_lanes<N>(e, bx, by, sample_dx(s), sample_dy(s))
                                  : edge_block_mask_scalar(e, bx, by, sample_dx(s), sample_dy(s));
            }
        }
        writer_.emit_samples(samples, face_id, bx, by, out_);
    }

    const TileGrid& grid_;
    const PixelRect& drawable_;
    MaskWriter writer_;
    WorkerState& out_;
    int px0_, py0_, px1_, py1_;
};

// Per tile, the bins in chunk order (= submission order), so the masks keep the faces' order.
template <int N, bool ExactBoxes, bool Multisample>
void rasterize_tile_lanes(uint32_t tile, const TileGrid& grid, const PixelRect& drawable,
                          BatchSlot& batch, WorkerState& out) {
    TileRasterizer<N, ExactBoxes, Multisample> rasterizer(tile, grid, drawable, batch, out);
    for (size_t c = 0; c < batch.chunks.size(); ++c) {
        const BinnedChunk& chunk = batch.chunks[c];
        for (const uint32_t entry : chunk.bins[tile]) {
            const uint32_t index = entry & ~kBinAccepted;
            const uint32_t face_id = uint32_t(c) << kFaceIndexBits | index;
            if (entry & kBinAccepted)
                rasterizer.whole_tile(face_id);
            else
                rasterizer.face(chunk.faces.raster[index], face_id);
        }
    }
    rasterizer.finish();
}

// The rasterizer of one lane width (rasterizer.h's RasterizeTile).
template <int N>
void rasterize_tile_for_lanes(uint32_t tile, const TileGrid& grid, const TargetShape& shape,
                              bool exact_boxes, BatchSlot& batch, WorkerState& out) {
    if (exact_boxes)
        rasterize_tile_lanes<N, true, false>(tile, grid, shape.drawable, batch, out);
    else if (shape.samples > 1)
        rasterize_tile_lanes<N, false, true>(tile, grid, shape.drawable, batch, out);
    else
        rasterize_tile_lanes<N, false, false>(tile, grid, shape.drawable, batch, out);
}

}  // namespace
}  // namespace tessera::detail
