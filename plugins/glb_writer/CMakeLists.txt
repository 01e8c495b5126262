# GLB writer: every primitive Draco-compressed (KHR_draco_mesh_compression), or
# plain accessors with the option compression=none.
add_library(rigcook_glb_writer_core STATIC
  src/compact_clips.cpp
  src/draco_encode.cpp
  src/sanitize_materials.cpp
  src/write_glb.cpp)
target_include_directories(rigcook_glb_writer_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_definitions(rigcook_glb_writer_core PRIVATE RIGCOOK_VERSION="${PROJECT_VERSION}")
target_link_libraries(rigcook_glb_writer_core
  PUBLIC rigcook_plugin_sdk
  PRIVATE draco::draco nlohmann_json::nlohmann_json)
rigcook_set_warnings(rigcook_glb_writer_core)

rigcook_add_plugin(NAME draco_glb_writer
  KINDS writer
  EXTENSIONS .glb
  SOURCES src/plugin_entry.cpp
  LIBRARIES rigcook_glb_writer_core
  DESCRIPTION "Binary glTF 2.0 writer with KHR_draco_mesh_compression on every primitive")
