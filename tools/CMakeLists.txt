# The tools read scene files through Debian's tinygltf and tinyobjloader, and check glTF JSON
# with nlohmann::json (the parser libtinygltf is built with).
find_package(TinyGLTF CONFIG QUIET)
find_package(tinyobjloader CONFIG QUIET)
find_package(nlohmann_json 3.11 CONFIG QUIET)
if(NOT TinyGLTF_FOUND OR NOT tinyobjloader_FOUND OR NOT nlohmann_json_FOUND)
  message(WARNING "libtinygltf-dev, nlohmann-json3-dev or libtinyobjloader-dev not found: "
                  "tessera-render is not built (apt-get install libtinygltf-dev "
                  "nlohmann-json3-dev libtinyobjloader-dev)")
  return()
endif()

add_subdirectory(scene)
add_subdirectory(render)
add_subdirectory(tessera-render)
add_subdirectory(tessera-view)
