// The render contract's shaders' kernels, compiled once per ISA by tessera_add_shaders
// (tools/render/CMakeLists.txt): kernels only, as that function asks. This file: lit shading,
// textured and shadowed, and with alpha.
#include "render/scene_shaders.h"

TESSERA_SCENE_LIT_TEXTURED_SHADERS(TESSERA_DEFINE_SHADER_KERNELS)
