# rigcook_procedural: procedural characters built in code and written with
# tinygltf's own writer, so that tests of rigcook's readers do not depend on
# rigcook's writers. Cook-time only: nothing in runtime/ may link it.
#   test_character  a skinned, animated humanoid of separate tubes
#   humanoid_*      a smooth closed implicit humanoid, its body-warped variants
#                   with exact ground truth (the quality benchmark's test bed)
add_library(rigcook_procedural STATIC
  src/test_character.cpp
  src/humanoid_shape.cpp
  src/surface_nets.cpp
  src/body_warp.cpp
  src/humanoid_character.cpp
  src/humanoid_files.cpp)
target_include_directories(rigcook_procedural PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(rigcook_procedural
  PUBLIC TinyGLTF::TinyGLTF Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
rigcook_set_warnings(rigcook_procedural)

# rigcook-make-character OUT.gltf [--segments N] [--no-normals] [--static OUT.obj]
add_executable(rigcook-make-character src/make_character_main.cpp)
target_link_libraries(rigcook-make-character PRIVATE rigcook_procedural)
rigcook_set_warnings(rigcook-make-character)

# rigcook-make-humanoids OUT_DIR [--reference-cell-size M] [--variants a,b,c]
#                        [--variant-cell-size M]
add_executable(rigcook-make-humanoids src/make_humanoids_main.cpp)
target_link_libraries(rigcook-make-humanoids PRIVATE rigcook_procedural)
rigcook_set_warnings(rigcook-make-humanoids)
