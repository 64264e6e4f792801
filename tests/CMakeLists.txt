# One test executable per module folder; every *.cpp in the folder belongs to it, so adding a
# test is adding a file.
find_package(GTest REQUIRED)
include(GoogleTest)

# Every test carries one label of the loop it belongs to (scripts/test.sh runs them by label):
#   unit      one stage or module against its definition, in milliseconds
#   property  the fast pipeline against the reference on generated scenes (pipeline/)
#   cli       the tools run as a user runs them (tools/)
#   fuzz      fuzz/CMakeLists.txt: every fuzz target's corpus and regressions replayed
#   slow      whole-program checks that take seconds: installing, qemu
# Test folders not built at all: the ThreadSanitizer run (scripts/tsan.sh) leaves out those whose
# code starts no thread, which ASan and the plain suite cover.
set(TESSERA_SKIP_TEST_MODULES "" CACHE STRING "test folders (tests/<name>) not to build")
# GoogleTest's and the standard library's headers, parsed once per build instead of once per test
# file (a quarter of a test file's compile time, and the tests are most of a build's). The first
# module built makes the header; the others reuse it, as they compile with the same flags. Not
# Tessera's own headers: GCC 12 then reports its own intrinsics headers' self-initialisations.
# GCC 12 also loses track, through a precompiled header, of which inlined code came from a system
# header, and reports its known false -Warray-bounds and -Wstringop-overflow in std::string's
# operator+, and at -O3 a false -Wstringop-overread in std::vector::insert of an initializer
# list (AddressSanitizer checks the tests' bounds for real).
set(tessera_test_pch "")
set(tessera_test_warnings ${TESSERA_WARNINGS})
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND tessera_test_warnings -Wno-array-bounds -Wno-stringop-overflow -Wno-stringop-overread)
endif()
function(tessera_test_module module label)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources OR module IN_LIST TESSERA_SKIP_TEST_MODULES)
    return()
  endif()
  add_executable(test_${module} ${sources})
  # Compiled for the build machine's ISA (TESSERA_SIMD), so the tests' own shaders run on its lanes.
  target_link_libraries(test_${module} PRIVATE tessera tessera_native GTest::gtest_main ${ARGN})
  target_include_directories(test_${module} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(test_${module} PRIVATE ${tessera_test_warnings})
  target_compile_definitions(test_${module} PRIVATE TESSERA_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
                             TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT tessera_test_pch)
    target_precompile_headers(test_${module} PRIVATE <gtest/gtest.h> <algorithm> <array> <cmath>
                              <cstdint> <cstring> <filesystem> <fstream> <random> <string> <vector>)
    set(tessera_test_pch test_${module} PARENT_SCOPE)
  else()
    target_precompile_headers(test_${module} REUSE_FROM ${tessera_test_pch})
  endif()
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 240 LABELS ${label})
endfunction()

foreach(module simd math image texture geometry bin fragment threads reference)
  tessera_test_module(${module} unit)
endforeach()
tessera_test_module(pipeline property)
if(TARGET test_pipeline)
  # The shader most of its files draw with: its kernels once, for every ISA (scenes.h).
  tessera_add_shaders(test_pipeline pipeline/kernels/scene_shader_kernels.cpp
                      LINK_LIBRARIES GTest::gtest)
  foreach(isa IN LISTS TESSERA_SHADER_ISAS)
    target_compile_options(test_pipeline_kernels_${isa} PRIVATE ${tessera_test_warnings})
  endforeach()
endif()
if(TESSERA_HAVE_IO)
  # The tests make their JPEG inputs with libjpeg-turbo's encoder (io/jpeg_writer.h) and their
  # PNG inputs with zlib (io/png_writer.h); the library itself writes PNG only.
  find_library(TURBOJPEG_LIBRARY NAMES turbojpeg REQUIRED)
  find_library(ZLIB_LIBRARY NAMES z REQUIRED)
  tessera_test_module(io unit tessera_io ${TURBOJPEG_LIBRARY} ${ZLIB_LIBRARY})
  if(TESSERA_MEMCHECK)  # scripts/memcheck.sh; fuzz/CMakeLists.txt has the fuzz inputs' twins
    find_program(TESSERA_VALGRIND valgrind REQUIRED)
    add_test(NAME memcheck.test_io
             COMMAND ${TESSERA_VALGRIND} --tool=memcheck --error-exitcode=99 --track-origins=yes
                     --leak-check=no --quiet $<TARGET_FILE:test_io>)
    set_tests_properties(memcheck.test_io PROPERTIES LABELS memcheck TIMEOUT 1200)
  endif()
endif()
if(TARGET tessera-render)
  tessera_test_module(tools cli tessera_io ${ZLIB_LIBRARY})
  tessera_test_module(scene unit tessera_scene ${TURBOJPEG_LIBRARY} ${ZLIB_LIBRARY})
  tessera_test_module(render unit tessera_scene_render)
endif()
if(TARGET tessera_view_core)
  tessera_test_module(view unit tessera_view_core)
endif()

# find_package(tessera) from an installed copy, as another project would use it.
if(TESSERA_HAVE_IO)
  add_test(NAME install.find_package_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.sh
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_test
            "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}" "${CMAKE_CXX_COMPILER}")
  set_tests_properties(install.find_package_consumer PROPERTIES TIMEOUT 240 LABELS slow)
endif()

# One tessera-render for every x86-64: the binary built here, run under qemu as a CPU without AVX
# (Nehalem) and one without SSE4.1 (qemu64), uses the sse4 and scalar kernels and draws the same
# picture as on this CPU. Not in sanitizer builds: their runtimes need more address space than
# qemu's user-mode emulation gives.
if(TARGET tessera-render AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME isa.one_binary_for_every_cpu
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/isa/run_qemu_test.sh $<TARGET_FILE:tessera-render>
            ${CMAKE_CURRENT_BINARY_DIR}/isa_test)
  set_tests_properties(isa.one_binary_for_every_cpu PROPERTIES LABELS slow TIMEOUT 600)
endif()

if(TARGET test_tools)
  # The tools' operator new, tested here as the tools use it (large_page_new_test.cpp).
  target_link_libraries(test_tools PRIVATE tessera_large_page_new)
  target_compile_definitions(test_tools PRIVATE TESSERA_RENDER_PATH="$<TARGET_FILE:tessera-render>")
  add_dependencies(test_tools tessera-render)
endif()
if(TARGET test_tools AND TARGET tessera-view)
  target_compile_definitions(test_tools PRIVATE TESSERA_VIEW_PATH="$<TARGET_FILE:tessera-view>")
  add_dependencies(test_tools tessera-view)
endif()
