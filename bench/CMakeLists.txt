find_package(benchmark REQUIRED)

add_executable(tessera_bench pipeline_bench.cpp stage_bench.cpp stage_micro_bench.cpp
                             texture_bench.cpp)
target_link_libraries(tessera_bench PRIVATE tessera_scene_render tessera_native
                      benchmark::benchmark_main)
# stage_micro_bench drives the library's internal stages one at a time.
target_include_directories(tessera_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(tessera_bench PRIVATE ${TESSERA_WARNINGS})
# The stage benchmarks' shader, for every ISA: each stage is timed at each lane width.
tessera_add_shaders(tessera_bench stage_kernels.cpp)

# Peak memory of one very long draw: internal buffers are bounded by the batch, not the draw.
add_executable(tessera_memory_bench memory_bench.cpp)
target_link_libraries(tessera_memory_bench PRIVATE tessera tessera_native)
target_compile_options(tessera_memory_bench PRIVATE ${TESSERA_WARNINGS})

add_subdirectory(gl_peer)
add_subdirectory(scenes)
add_subdirectory(shading_limit)
