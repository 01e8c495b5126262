# Benchmarks print figures; they are not tests. Run them from build/bin.
get_filename_component(RIGCOOK_BENCH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# rigcook_add_bench(NAME name SOURCES ... LIBRARIES ...): an executable that
# knows where the built plugins and ../shared are (bench_support.h).
function(rigcook_add_bench)
  cmake_parse_arguments(BENCH "" "NAME" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${BENCH_NAME} ${BENCH_SOURCES})
  target_link_libraries(${BENCH_NAME} PRIVATE ${BENCH_LIBRARIES})
  target_compile_definitions(${BENCH_NAME} PRIVATE
    RIGCOOK_BENCH_SHARED_DIR="${RIGCOOK_BENCH_SHARED_DIR}"
    RIGCOOK_BENCH_PLUGIN_DIR="${RIGCOOK_PLUGIN_OUTPUT_DIR}")
  rigcook_set_warnings(${BENCH_NAME})
endfunction()

rigcook_add_bench(NAME rigcook_bench_convert SOURCES convert_benchmark.cpp
  LIBRARIES rigcook_importer rigcook_procedural benchmark::benchmark assimp::assimp)
rigcook_add_bench(NAME rigcook_bench_clone SOURCES clone_benchmark.cpp real_body.cpp anatomical_landmarks.cpp
  LIBRARIES rigcook_importer rigcook_rig_clone_core benchmark::benchmark OpenMeshCore)
rigcook_add_bench(NAME rigcook_bench_quality SOURCES quality_benchmark.cpp remesh_surface.cpp anatomical_landmarks.cpp
  LIBRARIES rigcook_importer rigcook_rig_clone_core rigcook_procedural nanoflann::nanoflann)
# surface_nets.h is internal to rigcook_procedural; the remesh of real assets uses it.
target_include_directories(rigcook_bench_quality PRIVATE "${PROJECT_SOURCE_DIR}/sample_project/procedural/src")

# The runtime's speed. The importer is linked only to cook the synthetic
# characters the benchmark plays.
rigcook_add_bench(NAME rigcook_bench_runtime SOURCES runtime_benchmark.cpp synthetic_character.cpp
  LIBRARIES rigcook_runtime rigcook_importer benchmark::benchmark)

# rigcook cook at scale: the whole commands, timed as a user runs them.
rigcook_add_bench(NAME rigcook_bench_cook SOURCES cook_benchmark.cpp
  LIBRARIES rigcook_procedural nlohmann_json::nlohmann_json)
target_compile_definitions(rigcook_bench_cook PRIVATE RIGCOOK_BENCH_CLI="$<TARGET_FILE:rigcook>")
add_dependencies(rigcook_bench_cook rigcook)

# Bytes, error and load time beside other encoders (draco_transcoder,
# gltf-transform, gltfpack: scripts/setup.sh --bench installs them).
rigcook_add_bench(NAME rigcook_bench_size SOURCES size_benchmark.cpp
  LIBRARIES rigcook_importer rigcook_runtime nanoflann::nanoflann nlohmann_json::nlohmann_json)
target_compile_definitions(rigcook_bench_size PRIVATE
  RIGCOOK_BENCH_CLI="$<TARGET_FILE:rigcook>" RIGCOOK_BENCH_REPO_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(rigcook_bench_size rigcook)

# Automatic landmarks against those placed from each character's true joints.
rigcook_add_bench(NAME rigcook_bench_landmarks SOURCES landmarks_benchmark.cpp anatomical_landmarks.cpp
  LIBRARIES rigcook_importer rigcook_rig_clone_core rigcook_procedural)
