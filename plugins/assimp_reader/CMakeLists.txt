# The Assimp reader: FBX, Collada, X, Blend, 3DS and the other formats Debian's
# Assimp opens, into the scene model. glTF, GLB and OBJ keep their own readers.
# The logic lives in a static library that tests/plugins/assimp_reader links
# directly; the plugin module only adds the C entry point.

# The plugin's side (no Assimp): options, limits and the helper process.
add_library(rigcook_assimp_reader_core STATIC src/isolated_import.cpp src/read_assimp.cpp)
target_include_directories(rigcook_assimp_reader_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(rigcook_assimp_reader_core PUBLIC rigcook_plugin_sdk)
set_target_properties(rigcook_assimp_reader_core PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
rigcook_set_warnings(rigcook_assimp_reader_core)

# The helper that runs each import with Assimp in a process of its own,
# beside the plugin.
add_library(rigcook_assimp_import_core STATIC src/import_assimp.cpp)
target_link_libraries(rigcook_assimp_import_core
  PUBLIC rigcook_assimp_reader_core
  PRIVATE assimp::assimp nlohmann_json::nlohmann_json)
rigcook_set_warnings(rigcook_assimp_import_core)
add_executable(rigcook_assimp_import src/import_main.cpp)
target_link_libraries(rigcook_assimp_import PRIVATE rigcook_assimp_import_core)
set_target_properties(rigcook_assimp_import PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${RIGCOOK_PLUGIN_OUTPUT_DIR}/assimp_reader")
rigcook_set_warnings(rigcook_assimp_import)
target_compile_definitions(rigcook_assimp_reader_core PRIVATE
  RIGCOOK_ASSIMP_HELPER="${RIGCOOK_PLUGIN_OUTPUT_DIR}/assimp_reader/rigcook_assimp_import")

rigcook_add_plugin(NAME assimp_reader
  KINDS reader
  EXTENSIONS .fbx .dae .zae .x .blend .3ds .b3d .ms3d .smd .vta .md5mesh .md5anim .md5camera .md2 .md3 .mdl .mdc
             .ase .ask .ac .ac3d .acc .lwo .lws .lxo .ply .stl .off .nff .enff .irr .irrmesh .cob .csm .bvh .ogex .x3d
             .x3db .3mf .amf .q3o .q3s .raw .ter .hmp .xgl .zgl .iqm .sib .3d .uc .pk3 .bsp .dxf .ifc .ifczip .mesh
             .mot .ndo .pmx .prj .scn .step .stp .assbin
  SOURCES src/plugin_entry.cpp
  LIBRARIES rigcook_assimp_reader_core
  DESCRIPTION "Reads FBX, Collada, X, Blend, 3DS and the other formats Assimp opens, with skins and clips, in metres, +Y up")
add_dependencies(rigcook_plugin_assimp_reader rigcook_assimp_import)
