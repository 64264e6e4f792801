// The render contract's shaders' kernels, compiled once per ISA by tessera_add_shaders
// (tools/render/CMakeLists.txt): kernels only, as that function asks. This file: the shadow
// pass's and the unlit, normal and depth views'.
#include "render/scene_shaders.h"

TESSERA_SCENE_SHADOW_SHADERS(TESSERA_DEFINE_SHADER_KERNELS)
TESSERA_SCENE_VIEW_SHADERS(TESSERA_DEFINE_SHADER_KERNELS)
