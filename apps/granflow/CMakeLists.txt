add_executable(granflow main.cpp sweep.cpp study.cpp)
target_link_libraries(granflow PRIVATE granflow_core)
install(TARGETS granflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
