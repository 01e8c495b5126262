# rigcook_add_plugin(NAME name KINDS reader|processor|writer... EXTENSIONS .ext...
#                    SOURCES src... [LIBRARIES lib...] [DESCRIPTION text])
#
# Builds a plugin as a shared library in ${RIGCOOK_PLUGIN_OUTPUT_DIR}/<name>/ with
# its plugin.json beside it, so the host can list it without loading it. Only the
# ABI entry symbol is exported.

# The ABI version has one source of truth: the C header plugins compile against.
file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/../importer/include/rigcook/plugin_abi.h" abi_line
     REGEX "^#define RIGCOOK_PLUGIN_ABI_VERSION [0-9]+")
string(REGEX REPLACE ".* ([0-9]+).*" "\\1" RIGCOOK_PLUGIN_ABI_VERSION "${abi_line}")

function(rigcook_add_plugin)
  cmake_parse_arguments(PLUGIN "" "NAME;DESCRIPTION" "KINDS;EXTENSIONS;SOURCES;LIBRARIES" ${ARGN})
  set(target rigcook_plugin_${PLUGIN_NAME})
  add_library(${target} MODULE ${PLUGIN_SOURCES})
  set_property(GLOBAL APPEND PROPERTY RIGCOOK_PLUGIN_TARGETS ${target})
  set(plugin_dir "${RIGCOOK_PLUGIN_OUTPUT_DIR}/${PLUGIN_NAME}")
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME "rigcook_${PLUGIN_NAME}"
    LIBRARY_OUTPUT_DIRECTORY "${plugin_dir}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_compile_definitions(${target} PRIVATE
    RIGCOOK_PLUGIN_NAME="${PLUGIN_NAME}" RIGCOOK_VERSION="${PROJECT_VERSION}")
  target_link_libraries(${target} PRIVATE rigcook_plugin_sdk ${PLUGIN_LIBRARIES})
  # Static libraries linked in keep their symbols to themselves.
  target_link_options(${target} PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)
  rigcook_set_warnings(${target})

  set(kinds_json "")
  foreach(kind IN LISTS PLUGIN_KINDS)
    list(APPEND kinds_json "\"${kind}\"")
  endforeach()
  list(JOIN kinds_json ", " kinds_json)
  set(extensions_json "")
  foreach(extension IN LISTS PLUGIN_EXTENSIONS)
    list(APPEND extensions_json "\"${extension}\"")
  endforeach()
  list(JOIN extensions_json ", " extensions_json)
  set(manifest "{\n  \"name\": \"${PLUGIN_NAME}\",\n  \"version\": \"${PROJECT_VERSION}\",\n  \"abi_version\": ${RIGCOOK_PLUGIN_ABI_VERSION},\n  \"library\": \"librigcook_${PLUGIN_NAME}.so\",\n  \"kinds\": [${kinds_json}],\n  \"extensions\": [${extensions_json}],\n  \"description\": \"${PLUGIN_DESCRIPTION}\"\n}\n")
  file(GENERATE OUTPUT "${plugin_dir}/plugin.json" CONTENT "${manifest}")
  set_property(GLOBAL APPEND PROPERTY RIGCOOK_PLUGIN_TARGETS ${target})
endfunction()
