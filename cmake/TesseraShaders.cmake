# tessera_add_shaders(<target> <source>... [LINK_LIBRARIES <library>...]): compiles the sources, which define shader kernels with
# TESSERA_DEFINE_SHADER_KERNELS (tessera/isa_kernels.h), once per instruction set (scalar, SSE4.1,
# AVX2+FMA, AVX-512F) and adds the objects to <target>, so that Pipeline::draw can run those
# shaders with the widest lanes the CPU has.
#
# The objects are added in that order, scalar first, and that order is what keeps the binary
# running on every CPU: an inline function (of the shader, the standard library, the math types)
# that several of them compile is kept by the linker from the first object that has it, which is
# the scalar one, or for what only wide kernels use, the narrowest of them. The sources must
# therefore hold kernels only: what else they define is compiled four times. LINK_LIBRARIES are
# what the sources need to compile (their include directories and definitions), as for <target>.
#
# TESSERA_SHADER_ISAS (default all four) narrows the instruction sets compiled, for builds that
# test something other than speed (the sanitizer and valgrind builds: each shader file compiled
# four times is a large part of their build). It must hold scalar. An instruction set left out
# runs the kernels of the widest one kept below it: its entry (IsaKernels<S>::lanes4() and so on)
# is defined by that one's object (TESSERA_KERNELS_ALSO_FOR_LANES<n>, isa_kernels.h).
set(TESSERA_SHADER_ISAS "scalar;sse4;avx2;avx512" CACHE STRING
    "Instruction sets tessera_add_shaders compiles shader kernels for (a subset with scalar)")
set(TESSERA_ISA_FLAGS_scalar "")
set(TESSERA_ISA_FLAGS_sse4 -msse4.1)
set(TESSERA_ISA_FLAGS_avx2 -msse4.1 -mavx2 -mfma)
set(TESSERA_ISA_FLAGS_avx512 -msse4.1 -mavx2 -mfma -mavx512f)
set(_tessera_lanes_sse4 4)
set(_tessera_lanes_avx2 8)
set(_tessera_lanes_avx512 16)

function(tessera_add_shaders target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LINK_LIBRARIES")
  set(ARGN ${arg_UNPARSED_ARGUMENTS})
  if(NOT ARGN)
    message(FATAL_ERROR "tessera_add_shaders(${target}): no sources")
  endif()
  if(TARGET tessera::tessera)
    set(_tessera tessera::tessera)
  else()
    set(_tessera tessera)
  endif()
  if(NOT "scalar" IN_LIST TESSERA_SHADER_ISAS)
    message(FATAL_ERROR "TESSERA_SHADER_ISAS (${TESSERA_SHADER_ISAS}) must hold scalar")
  endif()
  set(_kept scalar)
  foreach(isa IN ITEMS sse4 avx2 avx512)
    if(isa IN_LIST TESSERA_SHADER_ISAS)
      set(_kept ${isa})
    else()
      # The widest kept ISA below this one also defines this one's entry.
      list(APPEND _also_${_kept} TESSERA_KERNELS_ALSO_FOR_LANES${_tessera_lanes_${isa}})
    endif()
  endforeach()
  foreach(isa IN ITEMS scalar sse4 avx2 avx512)
    if(NOT isa IN_LIST TESSERA_SHADER_ISAS)
      continue()
    endif()
    set(kernels ${target}_kernels_${isa})
    add_library(${kernels} OBJECT ${ARGN})
    target_link_libraries(${kernels} PRIVATE ${_tessera} ${arg_LINK_LIBRARIES})
    get_target_property(_includes ${target} INCLUDE_DIRECTORIES)
    if(_includes)
      target_include_directories(${kernels} PRIVATE ${_includes})
    endif()
    target_compile_options(${kernels} PRIVATE ${TESSERA_ISA_FLAGS_${isa}})
    target_compile_definitions(${kernels} PRIVATE ${_also_${isa}})
    set_target_properties(${kernels} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:${kernels}>)
  endforeach()
endfunction()
