// SceneShader's kernels, compiled once per ISA by tessera_add_shaders (tests/CMakeLists.txt):
// kernels only, as that function asks. Not in the folder test_pipeline globs: not compiled at
// the tests' own ISA as well.
#include "pipeline/scenes.h"

TESSERA_DEFINE_SHADER_KERNELS(tessera::test::SceneShader)
