granflow_add_plugin(stokes stokes.cpp)
