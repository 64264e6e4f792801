# tessera-shading-limit: the fragment stage's time on a frame next to its shader's alone, run on
# the frame's visible pixels in a bare loop (issue 13's yardstick).
add_executable(tessera-shading-limit main.cpp)
target_link_libraries(tessera-shading-limit PRIVATE tessera_scene_render)
target_compile_options(tessera-shading-limit PRIVATE ${TESSERA_WARNINGS})
# The loop at every lane width, after main.cpp's objects (see TesseraShaders.cmake).
tessera_add_shaders(tessera-shading-limit replay_kernels.cpp LINK_LIBRARIES tessera_scene_render)
foreach(isa IN LISTS TESSERA_SHADER_ISAS)
  target_compile_options(tessera-shading-limit_kernels_${isa} PRIVATE ${TESSERA_WARNINGS})
endforeach()
