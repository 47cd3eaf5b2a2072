# The hdf5 writer links HDF5 itself (the core links it privately).
find_package(HDF5 REQUIRED COMPONENTS C)
target_link_libraries(${GRANFLOW_PLUGIN_TARGET} PRIVATE hdf5::hdf5 ${CMAKE_DL_LIBS})
