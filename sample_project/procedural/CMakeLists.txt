# rigcook_procedural: a skinned, animated test character built in code and written
# with tinygltf's own writer, so that tests of rigcook's readers do not depend on
# rigcook's writers. Cook-time only: nothing in runtime/ may link it.
add_library(rigcook_procedural STATIC src/test_character.cpp)
target_include_directories(rigcook_procedural PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(rigcook_procedural PUBLIC TinyGLTF::TinyGLTF)
rigcook_set_warnings(rigcook_procedural)

# rigcook-make-character OUT.gltf [--segments N] [--no-normals] [--static OUT.obj]
add_executable(rigcook-make-character src/make_character_main.cpp)
target_link_libraries(rigcook-make-character PRIVATE rigcook_procedural)
rigcook_set_warnings(rigcook-make-character)
