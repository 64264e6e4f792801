// The stencil test and update (StencilState, draw.h) on lanes, for the fragment stage's stencil
// kernels: each facing's function, masks and three ops held as uniform lanes made once a tile,
// so that testing and updating a pixel group is a few integer operations without a branch.
#pragma once

#include <cstddef>
#include <cstdint>

#include "tessera/draw.h"
#include "tessera/simd/lanes.h"
#include "tessera/simd/pixel_group.h"

namespace tessera::detail {

// Whether `op` can change a stored value through `write_mask`: only then does a fragment that
// fails the stencil or depth test need its shader run (a discard keeps the value). Both
// pipelines decide which fragments to shade by it.
inline bool stencil_op_writes(StencilOp op, uint8_t write_mask) {
    return op != StencilOp::keep && write_mask != 0;
}

// Compiled once per lane width (lanes.h): each width's kernels are distinct functions.
inline namespace TESSERA_KERNEL_NAMESPACE {

// One op as r = clamp(((s & keep) ^ flip) + add, low, high) & 255: keep (s), zero (0),
// replace (the reference), increment and decrement (+-1, saturating through low and high, or
// wrapping through the & 255), invert (s ^ 255).
template <int N>
struct StencilOpLanes {
    Int<N> keep, flip, add, low, high;

    StencilOpLanes(StencilOp op, uint8_t reference)
        : keep(0), flip(0), add(0), low(-1024), high(1024) {
        const bool saturates = op == StencilOp::increment || op == StencilOp::decrement;
        const bool reads = op != StencilOp::zero && op != StencilOp::replace;
        keep = Int<N>(reads ? 255 : 0);
        flip = Int<N>(op == StencilOp::invert ? 255 : 0);
        add = Int<N>(op == StencilOp::replace                                        ? reference
                     : op == StencilOp::increment || op == StencilOp::increment_wrap ? 1
                     : op == StencilOp::decrement || op == StencilOp::decrement_wrap ? -1
                                                                                     : 0);
        if (saturates) low = Int<N>(0), high = Int<N>(255);
    }

    Int<N> apply(Int<N> s) const {
        return min(max(((s & keep) ^ flip) + add, low), high) & Int<N>(255);
    }
};

// One facing's state: the test as the orderings of (reference & read_mask) against
// (stored & read_mask) it passes, the masks, which failures run the shader, and the ops.
template <int N>
struct StencilFaceLanes {
    Int<N> reference, read_mask, write_mask, kept_bits;
    Mask<N> less, equal, greater;
    Mask<N> fail_writes, depth_fail_writes;  // uniform: stencil_op_writes of those ops
    StencilOpLanes<N> fail, depth_fail, pass;

    explicit StencilFaceLanes(const StencilFace& f)
        : reference(f.reference & f.read_mask),
          read_mask(f.read_mask),
          write_mask(f.write_mask),
          kept_bits(~f.write_mask & 255),
          less(f.func == CompareFunc::less || f.func == CompareFunc::lequal ||
               f.func == CompareFunc::notequal || f.func == CompareFunc::always),
          equal(f.func == CompareFunc::equal || f.func == CompareFunc::lequal ||
                f.func == CompareFunc::gequal || f.func == CompareFunc::always),
          greater(f.func == CompareFunc::greater || f.func == CompareFunc::gequal ||
                  f.func == CompareFunc::notequal || f.func == CompareFunc::always),
          fail_writes(stencil_op_writes(f.stencil_fail, f.write_mask)),
          depth_fail_writes(stencil_op_writes(f.depth_fail, f.write_mask)),
          fail(f.stencil_fail, f.reference),
          depth_fail(f.depth_fail, f.reference),
          pass(f.pass, f.reference) {}

    Mask<N> passes(Int<N> stored) const {
        const Int<N> value = stored & read_mask;
        return ((reference < value) & less) | ((reference == value) & equal) |
               ((reference > value) & greater);
    }

    // The stored values after the op each lane takes: pass where both tests passed,
    // depth_fail where only the stencil test did, fail elsewhere; through the write mask.
    Int<N> update(Int<N> stored, Mask<N> stencil_passed, Mask<N> both_passed) const {
        const Int<N> r =
            select(both_passed, pass.apply(stored),
                   select(stencil_passed, depth_fail.apply(stored), fail.apply(stored)));
        return (stored & kept_bits) | (r & write_mask);
    }
};

template <int N>
struct StencilLanes {
    StencilFaceLanes<N> front, back;
    explicit StencilLanes(const StencilState& s) : front(s.front), back(s.back) {}
};

// The stencil values of a pixel group's `lanes` (others read as 0), and their stores: bytes, one
// lane at a time (only the stencil kernels use them).
template <int N>
Int<N> load_stencil(const uint8_t* group, ptrdiff_t stride, Mask<N> lanes) {
    using G = simd::PixelGroup<N>;
    alignas(64) int32_t v[N] = {};
    for (int l = 0; l < N; ++l)
        if (lanes.lane(l)) v[l] = group[(l / G::width) * stride + l % G::width];
    return Int<N>::load(v);
}

template <int N>
void store_stencil(uint8_t* group, ptrdiff_t stride, Mask<N> lanes, Int<N> values) {
    using G = simd::PixelGroup<N>;
    alignas(64) int32_t v[N];
    values.store(v);
    for (int l = 0; l < N; ++l)
        if (lanes.lane(l)) group[(l / G::width) * stride + l % G::width] = uint8_t(v[l]);
}

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
