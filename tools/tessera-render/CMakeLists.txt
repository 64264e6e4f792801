add_executable(tessera-render main.cpp demo_scene.cpp)
target_link_libraries(tessera-render PRIVATE tessera tessera_io)
target_compile_options(tessera-render PRIVATE ${TESSERA_WARNINGS})
install(TARGETS tessera-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
