# All in-tree plugins, as one target (for builds that need just the plugins).
add_custom_target(granflow_plugins)
# One plugin per folder: plugins/<family>/<name>/ builds granflow_<name>.so.
file(GLOB plugin_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} */*)
foreach(dir IN LISTS plugin_dirs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
