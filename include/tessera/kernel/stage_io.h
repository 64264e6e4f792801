// What the pipeline's core (src/) and the kernels compiled for the user's shader (this folder)
// hand each other: the vertex stage's job and the faces it produces, and the fragment stage's
// job and the coverage masks it consumes. Plain data only: the core's own state (threads, bins,
// the tile queue) stays private to it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/kernel/primitive_setup.h"
#include "tessera/shader.h"

namespace tessera::detail {

inline constexpr int kBlockSize = 8;  // rasterizer blocks are 8x8 pixels: one 64-bit mask

// What the binner and rasterizer need of a post-clip triangle.
struct RasterFace {
    EdgeFunction edge[3];
    int min_x, min_y, max_x, max_y;  // pixel bounding box, clamped to the target
    // Left unset: the vertex stage writes each face whole as it appends it (append_face).
    RasterFace() {}  // NOLINT: deliberately leaves the members unset
};

// A byte that a vector's resize() leaves as it is: the vertex stage writes each face's shading
// data whole right after adding its bytes, so zero-filling them first would be work thrown away.
struct ShadingByte {
    std::byte value;
    ShadingByte() {}  // NOLINT: deliberately leaves `value` unset
};

// One chunk's faces of a batch: for face i, raster[i] for binning and rasterization,
// and the shader's plane equations (FaceShading<K>) at shading[i * stride].
struct FaceBuffer {
    std::vector<RasterFace> raster;
    std::vector<ShadingByte> shading;  // FaceShading<K> records, `stride` bytes apart
    size_t stride = 0;
    // Other workers read these faces too (the pipeline has several): the vertex stage fetches
    // the records it will write next for writing, ahead of its stores (append_face).
    bool shared = false;

    size_t size() const { return raster.size(); }
    void clear() {
        raster.clear();
        shading.clear();
    }
};

// On a multisampled target, tile, block and partial masks cover every sample of their pixels;
// a block whose samples differ has a samples mask (its pixels with any sample covered) followed,
// in the same span, by kMultisampleCount sample masks, the pixels covering sample 0, 1, 2, 3.
enum class MaskKind : uint8_t {
    tile,     // the whole tile is covered
    block,    // one whole 8x8 block is covered
    partial,  // some pixels of one block: `bits`, bit y * 8 + x
    samples,  // some samples of some pixels of one block: the next masks say which
    sample,   // the pixels of the block covering one sample, after a samples mask
};

// One coverage mask; faces are named by chunk and index in that chunk's face buffer.
struct CoverageMask {
    uint64_t bits;
    uint32_t face;              // chunk << 24 | index
    uint16_t block_x, block_y;  // block origin in pixels (tile origin for MaskKind::tile)
    MaskKind kind;
};

inline constexpr uint32_t kFaceIndexBits = 24;
inline constexpr uint32_t kMaxFacesPerChunk = 1u << kFaceIndexBits;

// Consecutive masks of one tile, in rasterization order.
struct CoverageSpan {
    const CoverageMask* masks;
    uint32_t count;
};

// Entries, a power of two. Enough to keep the previous row of a grid mesh of up to 2048
// vertices a row (terrain, heightfields, the small-triangle benchmark), which meshes ordered for
// a GPU's small cache do not need but do not suffer from either: 2048 entries of an 11-varying
// shader are 150 KB, in the L2 with the batch.
inline constexpr uint32_t kVertexCacheSize = 2048;
inline constexpr uint32_t kNoVertex = ~0u;

// The vertex stage of one chunk [begin, end) of a batch's primitives: the vertices shaded through
// the worker's direct-mapped cache (kVertexCacheSize entries of 4 + K floats, tagged by index),
// with each cached vertex's classification (VertexClass) beside it, every triangle set up, and
// the faces to rasterize appended to `faces`.
struct VertexJob {
    const void* vertices;  // the draw's array of the shader's Vertex
    const Indices* indices;
    size_t begin, end;
    uint32_t instance;  // given to the vertex shader
    CullMode cull;
    TargetShape shape;
    uint32_t* cache_tags;
    float* cache_data;
    VertexClass* cache_class;
    FaceBuffer* faces;
    DrawStats* stats;
    uint64_t cache_lookups = 0, cache_hits = 0;  // out
    // The primitives [begin, end) are of this kind (DrawState::primitive, point_size).
    Primitive primitive = Primitive::triangles;
    float point_size = 1.0f;
};

// Fragments the fragment stage shaded and discarded, and the shader's calls and the lanes they
// offered (a shader's kernels may be narrower than the library's: isa_kernels.h), per worker.
struct ShadeCounters {
    uint64_t fragments = 0, discarded = 0, calls = 0, lanes = 0;
};

// How a fragment loop tests depth: not at all (no depth target, or always without writes), with
// the default function less, with any function through DepthTest, or with the stencil test and
// update before any depth function (or none, without a depth target).
enum class DepthMode { none, less, any, stencil };

// How a fragment loop writes colour: not at all (no colour target, or colour writes off), the
// fragment's colour, or blended over the stored one (BlendState): with factors of the source
// alpha alone and add (the usual transparency, additive light), or any: blend_color_mode (blend.h)
// chooses.
enum class ColorMode { none, write, blend_by_source_alpha, blend };

// The formats of a shader's colour outputs (Shader's color_formats, shader.h), as the library
// sees them: it checks a draw's colour targets against them.
struct ColorOutputs {
    int count = 1;
    std::array<ColorFormat, kMaxColorTargets> formats{};
};

template <class S>
constexpr ColorOutputs color_outputs_of() {
    ColorOutputs outputs;
    constexpr auto formats = color_formats_of<S>();
    outputs.count = int(formats.size());
    for (size_t i = 0; i < formats.size(); ++i) outputs.formats[i] = formats[i];
    return outputs;
}

// What the fragment stage needs to shade the tiles of one batch.
struct TileJob {
    const FaceBuffer* const* faces;  // per chunk, indexed by a mask's face >> kFaceIndexBits
    int tile_size;
    const Framebuffer* target;
    DepthFunc depth_func;
    // Each colour target's blending (DrawState::blend_of), read by the blending ColorModes.
    std::array<const BlendState*, kMaxColorTargets> blend;
    DepthBounds fragment_depth;   // TargetShape::fragment_depth
    const StencilState* stencil;  // read by DepthMode::stencil
    bool depth_write;             // read by DepthMode::stencil (the others have it compiled in)
    uint32_t sample_mask = ~0u;   // a multisampled target's (TargetShape::sample_mask)
    // A multisampled target's depth is the face's at each sample (triangles), or at the pixel
    // centre for all of them (lines and points, as the render contract has it).
    bool depth_at_samples = true;
};

}  // namespace tessera::detail
