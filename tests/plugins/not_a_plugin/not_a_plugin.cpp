// Test library: a valid shared library without a granflow entry function.
extern "C" int granflow_not_a_plugin_answer() { return 42; }
