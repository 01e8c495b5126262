# rigcook_check_runtime_links(TARGET...): fails the configure step when a
# target links, directly or through any dependency, something the runtime must
# never depend on: the importer, the scene model, the plugins, Eigen or
# OpenMesh (cook time and run time are separate libraries). Call it after every
# target is defined.

set(RIGCOOK_RUNTIME_FORBIDDEN
  rigcook_scene rigcook_plugin_sdk rigcook_importer rigcook_rig_clone_core rigcook_procedural
  Eigen3::Eigen OpenMeshCore OpenMeshTools TinyGLTF::TinyGLTF)

function(_rigcook_link_closure target out_var)
  set(pending ${target})
  set(seen "")
  while(pending)
    list(POP_FRONT pending current)
    if(current IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${current})
    if(NOT TARGET ${current})
      continue()
    endif()
    get_target_property(aliased ${current} ALIASED_TARGET)
    if(aliased)
      list(APPEND pending ${aliased})
    endif()
    foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(libraries ${current} ${property})
      if(libraries)
        foreach(library IN LISTS libraries)
          # $<LINK_ONLY:x> and other generator expressions wrap a target name.
          string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" library "${library}")
          list(APPEND pending ${library})
        endforeach()
      endif()
    endforeach()
  endwhile()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

function(rigcook_check_runtime_links)
  foreach(target IN LISTS ARGN)
    _rigcook_link_closure(${target} closure)
    foreach(forbidden IN LISTS RIGCOOK_RUNTIME_FORBIDDEN)
      if(forbidden IN_LIST closure)
        message(FATAL_ERROR "${target} links ${forbidden}: the runtime and what plays cooked files "
                            "must not depend on the importer, the plugins, Eigen or OpenMesh")
      endif()
    endforeach()
    get_property(plugins GLOBAL PROPERTY RIGCOOK_PLUGIN_TARGETS)
    foreach(plugin IN LISTS plugins)
      if(plugin IN_LIST closure)
        message(FATAL_ERROR "${target} links the plugin ${plugin}: the runtime must not depend on plugins")
      endif()
    endforeach()
  endforeach()
endfunction()
