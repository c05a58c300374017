# The learning law, the plants and the in-process study are plain models: they must build without
# LCM, its headers and flags (lcmtypes adds -fno-strict-aliasing), the bus or the protocol. This
# check walks each model target's link dependencies at configure time and stops the build when
# one of them reaches transport; tests/build/models_have_no_lcm.sh checks the compiled result.
set(DLC_TRANSPORT_TARGETS dlc_lcmtypes PkgConfig::LCM dlc_bus dlc_auth dlc_lcm_bus dlc_protocol)

function(_dlc_collect_links target out_var)
  set(seen ${${out_var}})
  if(NOT TARGET ${target} OR target IN_LIST seen)
    set(${out_var} ${seen} PARENT_SCOPE)
    return()
  endif()
  list(APPEND seen ${target})
  get_target_property(type ${target} TYPE)
  set(links)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(direct ${target} LINK_LIBRARIES)
    if(direct)
      list(APPEND links ${direct})
    endif()
  endif()
  get_target_property(interface ${target} INTERFACE_LINK_LIBRARIES)
  if(interface)
    list(APPEND links ${interface})
  endif()
  foreach(link ${links})
    _dlc_collect_links(${link} seen)
  endforeach()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

function(dlc_check_models_free_of_transport)
  foreach(model ${ARGN})
    set(reached)
    _dlc_collect_links(${model} reached)
    foreach(forbidden ${DLC_TRANSPORT_TARGETS})
      if(forbidden IN_LIST reached)
        message(FATAL_ERROR "${model} is a model target but depends on ${forbidden}: models must "
                            "not know LCM or the bus; move the code that needs it to an endpoint "
                            "target (see docs/architecture.md)")
      endif()
    endforeach()
  endforeach()
endfunction()
