# Fixtures: plugins that the host must refuse.
set(RIGCOOK_TEST_PLUGIN_DIR "${CMAKE_BINARY_DIR}/test-plugins")
add_library(rigcook_test_wrong_abi_plugin MODULE fixtures/wrong_abi_plugin.c)
target_include_directories(rigcook_test_wrong_abi_plugin PRIVATE "${PROJECT_SOURCE_DIR}/importer/include")
set_target_properties(rigcook_test_wrong_abi_plugin PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${RIGCOOK_TEST_PLUGIN_DIR}/wrong_abi"
  OUTPUT_NAME "wrong_abi" C_VISIBILITY_PRESET hidden)
file(GENERATE OUTPUT "${RIGCOOK_TEST_PLUGIN_DIR}/wrong_abi/plugin.json" CONTENT
"{\"name\": \"wrong_abi\", \"version\": \"0\", \"abi_version\": ${RIGCOOK_PLUGIN_ABI_VERSION},
 \"library\": \"libwrong_abi.so\", \"kinds\": [\"reader\"], \"extensions\": [\".wrongabi\"]}\n")
file(GENERATE OUTPUT "${RIGCOOK_TEST_PLUGIN_DIR}/old_manifest/plugin.json" CONTENT
"{\"name\": \"old_manifest\", \"version\": \"0\", \"abi_version\": 999,
 \"library\": \"libold_manifest.so\", \"kinds\": [\"reader\"], \"extensions\": [\".oldabi\"]}\n")

rigcook_add_test(NAME importer_test
  SOURCES scene_test.cpp scene_evaluation_test.cpp glb_container_test.cpp mesh_repair_test.cpp plugin_host_test.cpp
  LIBRARIES rigcook_importer)
target_compile_definitions(importer_test PRIVATE RIGCOOK_TEST_PLUGIN_DIR="${RIGCOOK_TEST_PLUGIN_DIR}")
add_dependencies(importer_test rigcook_test_wrong_abi_plugin)

rigcook_add_test(NAME cli_test SOURCES cli_test.cpp LIBRARIES nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE RIGCOOK_TEST_PLUGIN_DIR="${RIGCOOK_TEST_PLUGIN_DIR}")
add_dependencies(cli_test rigcook_test_wrong_abi_plugin)

rigcook_add_test(NAME landmarks_cli_test SOURCES landmarks_cli_test.cpp
  LIBRARIES rigcook_importer rigcook_procedural nlohmann_json::nlohmann_json)

rigcook_add_test(NAME cook_test SOURCES cook_test.cpp
  LIBRARIES rigcook_importer rigcook_procedural nlohmann_json::nlohmann_json)

# The C import hook and its editor integration example.
rigcook_add_test(NAME c_api_test SOURCES c_api_test.cpp
  LIBRARIES rigcook_c rigcook_procedural nlohmann_json::nlohmann_json)
if(TARGET rigcook-editor-watch)
  add_dependencies(c_api_test rigcook-editor-watch)
  target_compile_definitions(c_api_test PRIVATE RIGCOOK_EDITOR_WATCH="$<TARGET_FILE:rigcook-editor-watch>")
else()
  target_compile_definitions(c_api_test PRIVATE RIGCOOK_EDITOR_WATCH="")
endif()
