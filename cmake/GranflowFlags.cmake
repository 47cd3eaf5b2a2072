# The compile flags of granflow's own code, declared once: the core, the
# command line, the plugins and the tests (CMakeLists.txt adds them to every
# target of the build), and plugins built out of tree with granflow_add_plugin
# (GranflowPlugin.cmake includes this file; both are installed).
#
# GRANFLOW_SIMD_FLAGS: the contact loops (granflow/contact_loop.hpp, a
# header every contact law compiles) compute batches of contacts in SIMD:
# sqrt must not set errno and floating-point operations may be speculated
# (both needed to vectorise a loop with selects; nothing here reads errno or
# traps on FP exceptions), and `#pragma omp simd` is honoured without the
# OpenMP runtime.
set(GRANFLOW_SIMD_FLAGS -fno-math-errno -fno-trapping-math -fopenmp-simd)
#
# GRANFLOW_WARNING_FLAGS: the one warning set.
# GRANFLOW_WERROR (an option of the granflow build, off by default; .ci/run
# turns it on) makes every warning an error. The dependencies' headers (Eigen,
# yaml-cpp, Boost, HDF5, GoogleTest) do not warn: they come from imported
# targets or /usr/include, which the compiler searches as system directories.
set(GRANFLOW_WARNING_FLAGS -Wall -Wextra -Wshadow -Wconversion -Wsign-conversion)
if(GRANFLOW_WERROR)
  list(APPEND GRANFLOW_WARNING_FLAGS -Werror)
endif()
