// The replay loops of the main pass's shaders, compiled once per ISA by tessera_add_shaders.
#include "replay_shaders.h"

TESSERA_SCENE_MAIN_SHADERS(TESSERA_DEFINE_REPLAY_KERNELS)
