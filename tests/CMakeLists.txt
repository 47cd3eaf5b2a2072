find_package(GTest REQUIRED)
include(GoogleTest)
# The hdf5 writer's tests read its files back with the HDF5 C API.
find_package(HDF5 REQUIRED COMPONENTS C)

# Plugins only tests load: kept out of the default plugin folder and the install.
foreach(p harmonic_spring duplicate_gravity)
  granflow_add_plugin(${p} plugins/${p}/${p}.cpp OUTPUT_DIRECTORY ${GRANFLOW_TEST_PLUGIN_OUTPUT_DIR} NO_INSTALL)
endforeach()
# Built against a plugin API the core does not provide, to prove the loader refuses it.
granflow_add_plugin(api_mismatch plugins/api_mismatch/api_mismatch.cpp
                    OUTPUT_DIRECTORY ${GRANFLOW_TEST_PLUGIN_OUTPUT_DIR} NO_INSTALL)
target_compile_definitions(granflow_plugin_api_mismatch PRIVATE GRANFLOW_PLUGIN_API_VERSION_OVERRIDE=999)
# The right API version but another layout of State, to prove the loader refuses that too.
granflow_add_plugin(layout_mismatch plugins/layout_mismatch/layout_mismatch.cpp
                    OUTPUT_DIRECTORY ${GRANFLOW_TEST_PLUGIN_OUTPUT_DIR} NO_INSTALL)
# A valid shared library that is not a granflow plugin (no entry function).
add_library(granflow_not_a_plugin MODULE plugins/not_a_plugin/not_a_plugin.cpp)
set_target_properties(granflow_not_a_plugin PROPERTIES PREFIX "" OUTPUT_NAME granflow_not_a_plugin
                      LIBRARY_OUTPUT_DIRECTORY ${GRANFLOW_TEST_PLUGIN_OUTPUT_DIR})

set(test_defs
  GRANFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GRANFLOW_BINARY_DIR="${CMAKE_BINARY_DIR}"
  GRANFLOW_EXE="$<TARGET_FILE:granflow>"
  GRANFLOW_TEST_PLUGIN_DIR="${GRANFLOW_TEST_PLUGIN_OUTPUT_DIR}")
set(test_plugins granflow_plugin_harmonic_spring granflow_plugin_duplicate_gravity
    granflow_plugin_api_mismatch granflow_plugin_layout_mismatch granflow_not_a_plugin)

