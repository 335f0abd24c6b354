#!/usr/bin/env bash
# All benchmarks (docs/benchmarks.md): usage tests/benchmarks/run_all.sh BUILD_DIR [WORK_DIR]
# WORK_DIR (default /tmp/fibrenet-bench) holds the formed network of B3–B5 and the skips.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:?usage: run_all.sh BUILD_DIR [WORK_DIR]}
work=${2:-/tmp/fibrenet-bench}
"$here/b1_compare.sh" "$build"
"$build/tests/benchmarks/b2_deposition" 2000
"$here/network_bench.sh" "$build" "$work"
"$here/skips.sh" "$build" "$work"
"$here/time_to_solution.sh" "$build"
"$here/mpi_speedup.sh" "$build"
"$here/scaling_model.py" "$build"
