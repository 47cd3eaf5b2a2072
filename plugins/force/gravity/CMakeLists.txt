granflow_add_plugin(gravity gravity.cpp)
