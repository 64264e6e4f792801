# tessera-view: the interactive window. Its pieces that need no window (options, orbit camera,
# font, overlay, heat map) are a library of their own, tested without a display; the window
# needs SDL2 (Debian: libsdl2-dev).
add_library(tessera_view_core STATIC
  view_options.cpp
  orbit_camera.cpp
  bitmap_font.cpp
  overlay.cpp
  heat_map.cpp)
target_link_libraries(tessera_view_core PUBLIC tessera_cli)
target_include_directories(tessera_view_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(tessera_view_core PRIVATE ${TESSERA_WARNINGS})

find_package(SDL2 CONFIG QUIET)
if(NOT SDL2_FOUND OR NOT TARGET SDL2::SDL2)
  message(WARNING "SDL2 not found: tessera-view is not built (apt-get install libsdl2-dev)")
  return()
endif()

add_executable(tessera-view main.cpp viewer.cpp)
target_link_libraries(tessera-view PRIVATE tessera_view_core tessera_large_page_new SDL2::SDL2)
target_compile_options(tessera-view PRIVATE ${TESSERA_WARNINGS})
install(TARGETS tessera-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
