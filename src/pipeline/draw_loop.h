// One draw through the fast pipeline, whatever the shader: batches, and per batch the three
// phases with a barrier between them (vertex stage + binning, rasterization, fragment stage).
#pragma once

#include <cstddef>

#include "pipeline/pipeline_context.h"
#include "tessera/kernel/shader_kernels.h"
#include "tessera/status.h"

namespace tessera::detail {

// The shader is run through `kernels`; `vertices` is the draw's array of its Vertex type.
Result<DrawStats> run_draw(PipelineContext& context, const ShaderKernels& kernels,
                           const void* shader, const void* vertices, size_t vertex_count,
                           const Indices& indices, const DrawState& state,
                           const Framebuffer& target);

// The vertex stage and binning of one worker's slice [begin, end) of the batch's triangles,
// timed into the worker's vertex_ms and binning_ms.
void vertex_and_bin(const ShaderKernels& kernels, const void* shader, const void* vertices,
                    const Indices& indices, size_t begin, size_t end, const DrawState& state,
                    const TargetShape& shape, WorkerState& worker, TileGrid& grid);

// The fragment kernel for the draw's state: depth mode (none without a depth target or for
// `always` without writes, less on its own, any other function through DepthTest's masks) and
// the depth and colour writes.
ShaderKernels::TileKernel choose_tile_kernel(const ShaderKernels& kernels, const DrawState& state,
                                             const Framebuffer& target);

}  // namespace tessera::detail
