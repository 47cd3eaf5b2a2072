# libFuzzer targets (configure with clang and -DGRANFLOW_FUZZ=ON; see
# docs/fuzzing.md and tools/fuzz.sh): the scenario loader and the readers.
foreach(target scenario_fuzzer checkpoint_fuzzer checkpoint_dataset_fuzzer lammps_data_fuzzer particle_list_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE granflow_core)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE GRANFLOW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios/examples"
                                               GRANFLOW_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()
# The dataset-level checkpoint fuzzer writes its HDF5 files itself.
find_package(HDF5 REQUIRED COMPONENTS C)
target_link_libraries(checkpoint_dataset_fuzzer PRIVATE hdf5::hdf5)
