// The stage benchmarks' shader kernels, compiled once per ISA by tessera_add_shaders.
#include "stage_shader.h"

TESSERA_DEFINE_SHADER_KERNELS(tessera::bench::StageShader)
