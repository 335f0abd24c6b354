# The fuzz target of the case parser, fuzz_case_parser.cpp (docs/stability.md, "Fuzzing").
#
# FIBRENET_FUZZ=ON (clang; the top-level CMakeLists.txt compiles everything with ASan/UBSan and
# adds this directory): the libFuzzer binary fuzz_case_parser, and nothing else.
if(FIBRENET_FUZZ)
  add_executable(fuzz_case_parser fuzz_case_parser.cpp)
  target_link_libraries(fuzz_case_parser PRIVATE fibredem)
  target_link_options(fuzz_case_parser PRIVATE -fsanitize=fuzzer)
  return()
endif()

# The test suite (tests/CMakeLists.txt adds this directory), any compiler:
# fuzz.case_parser.replay: the corpus fed once to the target, built here (g++ Release) with a
# plain main(), replay_main.cpp.
add_executable(fuzz_case_parser_replay fuzz_case_parser.cpp replay_main.cpp)
target_link_libraries(fuzz_case_parser_replay PRIVATE fibredem)
add_test(NAME fuzz.case_parser.replay
         COMMAND fuzz_case_parser_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(fuzz.case_parser.replay PROPERTIES LABELS fuzz TIMEOUT 120)

# Where clang++ links and runs a libFuzzer binary (Debian: clang-14, libclang-rt-14-dev):
# fuzz.case_parser.clang_build configures a separate clang build, ${CMAKE_CURRENT_BINARY_DIR}/clang
# (FIBRENET_FUZZ=ON), and builds only fuzz_case_parser (libfibredem and libfibrecfd with it);
# fuzz.case_parser.libfuzzer replays the corpus and fuzzes for a bounded time with a fixed seed
# (run_libfuzzer.sh). The clang++: -DFIBRENET_FUZZ_CXX=PATH, else this build's compiler if it is
# clang, else clang++ on PATH; -DFIBRENET_FUZZ_CXX= (empty) leaves both tests out.
if(DEFINED FIBRENET_FUZZ_CXX)
  set(_fuzz_cxx "${FIBRENET_FUZZ_CXX}")
elseif(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(_fuzz_cxx ${CMAKE_CXX_COMPILER})
else()
  find_program(FIBRENET_CLANGXX NAMES clang++ clang++-14 DOC "clang++ for the libFuzzer test")
  set(_fuzz_cxx "")
  if(FIBRENET_CLANGXX)
    set(_fuzz_cxx ${FIBRENET_CLANGXX})
  endif()
endif()

set(_fuzz_ok FALSE)
if(_fuzz_cxx)
  # The C compiler of that build: clang++[-N] → clang[-N].
  get_filename_component(_fuzz_dir ${_fuzz_cxx} DIRECTORY)
  get_filename_component(_fuzz_name ${_fuzz_cxx} NAME)
  string(REPLACE "clang++" "clang" _fuzz_cc_name ${_fuzz_name})
  if(_fuzz_dir)
    set(_fuzz_cc ${_fuzz_dir}/${_fuzz_cc_name})
  else()
    set(_fuzz_cc ${_fuzz_cc_name})
  endif()
  # Probe: link and run an empty target with libFuzzer, ASan and UBSan.
  set(_probe ${CMAKE_CURRENT_BINARY_DIR}/libfuzzer_probe)
  file(MAKE_DIRECTORY ${_probe})
  file(WRITE ${_probe}/probe.cpp "#include <cstddef>\n#include <cstdint>\n"
       "extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
  execute_process(COMMAND ${_fuzz_cxx} -fsanitize=fuzzer,address,undefined probe.cpp
                          -o probe
                  WORKING_DIRECTORY ${_probe} RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_VARIABLE _err)
  if(_rc EQUAL 0)
    execute_process(COMMAND ./probe -runs=1 WORKING_DIRECTORY ${_probe} RESULT_VARIABLE _rc
                    OUTPUT_QUIET ERROR_VARIABLE _err)
  endif()
  if(_rc EQUAL 0)
    set(_fuzz_ok TRUE)
  else()
    string(REGEX REPLACE "\n.*" "" _err "${_err}")
    message(STATUS "Fuzzing: ${_fuzz_cxx} cannot link or run a libFuzzer binary "
                   "(${_err}); only the corpus replay is tested (Debian: apt install clang-14 "
                   "libclang-rt-14-dev)")
  endif()
else()
  message(STATUS "Fuzzing: no clang++ (FIBRENET_FUZZ_CXX); only the corpus replay is tested "
                 "(Debian: apt install clang-14 libclang-rt-14-dev)")
endif()

if(_fuzz_ok)
  message(STATUS "Fuzzing: libFuzzer test with ${_fuzz_cxx}")
  set(FIBRENET_FUZZ_MAX_RUNS 5000 CACHE STRING "libFuzzer test: at most this many executions")
  set(FIBRENET_FUZZ_MAX_SECONDS 15 CACHE STRING "libFuzzer test: at most this many seconds")
  set(FIBRENET_FUZZ_SEED 1 CACHE STRING "libFuzzer test: the mutation seed")
  set(_fuzz_build ${CMAKE_CURRENT_BINARY_DIR}/clang)
  set(_fuzz_script ${CMAKE_CURRENT_SOURCE_DIR}/run_libfuzzer.sh)
  add_test(NAME fuzz.case_parser.clang_build
           COMMAND /bin/bash ${_fuzz_script} build ${PROJECT_SOURCE_DIR} ${_fuzz_build}
                   ${_fuzz_cxx} ${_fuzz_cc} 2)
  # The clang build compiles the whole library under ASan/UBSan on 2 jobs.
  set_tests_properties(fuzz.case_parser.clang_build PROPERTIES LABELS fuzz TIMEOUT 1200
                       PROCESSORS 2 FIXTURES_SETUP fuzz_clang_build)
  add_test(NAME fuzz.case_parser.libfuzzer
           COMMAND /bin/bash ${_fuzz_script} fuzz ${PROJECT_SOURCE_DIR} ${_fuzz_build}
                   ${FIBRENET_FUZZ_MAX_RUNS} ${FIBRENET_FUZZ_MAX_SECONDS} ${FIBRENET_FUZZ_SEED})
  set_tests_properties(fuzz.case_parser.libfuzzer PROPERTIES LABELS fuzz TIMEOUT 300
                       FIXTURES_REQUIRED fuzz_clang_build)
endif()
