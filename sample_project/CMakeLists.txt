# The sample project: procedural source assets generated at build time (the
# repository holds code, not meshes), cooked on build with rigcook_cook(), and
# played by the crowd executable.
add_subdirectory(procedural)

if(NOT RIGCOOK_BUILD_SAMPLE)
  return()
endif()

# ---- source assets: the reference character and six body variants, each
# variant meshed at its own resolution so no two share a topology.
set(RIGCOOK_SAMPLE_ASSET_DIR "${CMAKE_CURRENT_BINARY_DIR}/assets")
set(RIGCOOK_SAMPLE_COOKED_DIR "${CMAKE_CURRENT_BINARY_DIR}/cooked")
add_custom_command(
  OUTPUT "${RIGCOOK_SAMPLE_ASSET_DIR}/reference.gltf" "${RIGCOOK_SAMPLE_ASSET_DIR}/reference.landmarks.json"
  COMMAND rigcook-make-humanoids "${RIGCOOK_SAMPLE_ASSET_DIR}" --variants "" --reference-cell-size 0.025
  DEPENDS rigcook-make-humanoids
  COMMENT "Generating the sample's reference character"
  VERBATIM)
set(RIGCOOK_SAMPLE_VARIANTS remesh tall_thin heavy child long_arms short_legs)
set(RIGCOOK_SAMPLE_CELL_SIZES 0.030 0.028 0.032 0.026 0.029 0.034)
foreach(name cell IN ZIP_LISTS RIGCOOK_SAMPLE_VARIANTS RIGCOOK_SAMPLE_CELL_SIZES)
  add_custom_command(
    OUTPUT "${RIGCOOK_SAMPLE_ASSET_DIR}/${name}.obj" "${RIGCOOK_SAMPLE_ASSET_DIR}/${name}.landmarks.json"
    COMMAND rigcook-make-humanoids "${RIGCOOK_SAMPLE_ASSET_DIR}" --no-reference --variants ${name} --variant-cell-size ${cell}
    DEPENDS rigcook-make-humanoids
    COMMENT "Generating the sample's ${name} variant (${cell} m cells)"
    VERBATIM)
endforeach()

# ---- cook-on-build: one step per variant.
rigcook_cook(rigcook_sample_cook ALL
  REFERENCE "${RIGCOOK_SAMPLE_ASSET_DIR}/reference.gltf"
  REFERENCE_LANDMARKS "${RIGCOOK_SAMPLE_ASSET_DIR}/reference.landmarks.json"
  ASSET_DIR "${RIGCOOK_SAMPLE_ASSET_DIR}"
  VARIANTS ${RIGCOOK_SAMPLE_VARIANTS}
  OUTPUT_DIR "${RIGCOOK_SAMPLE_COOKED_DIR}")

# ---- an editor integration of the C import hook: watches a folder and cooks
# each mesh that arrives (plain C, linked against librigcook.so).
add_executable(rigcook-editor-watch editor/watch_folder.c)
target_link_libraries(rigcook-editor-watch PRIVATE rigcook_c)
set_target_properties(rigcook-editor-watch PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(rigcook-editor-watch PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(rigcook-editor-watch PRIVATE _POSIX_C_SOURCE=200809L)

# ---- the crowd: links the runtime, never the importer.
add_executable(rigcook-crowd
  crowd/crowd_main.cpp
  crowd/crowd_renderer.cpp)
target_link_libraries(rigcook-crowd PRIVATE rigcook_runtime rigcook_runtime_gl CLI11::CLI11)
target_compile_definitions(rigcook-crowd PRIVATE RIGCOOK_SAMPLE_COOKED_DIR="${RIGCOOK_SAMPLE_COOKED_DIR}")
add_dependencies(rigcook-crowd rigcook_sample_cook)
rigcook_set_warnings(rigcook-crowd)
set_property(GLOBAL PROPERTY RIGCOOK_SAMPLE_COOKED_DIR "${RIGCOOK_SAMPLE_COOKED_DIR}")
