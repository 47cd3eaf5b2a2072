granflow_add_plugin(watchdog watchdog.cpp)
