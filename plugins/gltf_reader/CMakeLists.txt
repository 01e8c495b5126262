# glTF 2.0 reader: tinygltf for the document, Draco for compressed primitives.
add_library(rigcook_gltf_reader_core STATIC
  src/accessor_reader.cpp
  src/bundle_resources.cpp
  src/draco_primitive.cpp
  src/read_gltf.cpp
  src/uri_policy.cpp)
target_include_directories(rigcook_gltf_reader_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(rigcook_gltf_reader_core
  PUBLIC rigcook_plugin_sdk
  PRIVATE TinyGLTF::TinyGLTF draco::draco nlohmann_json::nlohmann_json)
rigcook_set_warnings(rigcook_gltf_reader_core)

rigcook_add_plugin(NAME gltf_reader
  KINDS reader
  EXTENSIONS .gltf .glb
  SOURCES src/plugin_entry.cpp
  LIBRARIES rigcook_gltf_reader_core
  DESCRIPTION "glTF 2.0 reader (.gltf, .glb), including KHR_draco_mesh_compression")
