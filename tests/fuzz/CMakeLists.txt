# libFuzzer targets for every parser of untrusted bytes. Configured only with
# -DRIGCOOK_FUZZ=ON and clang (scripts/fuzz.sh does both), every target built
# with AddressSanitizer and UndefinedBehaviorSanitizer.
function(rigcook_add_fuzzer name)
  cmake_parse_arguments(FUZZ "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${FUZZ_SOURCES})
  target_link_libraries(${name} PRIVATE ${FUZZ_LIBRARIES})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
  add_dependencies(rigcook_fuzzers ${name})
endfunction()

add_custom_target(rigcook_fuzzers)
rigcook_add_fuzzer(fuzz_gltf_reader SOURCES fuzz_gltf_reader.cpp LIBRARIES rigcook_gltf_reader_core)
rigcook_add_fuzzer(fuzz_obj_reader SOURCES fuzz_obj_reader.cpp LIBRARIES rigcook_obj_reader_core)
rigcook_add_fuzzer(fuzz_assimp_reader SOURCES fuzz_assimp_reader.cpp LIBRARIES rigcook_assimp_reader_core)
add_dependencies(fuzz_assimp_reader rigcook_assimp_import)
rigcook_add_fuzzer(fuzz_landmarks
  SOURCES fuzz_landmarks.cpp "${PROJECT_SOURCE_DIR}/plugins/rig_clone/src/landmarks.cpp"
  LIBRARIES rigcook_scene Eigen3::Eigen nlohmann_json::nlohmann_json)
target_include_directories(fuzz_landmarks PRIVATE "${PROJECT_SOURCE_DIR}/plugins/rig_clone/src")
rigcook_add_fuzzer(fuzz_manifest SOURCES fuzz_manifest.cpp LIBRARIES rigcook_importer)
rigcook_add_fuzzer(fuzz_runtime_loader SOURCES fuzz_runtime_loader.cpp LIBRARIES rigcook_runtime)
