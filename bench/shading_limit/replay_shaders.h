// The main pass's shaders (tools/render/scene_shaders.h), with replay kernels for every ISA.
#pragma once

#include "lane_replay.h"
#include "render/scene_shaders.h"

TESSERA_SCENE_MAIN_SHADERS(TESSERA_DECLARE_REPLAY_KERNELS)
