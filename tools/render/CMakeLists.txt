# The render contract's frame: cameras, shading modes and the shadow pass over a Scene.
add_library(tessera_scene_render STATIC
  camera.cpp
  draw_batches.cpp
  scene_renderer.cpp)
target_link_libraries(tessera_scene_render PUBLIC tessera_scene)
target_include_directories(tessera_scene_render PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_compile_options(tessera_scene_render PRIVATE ${TESSERA_WARNINGS})
# The shaders' kernels for every ISA, after the renderer's own objects (see TesseraShaders.cmake).
tessera_add_shaders(tessera_scene_render scene_kernels_view.cpp scene_kernels_lit.cpp
                    scene_kernels_lit_textured.cpp LINK_LIBRARIES tessera_scene)
foreach(isa IN LISTS TESSERA_SHADER_ISAS)
  target_include_directories(tessera_scene_render_kernels_${isa} PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_compile_options(tessera_scene_render_kernels_${isa} PRIVATE ${TESSERA_WARNINGS})
endforeach()
