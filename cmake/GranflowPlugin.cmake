# granflow_add_plugin(<name> <sources>...)
#
# Builds one granflow plugin: a shared module named granflow_<name>.so that
# links the core library. In the granflow tree it lands in the build's plugin
# folder and is installed beside the other plugins; out of tree (after
# find_package(granflow)) it lands in the caller's build folder, which a scene
# names under `plugins: paths:` or GRANFLOW_PLUGIN_PATH.
#
# Options: OUTPUT_DIRECTORY <dir> to put the module elsewhere (tests use it),
#          NO_INSTALL to keep it out of `cmake --install`.
include(${CMAKE_CURRENT_LIST_DIR}/GranflowFlags.cmake)

function(granflow_add_plugin name)
  cmake_parse_arguments(GFP "NO_INSTALL" "OUTPUT_DIRECTORY" "" ${ARGN})
  set(target granflow_plugin_${name})
  add_library(${target} MODULE ${GFP_UNPARSED_ARGUMENTS})
  # The plugin's name, typed once (GRANFLOW_PLUGIN in granflow/plugin.hpp reads it).
  target_compile_definitions(${target} PRIVATE GRANFLOW_PLUGIN_NAME="${name}")
  if(TARGET granflow_core)
    target_link_libraries(${target} PRIVATE granflow_core)
  else()
    target_link_libraries(${target} PRIVATE granflow::core)
  endif()
  # Unresolved symbols are a build error here, not a load error later (not
  # under clang's sanitizers, whose runtime only executables link).
  if(NOT GRANFLOW_FUZZ)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
  # granflow's flags (cmake/GranflowFlags.cmake: the SIMD flags the core's
  # contact loop header needs, the warning set), out of tree too.
  target_compile_options(${target} PRIVATE ${GRANFLOW_SIMD_FLAGS} ${GRANFLOW_WARNING_FLAGS})
  # Out of tree, the core's -march=native too (in the tree, CMakeLists.txt
  # adds it to every target): a contact law compiled without it would run its
  # batches 2 doubles wide instead of the core's width.
  if(NOT TARGET granflow_core AND granflow_BUILT_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME granflow_${name}
                        CXX_VISIBILITY_PRESET hidden)
  if(GFP_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GFP_OUTPUT_DIRECTORY})
  elseif(DEFINED GRANFLOW_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRANFLOW_PLUGIN_OUTPUT_DIR})
  endif()
  if(TARGET granflow_core AND NOT GFP_NO_INSTALL)
    add_dependencies(granflow_plugins ${target})
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/granflow/plugins)
  endif()
endfunction()
