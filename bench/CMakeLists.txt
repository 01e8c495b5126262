# Benchmarks print figures; they are not tests. Run them from build/bin.
get_filename_component(RIGCOOK_BENCH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

add_executable(rigcook_bench_convert convert_benchmark.cpp)
target_link_libraries(rigcook_bench_convert PRIVATE rigcook_importer rigcook_procedural benchmark::benchmark)
target_compile_definitions(rigcook_bench_convert PRIVATE
  RIGCOOK_BENCH_SHARED_DIR="${RIGCOOK_BENCH_SHARED_DIR}"
  RIGCOOK_BENCH_PLUGIN_DIR="${RIGCOOK_PLUGIN_OUTPUT_DIR}")
rigcook_set_warnings(rigcook_bench_convert)

add_executable(rigcook_bench_clone clone_benchmark.cpp)
target_link_libraries(rigcook_bench_clone PRIVATE rigcook_importer rigcook_rig_clone_core benchmark::benchmark)
target_compile_definitions(rigcook_bench_clone PRIVATE
  RIGCOOK_BENCH_SHARED_DIR="${RIGCOOK_BENCH_SHARED_DIR}"
  RIGCOOK_BENCH_PLUGIN_DIR="${RIGCOOK_PLUGIN_OUTPUT_DIR}")
rigcook_set_warnings(rigcook_bench_clone)

add_executable(rigcook_bench_quality quality_benchmark.cpp remesh_surface.cpp)
target_link_libraries(rigcook_bench_quality PRIVATE rigcook_importer rigcook_rig_clone_core rigcook_procedural nanoflann::nanoflann)
# surface_nets.h is internal to rigcook_procedural; the remesh of real assets uses it.
target_include_directories(rigcook_bench_quality PRIVATE "${PROJECT_SOURCE_DIR}/sample_project/procedural/src")
target_compile_definitions(rigcook_bench_quality PRIVATE
  RIGCOOK_BENCH_SHARED_DIR="${RIGCOOK_BENCH_SHARED_DIR}"
  RIGCOOK_BENCH_PLUGIN_DIR="${RIGCOOK_PLUGIN_OUTPUT_DIR}")
rigcook_set_warnings(rigcook_bench_quality)

# The runtime's speed. The importer is linked only to cook the synthetic
# characters the benchmark plays.
add_executable(rigcook_bench_runtime runtime_benchmark.cpp synthetic_character.cpp)
target_link_libraries(rigcook_bench_runtime PRIVATE rigcook_runtime rigcook_importer benchmark::benchmark)
target_compile_definitions(rigcook_bench_runtime PRIVATE
  RIGCOOK_BENCH_SHARED_DIR="${RIGCOOK_BENCH_SHARED_DIR}"
  RIGCOOK_BENCH_PLUGIN_DIR="${RIGCOOK_PLUGIN_OUTPUT_DIR}")
rigcook_set_warnings(rigcook_bench_runtime)

# rigcook cook at scale: the whole commands, timed as a user runs them.
add_executable(rigcook_bench_cook cook_benchmark.cpp)
target_link_libraries(rigcook_bench_cook PRIVATE rigcook_procedural nlohmann_json::nlohmann_json)
target_compile_definitions(rigcook_bench_cook PRIVATE RIGCOOK_BENCH_CLI="$<TARGET_FILE:rigcook>")
add_dependencies(rigcook_bench_cook rigcook)
rigcook_set_warnings(rigcook_bench_cook)
