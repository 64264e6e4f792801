# The scene model, its files (glTF, OBJ in; GLB out) and the built-in demo scene.
add_library(tessera_scene STATIC
  scene.cpp
  load_scene.cpp
  load_gltf.cpp
  gltf_json.cpp
  gltf_checks.cpp
  gltf_accessors.cpp
  gltf_nodes.cpp
  gltf_uris.cpp
  save_glb.cpp
  json_text.cpp
  load_obj.cpp
  obj_scan.cpp
  mtl_library.cpp
  resource_paths.cpp
  memory_budget.cpp
  demo_scene.cpp
  demo_figure.cpp
  sdf_mesher.cpp)
target_link_libraries(tessera_scene PUBLIC tessera tessera_io
                      PRIVATE TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader
                              nlohmann_json::nlohmann_json)
target_include_directories(tessera_scene PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_compile_options(tessera_scene PRIVATE ${TESSERA_WARNINGS})
