#!/usr/bin/env bash
# Time to solution (docs/benchmarks.md): the whole chain of a case, each stage's wall time and
# bead-steps per second, and as the last line `total: <seconds> s`.
#   usage: tests/benchmarks/time_to_solution.sh BUILD_DIR [CASE] [--np N] [--output DIR]
#          (CASE default: cases/forming_realistic/case.toml; N: MPI ranks, default 1)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:?usage: time_to_solution.sh BUILD_DIR [CASE] [--np N] [--output DIR]}
shift
case_file=$here/../../cases/forming_realistic/case.toml
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then case_file=$1; shift; fi
fibrenet=$build/dem/fibrenet
[ -x "$fibrenet" ] || { echo "error: $fibrenet not built (make)" >&2; exit 1; }
exec /usr/bin/python3 "$here/time_to_solution.py" "$fibrenet" "$case_file" "$@"
