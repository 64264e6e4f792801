# The command-line pieces tessera-render and tessera-view share: the option parser (which a
# program can extend), the frame report and the progress line.
add_library(tessera_cli STATIC options.cpp frame_report.cpp progress.cpp run_outputs.cpp)
target_link_libraries(tessera_cli PUBLIC tessera_scene_render tessera_io)
target_compile_options(tessera_cli PRIVATE ${TESSERA_WARNINGS})

# The tools' operator new (large_page_new.h): an object library, so that it is linked whole into
# each program that names it, never picked out of an archive by chance.
add_library(tessera_large_page_new OBJECT large_page_new.cpp)
target_link_libraries(tessera_large_page_new PUBLIC tessera)
target_include_directories(tessera_large_page_new PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(tessera_large_page_new PRIVATE ${TESSERA_WARNINGS})
if(NOT TESSERA_LARGE_PAGES)
  target_compile_definitions(tessera_large_page_new PRIVATE TESSERA_NO_LARGE_PAGES)
endif()

add_executable(tessera-render main.cpp)
target_link_libraries(tessera-render PRIVATE tessera_cli tessera_large_page_new)
target_compile_options(tessera-render PRIVATE ${TESSERA_WARNINGS})
install(TARGETS tessera-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
