# One folder per plugin. Each builds a "core" static library with the plugin's
# logic (tested directly by tests/plugins/<name>) and a module with the C entry.
add_subdirectory(gltf_reader)
add_subdirectory(obj_reader)
add_subdirectory(assimp_reader)
add_subdirectory(glb_writer)
add_subdirectory(rig_clone)
