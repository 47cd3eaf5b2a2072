# libFuzzer target for the scenario loader (configure with clang and
# -DGRANFLOW_FUZZ=ON; see docs/fuzzing.md and tools/fuzz-scenario.sh).
add_executable(scenario_fuzzer scenario_fuzzer.cpp)
target_link_libraries(scenario_fuzzer PRIVATE granflow_core)
target_compile_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
target_compile_definitions(scenario_fuzzer PRIVATE GRANFLOW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios/examples")
