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
    granflow_plugin_api_mismatch granflow_not_a_plugin)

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
add_executable(granflow_verification_tests ${verification_sources})
target_link_libraries(granflow_verification_tests PRIVATE granflow_core GTest::gtest_main)
target_include_directories(granflow_verification_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(granflow_verification_tests PRIVATE ${test_defs})
add_dependencies(granflow_verification_tests ${test_plugins})
gtest_discover_tests(granflow_verification_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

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

# Every file and folder the docs name exists (README.md, docs/**/*.md).
add_test(NAME docs_name_real_paths COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/docs_paths_test.py
                                           ${CMAKE_SOURCE_DIR})
set_tests_properties(docs_name_real_paths PROPERTIES LABELS tools TIMEOUT 60)
