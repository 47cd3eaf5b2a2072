add_library(granflow_core SHARED
  src/errors.cpp src/units.cpp src/yaml_tree.cpp src/parameters.cpp src/state.cpp src/particles.cpp src/contact_history.cpp src/grid_fields.cpp src/stages.cpp
  src/registry.cpp src/plugin_loader.cpp src/scenario.cpp src/scheduler.cpp src/simulation.cpp
  src/version.cpp src/neighbors.cpp src/parallel.cpp src/diagnostics.cpp src/provenance.cpp
  src/progress.cpp src/checkpoint.cpp src/simulation_checkpoint.cpp src/gas_coupling.cpp
  src/user_config.cpp src/output_folder.cpp src/durable_file.cpp src/hdf5_support.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/build_id.cpp)
# The build id, regenerated at every build (only rewritten when it changed).
add_custom_target(granflow_build_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/build_id.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/BuildId.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/build_id.cpp
  COMMENT "build id" VERBATIM)
add_library(granflow::core ALIAS granflow_core)
add_dependencies(granflow_core granflow_build_id)
target_include_directories(granflow_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(granflow_core PUBLIC Eigen3::Eigen Boost::headers PRIVATE yaml-cpp Boost::filesystem ${CMAKE_DL_LIBS})
# Checkpoints are HDF5 files (checkpoint.cpp); private: plugins and apps need no HDF5.
find_package(HDF5 REQUIRED COMPONENTS C)
target_link_libraries(granflow_core PRIVATE hdf5::hdf5)
# OpenMP only inside the core (parallel.cpp): plugins get threads through
# granflow/parallel.hpp and need no OpenMP flags of their own.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(granflow_core PRIVATE OpenMP::OpenMP_CXX)
  target_compile_definitions(granflow_core PRIVATE GRANFLOW_HAVE_OPENMP=1)
endif()
target_compile_definitions(granflow_core PRIVATE GRANFLOW_VERSION="${PROJECT_VERSION}")
set_target_properties(granflow_core PROPERTIES OUTPUT_NAME granflow_core EXPORT_NAME core
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
install(TARGETS granflow_core EXPORT granflowTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/granflow DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
