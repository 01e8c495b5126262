# The OBJ reader: Wavefront OBJ geometry (v, vt, vn, f, usemtl) to the scene model.
# The logic lives in a static library that tests/plugins/obj_reader links directly;
# the plugin module only adds the C entry point.

add_library(rigcook_obj_reader_core STATIC src/read_obj.cpp)
target_include_directories(rigcook_obj_reader_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(rigcook_obj_reader_core
  PUBLIC rigcook_plugin_sdk
  PRIVATE tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json)
# Linked into the plugin module, whose only export is the ABI entry symbol.
set_target_properties(rigcook_obj_reader_core PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
rigcook_set_warnings(rigcook_obj_reader_core)

rigcook_add_plugin(NAME obj_reader
  KINDS reader
  EXTENSIONS .obj
  SOURCES src/plugin_entry.cpp
  LIBRARIES rigcook_obj_reader_core
  DESCRIPTION "Reads Wavefront OBJ geometry: triangulated, one primitive per usemtl name, never opening .mtl files")
