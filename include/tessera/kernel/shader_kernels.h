// The per-shader table through which the pipeline's core (src/pipeline) runs a shader: the
// vertex stage and the fragment stage compiled for one shader type, once per fragment state
// (depth mode x depth write x colour mode). Everything else a draw does (batches, threads,
// binning, rasterization) is compiled once, in the library, and does not depend on the shader.
#pragma once

#include <array>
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
    ColorOutputs color_outputs;        // the shader's colour targets' formats
    size_t shading_stride;             // bytes per face in FaceBuffer::shading
    VertexKernel shade_vertices;       // a triangle draw's
    VertexKernel shade_line_vertices;  // a line or point draw's
    // [DepthMode][depth write][ColorMode]; null for DepthMode::none with depth writes, which
    // no draw asks for (no depth target, or `always` without writes).
    using ColorKernels = std::array<TileKernel, 4>;    // by ColorMode
    using DepthKernels = std::array<ColorKernels, 2>;  // by depth write
    std::array<DepthKernels, 4> shade_tile;            // by DepthMode

    // Multisampled targets' (TileShader's Samples): [depth none or any][depth write][colour none,
    // write or blend]; null for no depth test with depth writes. Any depth function runs the
    // `any` kernels and any blend state the `blend` ones (a third as many kernels as above).
    using MultisampleColorKernels = std::array<TileKernel, 3>;
    std::array<std::array<MultisampleColorKernels, 2>, 2> multisample_tile;

    TileKernel tile_kernel(DepthMode depth, bool depth_write, ColorMode color) const {
        return shade_tile[int(depth)][depth_write ? 1 : 0][int(color)];
    }
    // For a draw to a multisampled target (DepthMode::stencil is never one).
    TileKernel multisample_tile_kernel(DepthMode depth, bool depth_write, ColorMode color) const {
        const int c = color == ColorMode::none ? 0 : color == ColorMode::write ? 1 : 2;
        return multisample_tile[depth == DepthMode::none ? 0 : 1][depth_write ? 1 : 0][c];
    }
};

// Compiled once per lane width (lanes.h): each width's kernels are distinct functions.
inline namespace TESSERA_KERNEL_NAMESPACE {

// One depth state's kernels, by ColorMode. A shader with other outputs than one RGBA8 target
// blends every way through the general kernel (choose_tile_kernel never asks it for the other).
template <Shader S, DepthMode Depth, bool DepthWrite>
constexpr ShaderKernels::ColorKernels tile_kernels() {
    constexpr bool one_rgba8 =
        color_outputs_of<S>().count == 1 && color_outputs_of<S>().formats[0] == ColorFormat::rgba8;
    constexpr ColorMode by_source_alpha =
        one_rgba8 ? ColorMode::blend_by_source_alpha : ColorMode::blend;
    return {&shade_tile<S, Depth, DepthWrite, ColorMode::none>,
            &shade_tile<S, Depth, DepthWrite, ColorMode::write>,
            &shade_tile<S, Depth, DepthWrite, by_source_alpha>,
            &shade_tile<S, Depth, DepthWrite, ColorMode::blend>};
}

// One depth state's multisample kernels, by colour.
template <Shader S, DepthMode Depth, bool DepthWrite>
constexpr ShaderKernels::MultisampleColorKernels multisample_tile_kernels() {
    constexpr int n = kMultisampleCount;
    return {&shade_tile<S, Depth, DepthWrite, ColorMode::none, n>,
            &shade_tile<S, Depth, DepthWrite, ColorMode::write, n>,
            &shade_tile<S, Depth, DepthWrite, ColorMode::blend, n>};
}

template <Shader S>
inline constexpr ShaderKernels kShaderKernels = {
    S::varying_count,
    color_outputs_of<S>(),
    shading_stride<S::varying_count>(),
    &shade_vertices<S>,
    &shade_line_vertices<S>,
    {ShaderKernels::DepthKernels{tile_kernels<S, DepthMode::none, false>(), {}},
     ShaderKernels::DepthKernels{tile_kernels<S, DepthMode::less, false>(),
                                 tile_kernels<S, DepthMode::less, true>()},
     ShaderKernels::DepthKernels{tile_kernels<S, DepthMode::any, false>(),
                                 tile_kernels<S, DepthMode::any, true>()},
     // The stencil kernels take the depth write from the job (TileJob::depth_write): one set
     // for both, which keeps a shader's compile time within a tenth of what it was without.
     ShaderKernels::DepthKernels{tile_kernels<S, DepthMode::stencil, false>(),
                                 tile_kernels<S, DepthMode::stencil, false>()}},
    {{{multisample_tile_kernels<S, DepthMode::none, false>(), {}},
      {multisample_tile_kernels<S, DepthMode::any, false>(),
       multisample_tile_kernels<S, DepthMode::any, true>()}}},
};

}  // namespace TESSERA_KERNEL_NAMESPACE
}  // namespace tessera::detail
