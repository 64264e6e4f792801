// The render contract's shaders' kernels, compiled once per ISA by tessera_add_shaders
// (tools/render/CMakeLists.txt): kernels only, as that function asks.
#include "render/scene_shaders.h"

TESSERA_DEFINE_SHADER_KERNELS(tessera::render::DepthOnlyShader)
TESSERA_DEFINE_SHADER_KERNELS(tessera::render::UnlitShader<false>)
TESSERA_DEFINE_SHADER_KERNELS(tessera::render::UnlitShader<true>)
TESSERA_DEFINE_SHADER_KERNELS(tessera::render::NormalShader)
TESSERA_DEFINE_SHADER_KERNELS(tessera::render::DepthShader)
TESSERA_DEFINE_SHADER_KERNELS(tessera::render::LitShader<false, false>)
TESSERA_DEFINE_SHADER_KERNELS(tessera::render::LitShader<false, true>)
TESSERA_DEFINE_SHADER_KERNELS(tessera::render::LitShader<true, false>)
TESSERA_DEFINE_SHADER_KERNELS(tessera::render::LitShader<true, true>)
