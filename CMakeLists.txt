cmake_minimum_required(VERSION 3.22)
# C: FindHDF5 checks the HDF5 C library with a C compiler (plugins/output/hdf5).
project(granflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
# compile_commands.json for clang-tidy (tools/check.sh) and editors.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(GRANFLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRANFLOW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANFLOW_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(GRANFLOW_LONG_TESTS "Include the long physics tests" ON)
option(GRANFLOW_NATIVE "Optimise for the CPU of the build machine (-march=native)" ON)
option(GRANFLOW_WERROR "Treat compiler warnings as errors (CI builds with it)" OFF)

# Every target of this build (core, app, plugins, tests) compiles with the
# flags of cmake/GranflowFlags.cmake: the SIMD flags the contact loops need and
# the warning set (with -Werror under GRANFLOW_WERROR).
include(cmake/GranflowFlags.cmake)
add_compile_options(${GRANFLOW_SIMD_FLAGS} ${GRANFLOW_WARNING_FLAGS})
if(GRANFLOW_NATIVE)
  add_compile_options(-march=native)
endif()

# One layout for the build tree and the install tree: executables in bin/, the
# core library in lib/, plugins in lib/granflow/plugins. The loader finds the
# plugin folder relative to the core library, so both trees work unchanged.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
file(STRINGS core/include/granflow/version.hpp _api REGEX "^#define GRANFLOW_CORE_PLUGIN_API_VERSION [0-9]+")
string(REGEX MATCH "[0-9]+$" GRANFLOW_PLUGIN_API_VERSION "${_api}")
set(GRANFLOW_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/granflow/plugins)
set(GRANFLOW_TEST_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/granflow/test-plugins)

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN/../..")
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

if(GRANFLOW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GRANFLOW_FUZZ)
  # Coverage instrumentation in every library (not only the fuzz target), so
  # libFuzzer is guided by the loader's and the plugins' branches.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.70 REQUIRED COMPONENTS filesystem)

# Build id recorded in every run's provenance: the git revision (and
# "-dirty"), found at every build by cmake/BuildId.cmake (core/CMakeLists.txt).

include(cmake/GranflowPlugin.cmake)

add_subdirectory(core)
add_subdirectory(apps/granflow)
add_subdirectory(plugins)

if(GRANFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANFLOW_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# CMake package for out-of-tree plugins: find_package(granflow) + granflow_add_plugin().
include(CMakePackageConfigHelpers)
install(EXPORT granflowTargets NAMESPACE granflow:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granflow)
configure_package_config_file(cmake/granflowConfig.cmake.in
  ${CMAKE_BINARY_DIR}/granflowConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granflow)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/granflowConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/granflowConfig.cmake ${CMAKE_BINARY_DIR}/granflowConfigVersion.cmake
              cmake/GranflowPlugin.cmake cmake/GranflowFlags.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granflow)
