// The main pass's shaders (tools/render/scene_shaders.h), with replay kernels for every ISA.
#pragma once

#include "lane_replay.h"
#include "render/scene_shaders.h"

TESSERA_DECLARE_REPLAY_KERNELS(tessera::render::UnlitShader<false>)
TESSERA_DECLARE_REPLAY_KERNELS(tessera::render::UnlitShader<true>)
TESSERA_DECLARE_REPLAY_KERNELS(tessera::render::NormalShader)
TESSERA_DECLARE_REPLAY_KERNELS(tessera::render::DepthShader)
TESSERA_DECLARE_REPLAY_KERNELS(tessera::render::LitShader<false, false>)
TESSERA_DECLARE_REPLAY_KERNELS(tessera::render::LitShader<false, true>)
TESSERA_DECLARE_REPLAY_KERNELS(tessera::render::LitShader<true, false>)
TESSERA_DECLARE_REPLAY_KERNELS(tessera::render::LitShader<true, true>)
