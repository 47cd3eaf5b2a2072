# All in-tree plugins, as one target (for builds that need just the plugins).
add_custom_target(granflow_plugins)
# One plugin per folder: plugins/<family>/<name>/ builds granflow_<name>.so
# from the .cpp files in it; the folder's name is the plugin's (and its main
# component's), typed nowhere else. A folder's own CMakeLists.txt, when it
# has one, is only for what the plugin needs beyond the core (a library to
# link: plugins/output/hdf5/); it finds its target in GRANFLOW_PLUGIN_TARGET.
file(GLOB plugin_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS */*)
foreach(dir IN LISTS plugin_dirs)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} OR NOT sources)
    continue()
  endif()
  get_filename_component(name ${dir} NAME)
  granflow_add_plugin(${name} ${sources})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    set(GRANFLOW_PLUGIN_TARGET granflow_plugin_${name})
    add_subdirectory(${dir})
  endif()
endforeach()
