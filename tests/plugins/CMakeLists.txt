add_subdirectory(obj_reader)
add_subdirectory(gltf_reader)
add_subdirectory(glb_writer)
add_subdirectory(rig_clone)
