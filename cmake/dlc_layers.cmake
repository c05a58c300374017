# The layering of cmake/dlc_layers.txt, enforced while the build is configured and compiled.
#
#   dlc_add_library(NAME LAYER layer SOURCES file... [DEPS target...])
#   dlc_add_program(NAME LAYER layer SOURCES file... [DEPS target...])
#
# Each source must lie in its layer's folder, each dlc target in DEPS must belong to the layer
# itself or to one it uses (directly or through others), and a model layer must not reach LCM.
# A target sees the headers of its own layer and of the layers it links, nothing else: each
# layer's folder is offered through an include root of its own (build/layer_include/<layer>/,
# a symbolic link to the folder), so an include from a layer not linked fails to compile.
# Installed, every layer's headers are in include/dlc/<layer>/ and included the same way.
#
# Variables after include(): DLC_LAYERS (in table order), DLC_LAYER_<layer>_KIND, _FOLDER,
# _USES (direct) and _REACHES (every layer it may use).

if(NOT DEFINED DLC_LAYERS_TABLE)
  set(DLC_LAYERS_TABLE ${CMAKE_CURRENT_LIST_DIR}/dlc_layers.txt)
endif()
if(NOT DEFINED DLC_LAYERS_SOURCE_DIR)
  set(DLC_LAYERS_SOURCE_DIR ${PROJECT_SOURCE_DIR})
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DLC_LAYERS_TABLE})

set(DLC_LAYERS)
file(STRINGS ${DLC_LAYERS_TABLE} _dlc_table_lines)
foreach(_line ${_dlc_table_lines})
  string(REGEX REPLACE "#.*" "" _line "${_line}")
  string(STRIP "${_line}" _line)
  if(_line STREQUAL "")
    continue()
  endif()
  string(REGEX REPLACE "[ \t]+" ";" _fields "${_line}")
  list(LENGTH _fields _count)
  if(_count LESS 4)
    message(FATAL_ERROR "${DLC_LAYERS_TABLE}: '${_line}' needs a layer, its kind, its folder and "
                        "what it uses ('-' for nothing)")
  endif()
  list(POP_FRONT _fields _layer _kind _folder)
  if(_fields STREQUAL "-")
    set(_fields)
  endif()
  if(NOT _kind MATCHES "^(model|messages|wire|support|program)$")
    message(FATAL_ERROR "${DLC_LAYERS_TABLE}: layer ${_layer} has kind '${_kind}'; use model, "
                        "messages, wire, support or program")
  endif()
  set(_reaches)
  foreach(_used ${_fields})
    if(NOT _used IN_LIST DLC_LAYERS)
      message(FATAL_ERROR "${DLC_LAYERS_TABLE}: layer ${_layer} uses '${_used}', which is not a "
                          "layer listed above it: every arrow must point down")
    endif()
    list(APPEND _reaches ${_used} ${DLC_LAYER_${_used}_REACHES})
  endforeach()
  list(REMOVE_DUPLICATES _reaches)
  list(APPEND DLC_LAYERS ${_layer})
  set(DLC_LAYER_${_layer}_KIND ${_kind})
  set(DLC_LAYER_${_layer}_FOLDER ${_folder})
  set(DLC_LAYER_${_layer}_USES ${_fields})
  set(DLC_LAYER_${_layer}_REACHES ${_reaches})
endforeach()

