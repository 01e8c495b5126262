# The host side of rigcook: the scene model, the plugin host and the CLI.

# The scene model and its C-ABI conversion, shared by the host and every plugin.
add_library(rigcook_scene STATIC
  src/status.cpp
  src/scene.cpp
  src/scene_validate.cpp
  src/scene_abi.cpp
  src/file_io.cpp
  src/glb_container.cpp
  src/mesh_repair.cpp
  src/scene_evaluation.cpp)
target_include_directories(rigcook_scene PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
rigcook_set_warnings(rigcook_scene)

# What a plugin links: the scene model plus the C++ wrapper of the C ABI.
add_library(rigcook_plugin_sdk STATIC src/plugin_sdk.cpp)
target_link_libraries(rigcook_plugin_sdk PUBLIC rigcook_scene)
rigcook_set_warnings(rigcook_plugin_sdk)

# The host: plugin discovery and loading, the pipeline steps.
add_library(rigcook_importer STATIC
  src/plugin_host.cpp
  src/pipeline.cpp
  src/cook.cpp)
target_link_libraries(rigcook_importer
  PUBLIC rigcook_scene Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json OpenSSL::Crypto ${CMAKE_DL_LIBS})
rigcook_set_warnings(rigcook_importer)

# The landmark editor's page and script, built into the executable.
set(RIGCOOK_EDITOR_PAGE "${CMAKE_CURRENT_BINARY_DIR}/generated/editor_page.h")
add_custom_command(OUTPUT "${RIGCOOK_EDITOR_PAGE}"
  COMMAND "${CMAKE_COMMAND}" -DHTML=${CMAKE_CURRENT_SOURCE_DIR}/cli/editor/index.html
          -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/cli/editor/editor.js -DOUT=${RIGCOOK_EDITOR_PAGE}
          -P "${PROJECT_SOURCE_DIR}/cmake/RigcookEmbedEditor.cmake"
  DEPENDS cli/editor/index.html cli/editor/editor.js "${PROJECT_SOURCE_DIR}/cmake/RigcookEmbedEditor.cmake"
  COMMENT "Embedding the landmark editor's page")

# three.js for the editor: the files its page loads, copied from the npm
# package scripts/setup.sh installs to editor/three beside the executable.
set(RIGCOOK_THREEJS_DIR "${PROJECT_SOURCE_DIR}/tools/threejs/node_modules/three" CACHE PATH
    "three.js's npm package, for the landmark editor")
# (The executable serves the same list: RIGCOOK_THREEJS_FILES below.)
set(RIGCOOK_THREEJS_FILES build/three.module.js build/three.core.js examples/jsm/controls/OrbitControls.js
    examples/jsm/loaders/GLTFLoader.js examples/jsm/utils/BufferGeometryUtils.js)
foreach(file IN LISTS RIGCOOK_THREEJS_FILES)
  if(EXISTS "${RIGCOOK_THREEJS_DIR}/${file}")
    configure_file("${RIGCOOK_THREEJS_DIR}/${file}" "${RIGCOOK_OUTPUT_DIR}/editor/three/${file}" COPYONLY)
  else()
    message(STATUS "rigcook: ${RIGCOOK_THREEJS_DIR}/${file} is missing: the landmark editor will say so (run scripts/setup.sh)")
  endif()
endforeach()

find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_executable(rigcook cli/main.cpp cli/inspect.cpp cli/preview.cpp cli/landmark_editor.cpp "${RIGCOOK_EDITOR_PAGE}")
target_include_directories(rigcook PRIVATE cli "${CMAKE_CURRENT_BINARY_DIR}/generated")
# The previews play cooked files with the runtime and draw them with runtime/gl;
# the landmark editor serves its page with cpp-httplib.
target_link_libraries(rigcook PRIVATE rigcook_importer rigcook_runtime rigcook_runtime_gl CLI11::CLI11 nlohmann_json::nlohmann_json
  PkgConfig::CPP_HTTPLIB)
list(JOIN RIGCOOK_THREEJS_FILES "," RIGCOOK_THREEJS_FILE_LIST)
target_compile_definitions(rigcook PRIVATE RIGCOOK_VERSION="${PROJECT_VERSION}"
                                           RIGCOOK_THREEJS_FILES="${RIGCOOK_THREEJS_FILE_LIST}")
rigcook_set_warnings(rigcook)

# The engine import hook: librigcook.so, a plain C API (include/rigcook/rigcook.h).
# Only the rigcook_* functions are exported; the C++ inside, and the static
# libraries it is built from, stay hidden.
add_library(rigcook_c SHARED src/c_api.cpp)
target_link_libraries(rigcook_c PRIVATE rigcook_importer)
target_include_directories(rigcook_c PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_compile_definitions(rigcook_c PRIVATE RIGCOOK_C_API_BUILD RIGCOOK_VERSION="${PROJECT_VERSION}")
target_link_options(rigcook_c PRIVATE "LINKER:--exclude-libs,ALL")
set_target_properties(rigcook_c PROPERTIES
  OUTPUT_NAME rigcook
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY "${RIGCOOK_OUTPUT_DIR}"
  VERSION ${PROJECT_VERSION} SOVERSION 0)
rigcook_set_warnings(rigcook_c)
