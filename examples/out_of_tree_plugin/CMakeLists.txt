# A granflow plugin built outside the granflow tree, against an installed
# granflow (cmake --install build --prefix PREFIX):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build && ctest --test-dir build
# gives build/granflow_stokes_drag.so; a scene finds it through
# GRANFLOW_PLUGIN_PATH or --plugin-path (a scene's `plugins: paths:` only with
# --allow-scene-plugins: docs/security.md).
cmake_minimum_required(VERSION 3.22)
project(stokes_drag_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(granflow REQUIRED)
granflow_add_plugin(stokes_drag stokes_drag.cpp)

# The plugin's test: run the settling scene with the installed granflow and
# compare the final velocity with Stokes' terminal velocity.
enable_testing()
add_test(NAME stokes_terminal_velocity
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_settling.sh ${GRANFLOW_EXECUTABLE}
                 ${CMAKE_CURRENT_SOURCE_DIR}/settling.yaml ${CMAKE_CURRENT_BINARY_DIR}/run)
set_tests_properties(stokes_terminal_velocity PROPERTIES
                     ENVIRONMENT GRANFLOW_PLUGIN_PATH=$<TARGET_FILE_DIR:granflow_plugin_stokes_drag>)
