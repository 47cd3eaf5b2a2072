granflow_add_plugin(beetstra beetstra.cpp)
