# Tests mirror the sources. The test support library knows where things are
# (each may be overridden by an environment variable of the same name):
#   RIGCOOK_SHARED_DIR       ../shared beside the repository (may be absent)
#   RIGCOOK_PLUGIN_DIR       the built plugins
#   RIGCOOK_CLI              the built rigcook executable
# and ctest gives each test binary RIGCOOK_TEST_OUTPUT_DIR, where it writes its
# files; scripts/test.sh validates every .glb there.
include(GoogleTest)

set(RIGCOOK_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/test-output")
get_filename_component(RIGCOOK_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)

add_library(rigcook_test_support STATIC support/test_support.cpp support/gltf_builder.cpp support/scene_compare.cpp
  support/humanoid_files.cpp)
target_include_directories(rigcook_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rigcook_test_support PUBLIC rigcook_scene rigcook_procedural GTest::gtest nlohmann_json::nlohmann_json)
target_compile_definitions(rigcook_test_support PRIVATE
  RIGCOOK_DEFAULT_SHARED_DIR="${RIGCOOK_SHARED_DIR}"
  RIGCOOK_DEFAULT_PLUGIN_DIR="${RIGCOOK_PLUGIN_OUTPUT_DIR}"
  RIGCOOK_DEFAULT_CLI="${RIGCOOK_OUTPUT_DIR}/rigcook")
rigcook_set_warnings(rigcook_test_support)

# rigcook_add_test(NAME name SOURCES ... [LIBRARIES ...])
function(rigcook_add_test)
  cmake_parse_arguments(TEST "" "NAME" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${TEST_NAME} ${TEST_SOURCES})
  target_link_libraries(${TEST_NAME} PRIVATE rigcook_test_support GTest::gtest_main ${TEST_LIBRARIES})
  rigcook_set_warnings(${TEST_NAME})
  get_property(plugin_targets GLOBAL PROPERTY RIGCOOK_PLUGIN_TARGETS)
  add_dependencies(${TEST_NAME} rigcook ${plugin_targets})
  gtest_discover_tests(${TEST_NAME}
    DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RIGCOOK_TEST_OUTPUT_DIR=${RIGCOOK_TEST_OUTPUT_DIR}/${TEST_NAME}")
endfunction()

add_subdirectory(runtime)
add_subdirectory(importer)
add_subdirectory(plugins)
add_subdirectory(sample_project)
add_subdirectory(roundtrip)

# The landmark editor in headless Chromium, driven through its controls
# (tests/editor/editor_browser_test.mjs); screenshots in its output folder.
find_program(RIGCOOK_NODE node)
if(RIGCOOK_NODE)
  add_test(NAME landmark_editor_browser
    COMMAND "${RIGCOOK_NODE}" "${CMAKE_CURRENT_SOURCE_DIR}/editor/editor_browser_test.mjs"
            --cli $<TARGET_FILE:rigcook> --make-humanoids $<TARGET_FILE:rigcook-make-humanoids>
            --out "${RIGCOOK_TEST_OUTPUT_DIR}/landmark_editor_browser")
  set_tests_properties(landmark_editor_browser PROPERTIES TIMEOUT 600)
else()
  message(WARNING "rigcook: node not found: the landmark editor's browser test is not run")
endif()
