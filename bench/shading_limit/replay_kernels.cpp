// The replay loops of the main pass's shaders, compiled once per ISA by tessera_add_shaders.
#include "replay_shaders.h"

TESSERA_DEFINE_REPLAY_KERNELS(tessera::render::UnlitShader<false>)
TESSERA_DEFINE_REPLAY_KERNELS(tessera::render::UnlitShader<true>)
TESSERA_DEFINE_REPLAY_KERNELS(tessera::render::NormalShader)
TESSERA_DEFINE_REPLAY_KERNELS(tessera::render::DepthShader)
TESSERA_DEFINE_REPLAY_KERNELS(tessera::render::LitShader<false, false>)
TESSERA_DEFINE_REPLAY_KERNELS(tessera::render::LitShader<false, true>)
TESSERA_DEFINE_REPLAY_KERNELS(tessera::render::LitShader<true, false>)
TESSERA_DEFINE_REPLAY_KERNELS(tessera::render::LitShader<true, true>)
