# tessera-bench-scene: writes the benchmark scenes (small triangles, fill, the triangle-count
# scaling series) as .glb files with an explicit camera, so that tessera-render and
# tessera-gl-render draw exactly the same view.
add_executable(tessera-bench-scene make_bench_scene.cpp)
target_link_libraries(tessera-bench-scene PRIVATE tessera_scene_render)
target_compile_options(tessera-bench-scene PRIVATE ${TESSERA_WARNINGS})
