add_executable(tessera-render main.cpp options.cpp frame_report.cpp progress.cpp)
target_link_libraries(tessera-render PRIVATE tessera_scene_render tessera_io)
target_compile_options(tessera-render PRIVATE ${TESSERA_WARNINGS})
install(TARGETS tessera-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
