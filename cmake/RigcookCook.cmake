# rigcook_cook(): cook-on-build. Adds one build step per variant that clones
# the reference's rig onto the variant with `rigcook clone`, and a target that
# builds them all. Each step depends on its own inputs (the variant's mesh and
# landmarks, the reference and its landmarks) and on the cooker and every
# plugin, so a build re-cooks exactly the variants whose inputs or cooker
# changed and nothing else. This is how an engine's build would use rigcook.
#
#   rigcook_cook(<target>
#     REFERENCE <file>              rigged, animated reference (.glb/.gltf)
#     REFERENCE_LANDMARKS <file>    its landmarks (SPEC.md)
#     ASSET_DIR <dir>               where the variants are: <dir>/<name><ext>
#     [ASSET_EXTENSION <ext>]       and <dir>/<name>.landmarks.json (ext: .obj)
#     VARIANTS <name>...
#     OUTPUT_DIR <dir>              writes <dir>/<name>.glb and <name>.report.json
#     [ALL])                        build with the default target
#
# The target's RIGCOOK_COOKED_FILES property lists the cooked .glb files.

function(rigcook_cook target)
  cmake_parse_arguments(COOK "ALL" "REFERENCE;REFERENCE_LANDMARKS;ASSET_DIR;ASSET_EXTENSION;OUTPUT_DIR" "VARIANTS" ${ARGN})
  foreach(required REFERENCE REFERENCE_LANDMARKS ASSET_DIR OUTPUT_DIR VARIANTS)
    if(NOT COOK_${required})
      message(FATAL_ERROR "rigcook_cook(${target}): ${required} is required")
    endif()
  endforeach()
  if(NOT COOK_ASSET_EXTENSION)
    set(COOK_ASSET_EXTENSION ".obj")
  endif()
  get_property(plugins GLOBAL PROPERTY RIGCOOK_PLUGIN_TARGETS)
  set(cooked "")
  foreach(name IN LISTS COOK_VARIANTS)
    set(asset "${COOK_ASSET_DIR}/${name}${COOK_ASSET_EXTENSION}")
    set(landmarks "${COOK_ASSET_DIR}/${name}.landmarks.json")
    set(output "${COOK_OUTPUT_DIR}/${name}.glb")
    set(report "${COOK_OUTPUT_DIR}/${name}.report.json")
    add_custom_command(
      OUTPUT "${output}" "${report}"
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${COOK_OUTPUT_DIR}"
      COMMAND $<TARGET_FILE:rigcook> -q clone
              --reference "${COOK_REFERENCE}" --reference-landmarks "${COOK_REFERENCE_LANDMARKS}"
              --target "${asset}" --target-landmarks "${landmarks}"
              --out "${output}" --report "${report}"
      DEPENDS "${asset}" "${landmarks}" "${COOK_REFERENCE}" "${COOK_REFERENCE_LANDMARKS}" rigcook ${plugins}
      COMMENT "Cooking ${name}: ${output}"
      VERBATIM)
    list(APPEND cooked "${output}")
  endforeach()
  if(COOK_ALL)
    add_custom_target(${target} ALL DEPENDS ${cooked})
  else()
    add_custom_target(${target} DEPENDS ${cooked})
  endif()
  set_property(TARGET ${target} PROPERTY RIGCOOK_COOKED_FILES "${cooked}")
endfunction()