file(GLOB unit_sources CONFIGURE_DEPENDS unit/*.cpp)
add_executable(granflow_unit_tests ${unit_sources})
target_link_libraries(granflow_unit_tests PRIVATE granflow_core GTest::gtest_main hdf5::hdf5 ${CMAKE_DL_LIBS})
target_include_directories(granflow_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(granflow_unit_tests PRIVATE ${test_defs})
add_dependencies(granflow_unit_tests granflow ${test_plugins})
gtest_discover_tests(granflow_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
# GCC 12 under -fsanitize (tools/sanitize.sh, -O1) reports -Wmaybe-uninitialized
# inside libstdc++'s <regex> (std::function moved in _NFA::_M_insert_*), which
# three unit tests use: a false positive of the kind GCC's manual warns of for
# sanitizer builds. Off for this target in that build only; everything else,
# and this target in the normal build, keeps the warning.
if(GRANFLOW_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(granflow_unit_tests PRIVATE -Wno-maybe-uninitialized)
endif()

file(GLOB verification_sources CONFIGURE_DEPENDS verification/*.cpp)
# A plugin's own tests live in its folder: plugins/<family>/<name>/tests/*.cpp.
file(GLOB plugin_test_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/plugins/*/*/tests/*.cpp)
list(APPEND verification_sources ${plugin_test_sources})
add_executable(granflow_verification_tests ${verification_sources})
target_link_libraries(granflow_verification_tests PRIVATE granflow_core GTest::gtest_main)
target_include_directories(granflow_verification_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(granflow_verification_tests PRIVATE ${test_defs})
add_dependencies(granflow_verification_tests ${test_plugins})
gtest_discover_tests(granflow_verification_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# The fast regression of the segregation mechanism (regression/): minutes, so
# left out of the sanitizer build (tools/sanitize.sh runs the other labels).
add_executable(granflow_regression_tests regression/segregation_regression_test.cpp)
target_link_libraries(granflow_regression_tests PRIVATE granflow_core GTest::gtest_main)
target_include_directories(granflow_regression_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(granflow_regression_tests PRIVATE ${test_defs})
add_dependencies(granflow_regression_tests granflow granflow_plugins)
gtest_discover_tests(granflow_regression_tests PROPERTIES LABELS regression TIMEOUT 900 DISCOVERY_TIMEOUT 60)

# Golden-output tests (golden/golden_test.cpp, docs/contributing.md): each
# plugins/<family>/<name>/golden/<case>.yaml beside its <case>.expected.yaml.
# The glob runs again at every build (CONFIGURE_DEPENDS), so a plugin's new
# case is picked up without editing this file; the list goes into a generated
# header, rewritten only when it changes (then the tests are discovered anew).
file(GLOB golden_scenes CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/plugins/*/*/golden/*.yaml)
list(FILTER golden_scenes EXCLUDE REGEX "\\.expected\\.yaml$")
list(SORT golden_scenes)
set(golden_list "")
foreach(scene IN LISTS golden_scenes)
  string(APPEND golden_list "    \"${scene}\",\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/golden/golden_cases.hpp
     CONTENT "// Generated by tests/CMakeLists.txt: the golden scenes, relative to the source folder.\n#pragma once\nconstexpr const char* kGoldenScenes[] = {\n${golden_list}    nullptr};\n")
add_executable(granflow_golden_tests golden/golden_test.cpp)
target_link_libraries(granflow_golden_tests PRIVATE granflow_core yaml-cpp GTest::gtest_main)
target_include_directories(granflow_golden_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/golden)
# The arithmetic of this build as the golden files record it: the compiler
# and the flags that can change a floating-point result (optimisation level,
# target, math options), not warnings, debug info, defines or sanitizers.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
separate_arguments(config_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}}")
get_directory_property(dir_options COMPILE_OPTIONS)
set(golden_arithmetic ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION})
foreach(flag IN LISTS config_flags dir_options)
  if(NOT flag MATCHES "^-(W|g|D|fsanitize|fno-sanitize|fno-omit-frame-pointer)")
    list(APPEND golden_arithmetic ${flag})
  endif()
endforeach()
list(JOIN golden_arithmetic " " golden_arithmetic)
target_compile_definitions(granflow_golden_tests PRIVATE ${test_defs} GRANFLOW_GOLDEN_ARITHMETIC="${golden_arithmetic}")
# The scenes load the in-tree plugins by name.
add_dependencies(granflow_golden_tests granflow_plugins ${test_plugins})
# NO_PRETTY_VALUES: the case name is the test name, without the scene that PrintTo shows.
gtest_discover_tests(granflow_golden_tests NO_PRETTY_VALUES PROPERTIES LABELS golden DISCOVERY_TIMEOUT 60)

# Out-of-tree plugin: install this build into a temporary prefix, build
# examples/out_of_tree_plugin against it with find_package(granflow), run its scene.
if(NOT GRANFLOW_SANITIZE)
  add_test(NAME out_of_tree_plugin
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree/build_and_run.sh
                   ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/examples/out_of_tree_plugin ${CMAKE_CURRENT_BINARY_DIR}/oot)
  set_tests_properties(out_of_tree_plugin PROPERTIES LABELS install TIMEOUT 600)
endif()

# tools/render.py (python3-matplotlib, python3-h5py) on small runs of the built granflow.
add_test(NAME render_pictures
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/render/render_test.py $<TARGET_FILE:granflow>
                 ${CMAKE_SOURCE_DIR}/tools/render.py)
set_tests_properties(render_pictures PROPERTIES LABELS tools TIMEOUT 300)
add_test(NAME flight_heights
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/render/flight_heights_test.py $<TARGET_FILE:granflow>
                 ${CMAKE_SOURCE_DIR}/tools/flight_heights.py)
set_tests_properties(flight_heights PROPERTIES LABELS tools TIMEOUT 120)
add_test(NAME layers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/render/layers_test.py $<TARGET_FILE:granflow>
                 ${CMAKE_SOURCE_DIR}/tools/layers.py)
set_tests_properties(layers PROPERTIES LABELS tools TIMEOUT 120)
add_test(NAME drag_factor
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/render/drag_factor_test.py $<TARGET_FILE:granflow>
                 ${CMAKE_SOURCE_DIR}/tools/drag_factor.py)
set_tests_properties(drag_factor PROPERTIES LABELS tools TIMEOUT 120)
add_test(NAME cycle_report
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/render/cycle_report_test.py
                 ${CMAKE_SOURCE_DIR}/tools/cycle_report.py)
set_tests_properties(cycle_report PROPERTIES LABELS tools TIMEOUT 60)

# Every file and folder the docs name exists (README.md, docs/**/*.md).
add_test(NAME docs_name_real_paths COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/docs_paths_test.py
                                           ${CMAKE_SOURCE_DIR})
set_tests_properties(docs_name_real_paths PROPERTIES LABELS tools TIMEOUT 60)
