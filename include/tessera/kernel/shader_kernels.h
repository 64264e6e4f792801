// The per-shader table through which the pipeline's core (src/pipeline) runs a shader: the
// vertex stage and the fragment stage compiled for one shader type, once per fragment state
// (depth mode x depth write x colour write). Everything else a draw does (batches, threads,
// binning, rasterization) is compiled once, in the library, and does not depend on the shader.
#pragma once

#include <cstddef>
#include <span>

#include "tessera/kernel/face_shading.h"
#include "tessera/kernel/fragment_stage.h"
#include "tessera/kernel/stage_io.h"
#include "tessera/kernel/vertex_stage.h"
#include "tessera/shader.h"

namespace tessera::detail {

struct ShaderKernels {
    using VertexKernel = void (*)(const void* shader, VertexJob& job);
    using TileKernel = void (*)(const void* shader, const TileJob& job,
                                std::span<const CoverageSpan> tile_masks, ShadeCounters& counters);

    int varying_count;
    size_t shading_stride;  // bytes per face in FaceBuffer::shading
    VertexKernel shade_vertices;
    // [DepthMode][depth write][colour write]; null for DepthMode::none with depth writes, which
    // no draw asks for (no depth target, or `always` without writes).
    TileKernel shade_tile[3][2][2];

    TileKernel tile_kernel(DepthMode depth, bool depth_write, bool color_write) const {
        return shade_tile[int(depth)][depth_write ? 1 : 0][color_write ? 1 : 0];
    }
};

// Compiled once per lane width (lanes.h): each width's kernels are distinct functions.
inline namespace TESSERA_KERNEL_NAMESPACE {

template <Shader S>
inline constexpr ShaderKernels kShaderKernels = {
    S::varying_count,
    shading_stride<S::varying_count>(),
    &shade_vertices<S>,
    {{{&shade_tile<S, DepthMode::none, false, false>, &shade_tile<S, DepthMode::none, false, true>},
      {nullptr, nullptr}},
     {{&shade_tile<S, DepthMode::less, false, false>, &shade_tile<S, DepthMode::less, false, true>},
      {&shade_tile<S, DepthMode::less, true, false>, &shade_tile<S, DepthMode::less, true, true>}},
     {{&shade_tile<S, DepthMode::any, false, false>, &shade_tile<S, DepthMode::any, false, true>},
      {&shade_tile<S, DepthMode::any, true, false>, &shade_tile<S, DepthMode::any, true, true>}}},
};

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
