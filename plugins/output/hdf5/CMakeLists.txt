find_package(HDF5 REQUIRED COMPONENTS C)
granflow_add_plugin(hdf5 hdf5.cpp xdmf.cpp)
target_link_libraries(granflow_plugin_hdf5 PRIVATE hdf5::hdf5)
target_link_libraries(granflow_plugin_hdf5 PRIVATE ${CMAKE_DL_LIBS})
