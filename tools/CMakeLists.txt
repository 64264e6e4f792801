# The tools read scene files through Debian's tinygltf and tinyobjloader.
find_package(TinyGLTF CONFIG QUIET)
find_package(tinyobjloader CONFIG QUIET)
if(NOT TinyGLTF_FOUND OR NOT tinyobjloader_FOUND)
  message(WARNING "libtinygltf-dev or libtinyobjloader-dev not found: tessera-render is not "
                  "built (apt-get install libtinygltf-dev libtinyobjloader-dev)")
  return()
endif()

add_subdirectory(scene)
add_subdirectory(render)
add_subdirectory(tessera-render)
add_subdirectory(tessera-view)
