granflow_add_plugin(di_felice di_felice.cpp)
