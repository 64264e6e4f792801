# libFuzzer targets: the scene loaders (glTF, OBJ/MTL), the image loader and the pipeline
# (fast against reference). scripts/fuzz.sh configures the build: clang, the libraries compiled
# with -fsanitize=fuzzer-no-link,address,undefined, the targets linked here with libFuzzer.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TESSERA_BUILD_FUZZERS needs clang for libFuzzer (CXX=clang++-14)")
endif()

set(TESSERA_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)

function(tessera_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${TESSERA_FUZZ_FLAGS} ${TESSERA_WARNINGS})
  target_link_options(${name} PRIVATE ${TESSERA_FUZZ_FLAGS})
endfunction()

tessera_fuzz_target(fuzz_pipeline tessera)
if(TESSERA_HAVE_IO)
  tessera_fuzz_target(fuzz_image tessera_io)
endif()
if(TARGET tessera_scene_render)
  tessera_fuzz_target(fuzz_gltf tessera_scene_render)
  tessera_fuzz_target(fuzz_obj tessera_scene_render)
else()
  message(WARNING "fuzz_gltf and fuzz_obj need the tools (TESSERA_BUILD_TOOLS, libtinygltf-dev, "
                  "libtinyobjloader-dev, libstb-dev); not built")
endif()
