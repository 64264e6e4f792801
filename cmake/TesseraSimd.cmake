# -DTESSERA_SIMD=auto|scalar|sse4|avx2|avx512 chooses the instructions the tests, benchmarks and
# fuzz targets are compiled for (their shaders run on those lanes); auto picks the best the build
# machine's CPU supports. The library and the tools do not depend on it: they are built for
# baseline x86-64 and choose their kernels at run time. Targets opt in by linking
# tessera_native.
set(TESSERA_SIMD "auto" CACHE STRING "SIMD level: auto, scalar, sse4, avx2 or avx512")
set_property(CACHE TESSERA_SIMD PROPERTY STRINGS auto scalar sse4 avx2 avx512)

set(_tessera_simd "${TESSERA_SIMD}")
if(_tessera_simd STREQUAL "auto")
  set(_probe "${CMAKE_CURRENT_BINARY_DIR}/tessera_cpu_probe.cpp")
  file(WRITE "${_probe}" "
#include <cstdio>
int main() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports(\"avx512f\") && __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\")) std::puts(\"avx512\");
  else if (__builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\")) std::puts(\"avx2\");
  else if (__builtin_cpu_supports(\"sse4.1\")) std::puts(\"sse4\");
  else std::puts(\"scalar\");
}")
  try_run(_run_result _compile_result "${CMAKE_CURRENT_BINARY_DIR}/tessera_cpu_probe" "${_probe}"
          RUN_OUTPUT_VARIABLE _probe_out)
  if(_compile_result AND _run_result EQUAL 0)
    string(STRIP "${_probe_out}" _tessera_simd)
  else()
    set(_tessera_simd "scalar")
  endif()
endif()

if(_tessera_simd STREQUAL "scalar")
  set(TESSERA_SIMD_WIDTH 1)
  set(TESSERA_SIMD_FLAGS "")
elseif(_tessera_simd STREQUAL "sse4")
  set(TESSERA_SIMD_WIDTH 4)
  set(TESSERA_SIMD_FLAGS -msse4.1)
elseif(_tessera_simd STREQUAL "avx2")
  set(TESSERA_SIMD_WIDTH 8)
  set(TESSERA_SIMD_FLAGS -msse4.1 -mavx2 -mfma)
elseif(_tessera_simd STREQUAL "avx512")
  set(TESSERA_SIMD_WIDTH 16)
  set(TESSERA_SIMD_FLAGS -msse4.1 -mavx2 -mfma -mavx512f)
else()
  message(FATAL_ERROR "TESSERA_SIMD must be auto, scalar, sse4, avx2 or avx512 (got '${TESSERA_SIMD}')")
endif()
message(STATUS "Tessera SIMD of the tests: ${_tessera_simd} (${TESSERA_SIMD_WIDTH} lanes)")
add_library(tessera_native INTERFACE)
target_compile_options(tessera_native INTERFACE ${TESSERA_SIMD_FLAGS})
