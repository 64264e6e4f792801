# tessera-gl-render: tessera-render's frame in OpenGL 3.3 core on Mesa's llvmpipe (EGL, no
# window), for comparing frame times and images; tessera-compare-images compares two PNGs.
# Built only when GL and EGL are found (apt-get install libgl-dev libegl-dev libegl-mesa0
# libgl1-mesa-dri).
set(TESSERA_RENDER_DIR ${PROJECT_SOURCE_DIR}/tools/tessera-render)

add_executable(tessera-compare-images compare_images.cpp)
target_link_libraries(tessera-compare-images PRIVATE tessera_io tessera_scene)
target_compile_options(tessera-compare-images PRIVATE ${TESSERA_WARNINGS})

find_package(OpenGL COMPONENTS OpenGL EGL)
if(NOT OpenGL_OpenGL_FOUND OR NOT OpenGL_EGL_FOUND)
  message(WARNING "OpenGL or EGL not found: tessera-gl-render is not built "
                  "(apt-get install libgl-dev libegl-dev libegl-mesa0 libgl1-mesa-dri)")
  return()
endif()

add_executable(tessera-gl-render
  main.cpp
  gl_context.cpp
  gl_frame.cpp
  gl_shaders.cpp)
# GL 3.3 entry points straight from glvnd's libOpenGL (it exports the whole core API).
target_compile_definitions(tessera-gl-render PRIVATE GL_GLEXT_PROTOTYPES)
# The same command line, report, progress line and outputs as tessera-render (tessera_cli).
target_include_directories(tessera-gl-render PRIVATE ${TESSERA_RENDER_DIR})
target_link_libraries(tessera-gl-render PRIVATE tessera_cli OpenGL::OpenGL OpenGL::EGL)
target_compile_options(tessera-gl-render PRIVATE ${TESSERA_WARNINGS})

# tessera-gl-targets: four colour targets (RGBA8, R32F, RGBA16F, RGBA32F) drawn and blended by
# llvmpipe and by Tessera, compared texel by texel.
add_executable(tessera-gl-targets targets_check.cpp gl_context.cpp)
target_compile_definitions(tessera-gl-targets PRIVATE GL_GLEXT_PROTOTYPES)
target_link_libraries(tessera-gl-targets PRIVATE tessera tessera_native OpenGL::OpenGL OpenGL::EGL)
target_compile_options(tessera-gl-targets PRIVATE ${TESSERA_WARNINGS})
