# The libFuzzer target of the case parser (FIBRENET_FUZZ=ON, clang only; the top-level
# CMakeLists.txt compiles everything with ASan/UBSan for it). Commands: docs/stability.md.
add_executable(fuzz_case_parser fuzz_case_parser.cpp)
target_link_libraries(fuzz_case_parser PRIVATE fibredem)
target_link_options(fuzz_case_parser PRIVATE -fsanitize=fuzzer)
