// Everything a Tessera user includes.
#pragma once

#include "tessera/draw.h"
#include "tessera/image.h"
#include "tessera/math/mat4.h"
#include "tessera/math/vec.h"
#include "tessera/pipeline.h"
#include "tessera/reference.h"
#include "tessera/shader.h"
#include "tessera/simd/lanes.h"
#include "tessera/status.h"
#include "tessera/texture.h"
