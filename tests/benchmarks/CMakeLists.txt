# Benchmarks (not timed tests, not part of ctest): tests/benchmarks/run_all.sh BUILD_DIR runs them.
add_executable(b1_settling b1_settling.cpp)
target_link_libraries(b1_settling PRIVATE fibredem)
add_executable(b2_deposition b2_deposition.cpp)
target_link_libraries(b2_deposition PRIVATE fibredem)
add_executable(work_precision work_precision.cpp)
target_link_libraries(work_precision PRIVATE fibredem)
