# The fuzz targets: the scene loaders (glTF, OBJ/MTL), the image loader, the PNG writer's deflate
# encoder and the pipeline (fast against reference).
#
# Every build replays the committed inputs: each target is also linked with replay_main.cpp as
# replay_<target>, and the test suite runs it on fuzz/corpus/<target>/ and on every file of
# fuzz/regressions/<target>/, each with a fixed number of seeded variants (label "fuzz"); with
# TESSERA_MEMCHECK, under valgrind memcheck too (label "memcheck"). Nothing in these depends on
# time or coverage: the same commit runs the same inputs on every machine. With TESSERA_BUILD_FUZZERS (clang; scripts/fuzz.sh configures it: the
# libraries compiled with -fsanitize=fuzzer-no-link,address,undefined) the targets are also
# linked with libFuzzer as <target>.
# Seeded variants per committed input: 5-20 s per target under ASan on the project's machine.
set(TESSERA_FUZZ_TARGETS fuzz_pipeline)
set(TESSERA_FUZZ_LIBS_fuzz_pipeline tessera)
set(TESSERA_FUZZ_VARIANTS_fuzz_pipeline 400)
if(TESSERA_HAVE_IO)
  list(APPEND TESSERA_FUZZ_TARGETS fuzz_image)
  set(TESSERA_FUZZ_LIBS_fuzz_image tessera_io)
  set(TESSERA_FUZZ_VARIANTS_fuzz_image 1000)
  list(APPEND TESSERA_FUZZ_TARGETS fuzz_deflate)
  set(TESSERA_FUZZ_LIBS_fuzz_deflate tessera_io ${ZLIB_LIBRARY})
  set(TESSERA_FUZZ_VARIANTS_fuzz_deflate 3000)
endif()
if(TARGET tessera_scene_render)
  list(APPEND TESSERA_FUZZ_TARGETS fuzz_gltf fuzz_obj)
  set(TESSERA_FUZZ_LIBS_fuzz_gltf tessera_scene_render)
  set(TESSERA_FUZZ_LIBS_fuzz_obj tessera_scene_render)
  set(TESSERA_FUZZ_VARIANTS_fuzz_gltf 800)
  set(TESSERA_FUZZ_VARIANTS_fuzz_obj 1000)
else()
  message(STATUS "fuzz_gltf and fuzz_obj need the tools (TESSERA_BUILD_TOOLS, libtinygltf-dev, "
                 "libtinyobjloader-dev, libspng-dev, libturbojpeg0-dev); not built")
endif()

# FuzzedDataProvider.h comes with clang; g++ builds see it through a folder of its own (clang's
# include folder also holds clang's intrinsics headers, which must not shadow g++'s).
find_file(TESSERA_FUZZED_DATA_PROVIDER fuzzer/FuzzedDataProvider.h
          PATHS /usr/lib/llvm-14/lib/clang/14.0.6/include /usr/lib/llvm-14/lib/clang/14/include
          NO_DEFAULT_PATH)
set(fdp_dir ${CMAKE_CURRENT_BINARY_DIR}/fdp)
if(TESSERA_FUZZED_DATA_PROVIDER)
  file(MAKE_DIRECTORY ${fdp_dir}/fuzzer)
  file(CREATE_LINK ${TESSERA_FUZZED_DATA_PROVIDER} ${fdp_dir}/fuzzer/FuzzedDataProvider.h SYMBOLIC)
elseif(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(STATUS "FuzzedDataProvider.h (clang-14) not found: fuzz_pipeline is not replayed")
  list(REMOVE_ITEM TESSERA_FUZZ_TARGETS fuzz_pipeline)
endif()

find_program(TESSERA_VALGRIND valgrind)
option(TESSERA_MEMCHECK "Replay the image and scene fuzz inputs under valgrind memcheck" OFF)
if(TESSERA_MEMCHECK AND NOT TESSERA_VALGRIND)
  message(FATAL_ERROR "TESSERA_MEMCHECK needs valgrind (apt-get install valgrind)")
endif()
if(TESSERA_MEMCHECK AND TESSERA_SIMD_WIDTH EQUAL 16)
  message(FATAL_ERROR "TESSERA_MEMCHECK: valgrind 3.19 cannot run AVX-512 code; configure "
                      "with -DTESSERA_SIMD=scalar, sse4 or avx2")
endif()

set(TESSERA_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
if(TESSERA_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TESSERA_BUILD_FUZZERS needs clang for libFuzzer (CXX=clang++-14)")
endif()

# With libFuzzer, the target's source is compiled once (with the coverage instrumentation
# libFuzzer needs, which the replay program carries harmlessly) and linked into both programs:
# fuzz_pipeline.cpp alone takes 20 s to compile under ASan.
set(TESSERA_FUZZ_COMPILE_FLAGS -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
foreach(name IN LISTS TESSERA_FUZZ_TARGETS)
  set(libs ${TESSERA_FUZZ_LIBS_${name}} tessera_native)  # shaders on the build machine's lanes
  add_library(${name}_target OBJECT ${name}.cpp)
  target_link_libraries(${name}_target PRIVATE ${libs})
  # src/ for fuzz_deflate, which drives an encoder inside tessera_io.
  target_include_directories(${name}_target PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${fdp_dir}
                             ${PROJECT_SOURCE_DIR}/src ${ZLIB_INCLUDE_DIR})
  target_compile_options(${name}_target PRIVATE ${TESSERA_WARNINGS})
  add_executable(replay_${name} $<TARGET_OBJECTS:${name}_target> replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE ${libs})
  target_compile_options(replay_${name} PRIVATE ${TESSERA_WARNINGS})

  if(TESSERA_BUILD_FUZZERS)
    target_compile_options(${name}_target PRIVATE ${TESSERA_FUZZ_COMPILE_FLAGS})
    target_link_options(replay_${name} PRIVATE -fsanitize=address,undefined)
    add_executable(${name} $<TARGET_OBJECTS:${name}_target>)
    target_link_libraries(${name} PRIVATE ${libs})
    target_link_options(${name} PRIVATE ${TESSERA_FUZZ_FLAGS})
  endif()

  if(TESSERA_BUILD_TESTS)
    file(GLOB regressions CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${regressions})
    # The targets' scratch files go to a folder of the build's, never elsewhere.
    set(scratch ${CMAKE_CURRENT_BINARY_DIR}/tmp/${name})
    file(MAKE_DIRECTORY ${scratch} ${scratch}-memcheck)
    add_test(NAME fuzz_replay.${name}
             COMMAND replay_${name} --seed 1 --mutations ${TESSERA_FUZZ_VARIANTS_${name}} ${inputs})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS fuzz TIMEOUT 600
                         ENVIRONMENT "TMPDIR=${scratch}")
    if(TESSERA_MEMCHECK AND NOT name STREQUAL "fuzz_pipeline")
      add_test(NAME memcheck.${name}
               COMMAND ${TESSERA_VALGRIND} --tool=memcheck --error-exitcode=99 --track-origins=yes
                       --leak-check=no --quiet $<TARGET_FILE:replay_${name}> --seed 1
                       --mutations 200 ${inputs})
      set_tests_properties(memcheck.${name} PROPERTIES LABELS memcheck TIMEOUT 1200
                           ENVIRONMENT "TMPDIR=${scratch}-memcheck")
    endif()
  endif()
endforeach()
