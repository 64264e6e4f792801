# The command-line pieces tessera-render and tessera-view share: the option parser (which a
# program can extend), the frame report and the progress line.
add_library(tessera_cli STATIC options.cpp frame_report.cpp progress.cpp run_outputs.cpp)
target_link_libraries(tessera_cli PUBLIC tessera_scene_render tessera_io)
target_compile_options(tessera_cli PRIVATE ${TESSERA_WARNINGS})

add_executable(tessera-render main.cpp)
target_link_libraries(tessera-render PRIVATE tessera_cli)
target_compile_options(tessera-render PRIVATE ${TESSERA_WARNINGS})
install(TARGETS tessera-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
