#!/bin/bash
# The libFuzzer test of the case parser (docs/stability.md, "Fuzzing"); ctest runs both steps
# (tests/fuzz/CMakeLists.txt):
#   run_libfuzzer.sh build SOURCE_DIR FUZZ_BUILD_DIR CLANGXX CLANG JOBS
#     configures FUZZ_BUILD_DIR with clang, FIBRENET_FUZZ=ON (ASan, UBSan), and builds only the
#     target fuzz_case_parser (with libfibredem and libfibrecfd)
#   run_libfuzzer.sh fuzz SOURCE_DIR FUZZ_BUILD_DIR RUNS SECONDS SEED
#     replays tests/fuzz/corpus, then fuzzes until RUNS executions (the corpus's included) or
#     SECONDS since the start, whichever comes first, mutating with SEED. With address-space
#     randomisation off (setarch -R, where allowed) a run repeats: the same binary and corpus
#     give the same inputs, as far as it gets in SECONDS. New inputs go to FUZZ_BUILD_DIR/new_corpus (emptied each run;
#     tests/fuzz/corpus is only read); a crash, sanitizer report, exception other than
#     fibredem::Error, timeout or memory blow-up fails the test and leaves the input in
#     FUZZ_BUILD_DIR/artifacts (also emptied each run).
set -euo pipefail
mode=$1 src=$2 dir=$3

case $mode in
build)
  cxx=$4 cc=$5 jobs=$6
  unset MAKEFLAGS MFLAGS MAKELEVEL  # an outer make's jobserver is not this build's
  cmake -S "$src" -B "$dir" --log-level=WARNING -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_C_COMPILER="$cc" -DFIBRENET_FUZZ=ON -DFIBRENET_TESTS=OFF -DFIBRENET_NATIVE=OFF \
    -DFIBRENET_WITH_OPENFOAM=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g"
  cmake --build "$dir" --target fuzz_case_parser -j "$jobs"
  ;;
fuzz)
  runs=$4 seconds=$5 seed=$6
  fuzzer=$dir/tests/fuzz/fuzz_case_parser
  artifacts=$dir/artifacts
  rm -rf "$dir/new_corpus" "$artifacts"
  mkdir -p "$dir/new_corpus" "$artifacts"
  # Leak checking off, as in the manual runs: LeakSanitizer stops the process with ptrace, which
  # some containers refuse. Set ASAN_OPTIONS to change it.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0}
  # Stack traces with file:line: clang's llvm-symbolizer (Debian: llvm-14), if not on PATH.
  if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ] && ! command -v llvm-symbolizer >/dev/null; then
    cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$dir/CMakeCache.txt")
    symbolizer=$("$cxx" --print-prog-name=llvm-symbolizer)
    if [ -x "$symbolizer" ]; then export ASAN_SYMBOLIZER_PATH=$symbolizer; fi
  fi
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
  # libFuzzer's table of recent comparisons holds pointers: fixed addresses, repeatable mutations.
  fixed=()
  if setarch "$(uname -m)" -R true 2>/dev/null; then fixed=(setarch "$(uname -m)" -R); fi
  echo "${fixed[*]} $fuzzer -seed=$seed -runs=$runs -max_total_time=$seconds ..."
  rc=0
  "${fixed[@]}" "$fuzzer" -seed="$seed" -runs="$runs" -max_total_time="$seconds" -timeout=20 \
    -rss_limit_mb=3072 -max_len=8192 -dict="$src/tests/fuzz/case.dict" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$dir/new_corpus" "$src/tests/fuzz/corpus" 2>&1 || rc=$?
  found=$(ls -A "$artifacts")
  if [ "$rc" -ne 0 ] || [ -n "$found" ]; then
    echo "FAILED: the fuzzer exited with $rc; the failing input(s), in $artifacts/:"
    for f in $found; do echo "  $artifacts/$f"; done
    echo "reproduce: $fuzzer FILE   (or, without sanitizers, fuzz_case_parser_replay FILE)"
    exit 1
  fi
  echo "no crash, no sanitizer report, no exception other than fibredem::Error;" \
    "$(ls "$dir/new_corpus" | wc -l) new inputs in $dir/new_corpus"
  ;;
*)
  echo "usage: $0 build|fuzz ..." >&2
  exit 2
  ;;
esac
