# A granflow plugin built outside the granflow tree, against an installed
# granflow (cmake --install build --prefix PREFIX):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build
# gives build/granflow_stokes_drag.so; a scene finds it through
# `plugins: paths:` or GRANFLOW_PLUGIN_PATH.
cmake_minimum_required(VERSION 3.22)
project(stokes_drag_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(granflow REQUIRED)
granflow_add_plugin(stokes_drag stokes_drag.cpp)