# The include root of `layer`: build/layer_include/<layer>/<folder> links to the source folder.
function(dlc_layer_include_root layer out_var)
  set(root ${CMAKE_BINARY_DIR}/layer_include/${layer})
  set(link ${root}/${DLC_LAYER_${layer}_FOLDER})
  if(NOT IS_SYMLINK ${link})
    get_filename_component(parent ${link} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    file(CREATE_LINK ${DLC_LAYERS_SOURCE_DIR}/${DLC_LAYER_${layer}_FOLDER} ${link} SYMBOLIC)
  endif()
  set(${out_var} ${root} PARENT_SCOPE)
endfunction()

# Stops the configuration when `target` (of `layer`) is given a dependency the table forbids.
function(_dlc_check_layering target layer sources deps)
  if(NOT DEFINED DLC_LAYER_${layer}_KIND)
    message(FATAL_ERROR "${target}: no layer '${layer}' in ${DLC_LAYERS_TABLE}; "
                        "use one of ${DLC_LAYERS}")
  endif()
  set(folder ${DLC_LAYERS_SOURCE_DIR}/${DLC_LAYER_${layer}_FOLDER})
  foreach(source ${sources})
    get_filename_component(path ${source} ABSOLUTE)
    string(FIND "${path}" "${folder}/" at)
    if(NOT at EQUAL 0)
      message(FATAL_ERROR "${target} (layer ${layer}) compiles ${source}, which is not in "
                          "${DLC_LAYER_${layer}_FOLDER}/: a file's folder is its layer")
    endif()
  endforeach()
  foreach(dep ${deps})
    get_property(dep_layer GLOBAL PROPERTY DLC_LAYER_OF_${dep})
    if(dep_layer)
      if(NOT dep_layer STREQUAL layer AND NOT dep_layer IN_LIST DLC_LAYER_${layer}_REACHES)
        message(FATAL_ERROR "${target} (layer ${layer}) links ${dep} of layer ${dep_layer}, "
                            "which ${layer} may not use (it uses ${DLC_LAYER_${layer}_REACHES}; "
                            "${DLC_LAYERS_TABLE}): move the code, or change the table if the "
                            "arrow is right")
      endif()
    elseif(dep MATCHES "^dlc_")
      message(FATAL_ERROR "${target} (layer ${layer}) links ${dep}, which is not a dlc target "
                          "defined before it: define the lower layers first")
    elseif(dep STREQUAL "PkgConfig::LCM" AND DLC_LAYER_${layer}_KIND STREQUAL "model")
      message(FATAL_ERROR "${target} is in model layer ${layer} but links LCM: models must not "
                          "know LCM; move the code that needs it to transport or an endpoint")
    endif()
  endforeach()
endfunction()

# Records `target` as belonging to `layer` (for the targets made without the functions below,
# e.g. the generated message types).
function(dlc_set_layer target layer)
  set_property(GLOBAL PROPERTY DLC_LAYER_OF_${target} ${layer})
endfunction()

function(dlc_add_library name)
  cmake_parse_arguments(ARG "" "LAYER" "SOURCES;DEPS" ${ARGN})
  _dlc_check_layering(${name} "${ARG_LAYER}" "${ARG_SOURCES}" "${ARG_DEPS}")
  add_library(${name} STATIC ${ARG_SOURCES})
  dlc_layer_include_root(${ARG_LAYER} root)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${root}> $<INSTALL_INTERFACE:include>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  dlc_set_layer(${name} ${ARG_LAYER})
  # A program's libraries serve its program and the tests; only the layers' are installed.
  if(NOT DLC_LAYER_${ARG_LAYER}_KIND STREQUAL "program")
    set_property(GLOBAL APPEND PROPERTY DLC_LIBRARIES ${name})
  endif()
endfunction()

# An executable in build/bin, with the command-line behaviour every program shares
# (dlc_command_line, dlc/app/command_line.h).
function(dlc_add_program name)
  cmake_parse_arguments(ARG "" "LAYER" "SOURCES;DEPS" ${ARGN})
  _dlc_check_layering(${name} "${ARG_LAYER}" "${ARG_SOURCES}" "${ARG_DEPS};dlc_command_line")
  add_executable(${name} ${ARG_SOURCES})
  dlc_layer_include_root(${ARG_LAYER} root)
  target_include_directories(${name} PRIVATE ${root})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} dlc_command_line)
  if(TARGET CLI11::CLI11)
    target_link_libraries(${name} PRIVATE CLI11::CLI11)
  endif()
  set_property(GLOBAL APPEND PROPERTY DLC_PROGRAMS ${name})
endfunction()
