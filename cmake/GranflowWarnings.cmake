# The one warning set of granflow's own code: the core, the command line, the
# plugins and the tests (CMakeLists.txt adds it to every target of the build),
# and plugins built out of tree with granflow_add_plugin (GranflowPlugin.cmake
# includes this file; both are installed).
# GRANFLOW_WERROR (an option of the granflow build, off by default; .ci/run
# turns it on) makes every warning an error. The dependencies' headers (Eigen,
# yaml-cpp, Boost, HDF5, GoogleTest) do not warn: they come from imported
# targets or /usr/include, which the compiler searches as system directories.
set(GRANFLOW_WARNING_FLAGS -Wall -Wextra -Wshadow -Wconversion -Wsign-conversion)
if(GRANFLOW_WERROR)
  list(APPEND GRANFLOW_WARNING_FLAGS -Werror)
endif()
