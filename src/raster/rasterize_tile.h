// Rasterization (seed section 3.3): per tile, the faces of every chunk's bin in chunk order;
// 8x8 blocks trivially rejected or accepted by the three edges; partial blocks tested a lane of
// pixels at a time. Faces of a few pixels skip the block bounds: their three edges are tested
// together on the lanes that meet the face's box. Output: coverage masks for the fragment stage.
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

// The pixels of the block covered by every edge in `crossing` (bit i: edge i cuts the block;
// each of those fits_32bit_lanes), all of them tested together on each group of lanes: one pass
// over the block rather than one per edge. An edge left out is given values of 0: covered.
template <int N>
uint64_t crossing_edges_mask(const RasterFace& face, unsigned crossing, int bx, int by) {
    using G = PixelGroup<N>;
    static const GroupLanes<N> lanes;
    Int<N> row_start[3];
    int32_t group_step[3], row_step[3];
    for (int i = 0; i < 3; ++i) {
        row_start[i] = Int<N>(0), group_step[i] = row_step[i] = 0;
        if (!(crossing & (1u << i))) continue;
        const EdgeFunction& e = face.edge[i];
        // As edge_block_mask_lanes: every value over the block fits 32 bits.
        const int32_t step_x = int32_t(e.a * kSubPixelScale),
                      step_y = int32_t(e.b * kSubPixelScale);
        row_start[i] = Int<N>(int32_t(e.at(centre(bx), centre(by)) + e.bias)) +
                       Int<N>(step_x) * lanes.x + Int<N>(step_y) * lanes.y;
        group_step[i] = step_x * G::width;
        row_step[i] = step_y * G::height;
    }
    uint64_t bits = 0;
    for (int gy = 0; gy < kBlockSize; gy += G::height) {
        Int<N> v0 = row_start[0], v1 = row_start[1], v2 = row_start[2];
        for (int gx = 0; gx < kBlockSize; gx += G::width) {
            const Mask<N> m = (v0 >= Int<N>(0)) & (v1 >= Int<N>(0)) & (v2 >= Int<N>(0));
            bits |= uint64_t(m.bits()) << (gy * kBlockSize + gx);
            v0 = v0 + Int<N>(group_step[0]);
            v1 = v1 + Int<N>(group_step[1]);
            v2 = v2 + Int<N>(group_step[2]);
        }
        for (int i = 0; i < 3; ++i) row_start[i] = row_start[i] + Int<N>(row_step[i]);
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

// The pixels of such a face in the block (bx, by): the three edges tested together, only on the
// groups of lanes that meet the face's box, with no bounds of the edges over the block first.
// The same pixels as the general walk finds (a triangle covers no pixel centre outside its box).
// Inlined into the tile loop: with two instances of that loop (ExactBoxes), GCC would otherwise
// call it, 5% slower on a million small triangles.
// (dx, dy): as for edge_block_mask_lanes.
template <int N>
[[gnu::always_inline]] inline uint64_t short_edged_face_mask(const RasterFace& face, int bx, int by,
                                                             int dx = 0, int dy = 0) {
    using G = PixelGroup<N>;
    static const GroupLanes<N> lanes;
    int32_t origin[3], step_x[3], step_y[3];
    Int<N> lane_offset[3];
    for (int i = 0; i < 3; ++i) {
        const EdgeFunction& e = face.edge[i];
        origin[i] = int32_t(e.at(centre(bx) + dx, centre(by) + dy) + e.bias);
        step_x[i] = int32_t(e.a * kSubPixelScale);
        step_y[i] = int32_t(e.b * kSubPixelScale);
        lane_offset[i] = Int<N>(step_x[i]) * lanes.x + Int<N>(step_y[i]) * lanes.y;
    }
    auto covered = [&](int i, int gx, int gy) {
        return Int<N>(origin[i] + step_x[i] * gx + step_y[i] * gy) + lane_offset[i] >= Int<N>(0);
    };
    const int gx0 = std::max(face.min_x - bx, 0) & ~(G::width - 1);
    const int gx1 = std::min(face.max_x - bx, kBlockSize - 1);
    const int gy0 = std::max(face.min_y - by, 0) & ~(G::height - 1);
    const int gy1 = std::min(face.max_y - by, kBlockSize - 1);
    uint64_t bits = 0;
    for (int gy = gy0; gy <= gy1; gy += G::height) {
        for (int gx = gx0; gx <= gx1; gx += G::width) {
            const Mask<N> m = covered(0, gx, gy) & covered(1, gx, gy) & covered(2, gx, gy);
            bits |= uint64_t(m.bits()) << (gy * kBlockSize + gx);
        }
    }
    return bits;
}

// The block columns of one row of blocks (pixel rows by .. by1) worth testing: [first, last]
// narrowed from [x0, x1] (block origins) to leave out blocks that the exact test would reject
// anyway, so that a long sliver crossing a tile diagonally is not tested on every block of its
// box. Over a row, an edge's largest value on a block changes monotonically with the block's
// column (by a * 2048 a block), so each edge rejects a run of blocks at one end. Each run is
// found with a division in double and shortened by one block, so that rounding can only keep a
// rejected block, never drop one; the unclamped right corner (x + 7) is never below the clamped
// one the exact test uses, so a block rejected here is rejected there too. False: an edge
// rejects the whole row. With a sample reach, of the blocks' samples.
bool block_columns(const RasterFace& face, int by, int by1, int x0, int sample_reach, int& first,
                   int& last) {
    constexpr int64_t kBlockStep = int64_t(kBlockSize) * kSubPixelScale;
    for (const EdgeFunction& e : face.edge) {
        const int64_t y_part =
            e.b * centre(e.b >= 0 ? by1 : by) + e.c + e.bias + sample_spread(e, sample_reach);
        if (e.a == 0) {
            if (y_part < 0) return false;
            continue;
        }
        // The edge's largest value on the block at x0.
        const int64_t at_x0 = e.a * centre(e.a > 0 ? x0 + kBlockSize - 1 : x0) + y_part;
        const int64_t step = e.a * kBlockStep;
        if (e.a > 0) {
            if (at_x0 >= 0) continue;
            const int64_t rejected = int64_t(double(-at_x0) / double(step)) - 1;
            if (rejected > 0) first = std::max(first, x0 + int(rejected) * kBlockSize);
        } else {
            if (at_x0 < 0) return false;  // the row's first block has the row's largest value
            const int64_t kept = int64_t(double(at_x0) / double(-step)) + 1;
            if (kept < int64_t(1) << 24) last = std::min(last, x0 + int(kept) * kBlockSize);
        }
    }
    return first <= last;
}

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

// ExactBoxes: lines and points, whose boxes end them (LineSetup), within the drawable
// rectangle: each face's box takes the drawable rectangle's place. A triangle covers no pixel
// centre outside its box, so its box needs no such cut.
// A sample's offset from its pixel's centre, in fixed point.
inline int sample_dx(int s) { return kSamplePositions[s].x - kPixelCentre; }
inline int sample_dy(int s) { return kSamplePositions[s].y - kPixelCentre; }

// One block of a triangle on a multisampled target: the edges bounded over its samples, each
// sample's pixels tested as rasterize_tile_lanes tests the centres.
template <int N>
void multisample_block(const RasterFace& face, uint32_t face_id, int bx, int by, bool short_edges,
                       bool interior, const PixelRect& drawable, const TileGrid& grid,
                       MaskWriter& writer, WorkerState& out) {
    uint64_t samples[kMultisampleCount];
    const uint64_t inside = interior ? ~0ull : drawable_mask(bx, by, drawable);
    if (short_edges) {
        for (int s = 0; s < kMultisampleCount; ++s)
            samples[s] =
                short_edged_face_mask<N>(face, bx, by, sample_dx(s), sample_dy(s)) & inside;
        writer.emit_samples(samples, face_id, bx, by, out);
        return;
    }
    const int bx1 = std::min(bx + kBlockSize, grid.width) - 1;
    const int by1 = std::min(by + kBlockSize, grid.height) - 1;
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
    writer.emit_samples(samples, face_id, bx, by, out);
}

// Multisample: triangles on a multisampled target (multisample_block).
template <int N, bool ExactBoxes, bool Multisample>
void rasterize_tile_lanes(uint32_t tile, const TileGrid& grid, const PixelRect& drawable_rect,
                          BatchSlot& batch, WorkerState& out) {
    static_assert(!(ExactBoxes && Multisample));
    constexpr int kReach = Multisample ? kMultisampleReach : 0;
    const int tx = int(tile) % grid.columns, ty = int(tile) / grid.columns;
    const int px0 = tx * grid.tile_size, py0 = ty * grid.tile_size;
    const int px1 = std::min(px0 + grid.tile_size, grid.width) - 1;
    const int py1 = std::min(py0 + grid.tile_size, grid.height) - 1;
    MaskWriter writer(out.coverage, batch.queue.masks[tile]);

    for (size_t c = 0; c < batch.chunks.size(); ++c) {
        const BinnedChunk& chunk = batch.chunks[c];
        for (const uint32_t entry : chunk.bins[tile]) {
            const uint32_t index = entry & ~kBinAccepted;
            const uint32_t face_id = uint32_t(c) << kFaceIndexBits | index;
            if (entry & kBinAccepted) {
                writer.emit(~0ull, face_id, px0, py0, MaskKind::tile);
                ++out.masks_tile;
                continue;
            }
            const RasterFace& face = chunk.faces.raster[index];
            const PixelRect face_box{face.min_x, face.min_y, face.max_x, face.max_y};
            const PixelRect& drawable = ExactBoxes ? face_box : drawable_rect;
            const int x0 = std::max(face.min_x, px0) & ~(kBlockSize - 1);
            const int y0 = std::max(face.min_y, py0) & ~(kBlockSize - 1);
            const int x1 = std::min(face.max_x, px1), y1 = std::min(face.max_y, py1);
            const bool short_edges = has_short_edges(face);
            const bool lane_edges = !short_edges && fits_32bit_lanes(face.edge[0]) &&
                                    fits_32bit_lanes(face.edge[1]) &&
                                    fits_32bit_lanes(face.edge[2]);
            for (int by = y0; by <= y1; by += kBlockSize) {
                int first = x0, last = x1;
                if (!short_edges &&
                    !block_columns(face, by, std::min(by + kBlockSize, grid.height) - 1, x0, kReach,
                                   first, last))
                    continue;
                for (int bx = first; bx <= last; bx += kBlockSize) {
                    const bool interior = bx >= drawable.min_x && by >= drawable.min_y &&
                                          bx + kBlockSize - 1 <= drawable.max_x &&
                                          by + kBlockSize - 1 <= drawable.max_y;
                    if constexpr (Multisample) {
                        multisample_block<N>(face, face_id, bx, by, short_edges, interior, drawable,
                                             grid, writer, out);
                        continue;
                    }
                    if (short_edges) {
                        uint64_t bits = short_edged_face_mask<N>(face, bx, by);
                        if (!interior) bits &= drawable_mask(bx, by, drawable);
                        if (bits == 0) continue;
                        // All 64 pixels: what the general walk calls a block mask.
                        const MaskKind kind = bits == ~0ull ? MaskKind::block : MaskKind::partial;
                        writer.emit(bits, face_id, bx, by, kind);
                        ++(kind == MaskKind::block ? out.masks_block : out.masks_partial);
                        continue;
                    }
                    const int bx1 = std::min(bx + kBlockSize, grid.width) - 1;
                    const int by1 = std::min(by + kBlockSize, grid.height) - 1;
                    bool rejected = false;
                    unsigned crossing = 0;  // edges that cut the block
                    for (int i = 0; i < 3; ++i) {
                        const EdgeFunction& e = face.edge[i];
                        if (edge_max(e, bx, by, bx1, by1) < 0) {
                            rejected = true;
                            break;
                        }
                        if (edge_min(e, bx, by, bx1, by1) < 0) crossing |= 1u << i;
                    }
                    if (rejected) continue;
                    const uint64_t inside = interior ? ~0ull : drawable_mask(bx, by, drawable);
                    if (crossing == 0 && inside == ~0ull) {
                        writer.emit(~0ull, face_id, bx, by, MaskKind::block);
                        ++out.masks_block;
                        continue;
                    }
                    uint64_t bits = inside;
                    // One crossing edge alone: its own pass, unless 16 lanes make the pass
                    // over all three as short (measured on 2CylinderEngine's slivers).
                    if (lane_edges && (N >= 16 || (crossing & (crossing - 1)) != 0)) {
                        bits &= crossing_edges_mask<N>(face, crossing, bx, by);
                    } else {
                        for (int i = 0; i < 3 && bits; ++i) {
                            if (!(crossing & (1u << i))) continue;
                            const EdgeFunction& e = face.edge[i];
                            bits &= fits_32bit_lanes(e) ? edge_block_mask_lanes<N>(e, bx, by)
                                                        : edge_block_mask_scalar(e, bx, by);
                        }
                    }
                    if (bits == 0) continue;  // never emit a mask of invisible pixels
                    writer.emit(bits, face_id, bx, by, MaskKind::partial);
                    ++out.masks_partial;
                }
            }
        }
    }
    writer.finish();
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
