# The runtime: plays cooked files. It links Draco (to decode) and nlohmann-json
# (header only, to read the glTF JSON) and nothing of the importer, the plugins,
# Eigen or OpenMesh; rigcook_check_runtime_links() (cmake/RigcookRuntimeLinks.cmake)
# fails the configure step if that ever changes. Draco is linked statically:
# Debian's libdraco.so also exports its own, older copy of tinygltf, and a
# process that loads it ahead of libtinygltf.so (an engine that plays cooked
# files and also loads rigcook's glTF reader plugin) would bind the reader's
# tinygltf calls to that copy. For the same reason a target that links both the
# runtime and tinygltf lists TinyGLTF::TinyGLTF first, so that its own
# references resolve to libtinygltf.so and not to the copy inside libdraco.a.
add_library(rigcook_runtime STATIC
  src/load_character.cpp
  src/jobs.cpp
  src/skinning_job.cpp
  src/skinning_sse2.cpp
  src/skinning_avx2.cpp
  src/crowd.cpp)
target_include_directories(rigcook_runtime PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(rigcook_runtime
  PUBLIC Threads::Threads
  PRIVATE draco::draco_static nlohmann_json::nlohmann_json)
# Draco's symbols (its tinygltf copy among them) stay private to whatever links
# the runtime, so they never preempt a plugin's libraries.
target_link_options(rigcook_runtime INTERFACE "LINKER:--exclude-libs,libdraco.a")
rigcook_set_warnings(rigcook_runtime)
add_subdirectory(gl)
