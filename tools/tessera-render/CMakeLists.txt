# The demo scene and frame, shared by tessera-render and the benchmarks.
add_library(tessera_demo STATIC demo_scene.cpp demo_frame.cpp)
target_link_libraries(tessera_demo PUBLIC tessera)
target_include_directories(tessera_demo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(tessera_demo PRIVATE ${TESSERA_WARNINGS})

add_executable(tessera-render main.cpp)
target_link_libraries(tessera-render PRIVATE tessera_demo tessera_io)
target_compile_options(tessera-render PRIVATE ${TESSERA_WARNINGS})
install(TARGETS tessera-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
