cmake_minimum_required(VERSION 3.25)
project(tessera VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TESSERA_BUILD_TESTS "Build the unit tests" ON)
option(TESSERA_BUILD_TOOLS "Build tessera-render and the other tools (needs tessera::io)" ON)
option(TESSERA_WERROR "Treat warnings as errors" OFF)
option(TESSERA_LARGE_PAGES "Map images of 2 MiB and more in 2 MiB pages (Linux; off for valgrind)" ON)

include(cmake/TesseraSimd.cmake)  # sets TESSERA_SIMD_FLAGS and TESSERA_SIMD_WIDTH
include(cmake/TesseraShaders.cmake)  # tessera_add_shaders
include(GNUInstallDirs)

set(TESSERA_WARNINGS -Wall -Wextra)
# GCC 12 at -O3 warns of overlapping copies inside std::string's own concatenation (GCC bug
# 105329, a false positive): off there, so that a Release build with TESSERA_WERROR builds.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND TESSERA_WARNINGS -Wno-restrict)
endif()
if(TESSERA_WERROR)
  list(APPEND TESSERA_WARNINGS -Werror)
endif()

# The core library: standard C++ only, built for baseline x86-64. Its kernels are compiled for
# every ISA (the rasterizer_<isa>.cpp files switch the compiler's target themselves) and chosen
# when a Pipeline is created, so one build runs on any x86-64 CPU with the widest lanes it has.
add_library(tessera STATIC
  src/status.cpp
  src/simd/cpu_isa.cpp
  src/math/mat4.cpp
  src/image/image.cpp
  src/image/large_pages.cpp
  src/texture/texture.cpp
  src/texture/wide_texture_sampling.cpp
  src/draw/validate_draw.cpp
  src/geometry/clip.cpp
  src/geometry/triangle_setup.cpp
  src/geometry/primitive_setup.cpp
  src/geometry/line_setup.cpp
  src/threads/thread_pool.cpp
  src/bin/binner.cpp
  src/raster/rasterizer_scalar.cpp
  src/raster/rasterizer_sse4.cpp
  src/raster/rasterizer_avx2.cpp
  src/raster/rasterizer_avx512.cpp
  src/pipeline/pipeline_context.cpp
  src/pipeline/memory_plan.cpp
  src/pipeline/draw_loop.cpp
  src/pipeline/overlapped_batches.cpp
  src/pipeline/clear_target.cpp
  src/pipeline/resolve_image.cpp
  src/pipeline/pipeline.cpp
  src/pipeline/submission.cpp
  src/pipeline/work_in_flight.cpp
)
add_library(tessera::tessera ALIAS tessera)
target_include_directories(tessera PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Contraction of a*b+c into FMA is off, for users' shaders too, so that every width and the
# reference pipeline round identically.
target_compile_options(tessera PUBLIC -ffp-contract=off PRIVATE ${TESSERA_WARNINGS})
target_compile_features(tessera PUBLIC cxx_std_20)
if(NOT TESSERA_LARGE_PAGES)
  target_compile_definitions(tessera PRIVATE TESSERA_NO_LARGE_PAGES)
endif()
set_target_properties(tessera PROPERTIES POSITION_INDEPENDENT_CODE ON)
find_package(Threads REQUIRED)
target_link_libraries(tessera PUBLIC Threads::Threads)

# Image files (PNG/JPEG in, PNG out): a separate library so that the core depends on nothing but
# the standard library. Decoders made for untrusted input, from Debian: libspng (PNG in and out)
# and libjpeg-turbo (JPEG in); docs/reliability.md says why these.
find_library(SPNG_LIBRARY NAMES spng)
find_path(SPNG_INCLUDE_DIR NAMES spng.h)
find_library(JPEG_TURBO_LIBRARY NAMES jpeg)
find_path(JPEG_TURBO_INCLUDE_DIR NAMES jpeglib.h)
# PNG out: zlib (which libspng-dev brings), deflating strips on several threads.
find_library(ZLIB_LIBRARY NAMES z)
find_path(ZLIB_INCLUDE_DIR NAMES zlib.h)
if(SPNG_LIBRARY AND SPNG_INCLUDE_DIR AND JPEG_TURBO_LIBRARY AND JPEG_TURBO_INCLUDE_DIR AND
   ZLIB_LIBRARY AND ZLIB_INCLUDE_DIR)
  add_library(tessera_io STATIC src/io/files.cpp src/io/image_io.cpp src/io/png_codec.cpp
              src/io/png_writer.cpp src/io/deflate_encoder.cpp src/io/huffman_code.cpp
              src/io/jpeg_codec.cpp)
  add_library(tessera::io ALIAS tessera_io)
  target_link_libraries(tessera_io PUBLIC tessera PRIVATE ${SPNG_LIBRARY} ${JPEG_TURBO_LIBRARY}
                        ${ZLIB_LIBRARY})
  target_include_directories(tessera_io PRIVATE ${SPNG_INCLUDE_DIR} ${JPEG_TURBO_INCLUDE_DIR}
                             ${ZLIB_INCLUDE_DIR})
  target_compile_options(tessera_io PRIVATE ${TESSERA_WARNINGS})
  set_target_properties(tessera_io PROPERTIES EXPORT_NAME io)
  set(TESSERA_HAVE_IO ON)
else()
  message(WARNING "libspng-dev or libjpeg62-turbo-dev not found: image loading/saving and the "
                  "tools are not built (apt-get install libspng-dev libjpeg62-turbo-dev)")
  set(TESSERA_HAVE_IO OFF)
endif()

if(TESSERA_BUILD_TOOLS AND TESSERA_HAVE_IO)
  add_subdirectory(tools)
endif()

if(TESSERA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Installation: find_package(tessera) gives tessera::tessera (and tessera::io when built).
set(TESSERA_INSTALL_TARGETS tessera)
if(TESSERA_HAVE_IO)
  list(APPEND TESSERA_INSTALL_TARGETS tessera_io)
endif()
install(TARGETS ${TESSERA_INSTALL_TARGETS} EXPORT tesseraTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tessera DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT tesseraTargets NAMESPACE tessera:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/tesseraConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tesseraConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tesseraConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tesseraConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tesseraConfigVersion.cmake cmake/TesseraShaders.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tessera)

# The fuzz targets (fuzz/README.md): replayed on their committed inputs by the test suite in
# every build; as libFuzzer binaries (clang only, scripts/fuzz.sh) with TESSERA_BUILD_FUZZERS.
option(TESSERA_BUILD_FUZZERS "Build the libFuzzer targets (clang, needs the tools)" OFF)
if(TESSERA_BUILD_FUZZERS OR TESSERA_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()

option(TESSERA_BUILD_BENCHMARKS "Build the benchmarks (needs libbenchmark-dev)" OFF)
if(TESSERA_BUILD_BENCHMARKS AND TARGET tessera_scene_render)
  add_subdirectory(bench)
endif()
