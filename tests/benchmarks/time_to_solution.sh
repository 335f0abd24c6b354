#!/usr/bin/env bash
# Time to solution (docs/benchmarks.md): the whole chain of a case, each stage's wall time and
# bead-steps per second, and as the last line `total: <seconds> s`.
#   usage: tests/benchmarks/time_to_solution.sh BUILD_DIR [CASE]
#          (CASE default: cases/forming_realistic/case.toml)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:?usage: time_to_solution.sh BUILD_DIR [CASE]}
case_file=${2:-$here/../../cases/forming_realistic/case.toml}
fibrenet=$build/dem/fibrenet
[ -x "$fibrenet" ] || { echo "error: $fibrenet not built (make)" >&2; exit 1; }
exec /usr/bin/python3 "$here/time_to_solution.py" "$fibrenet" "$case_file"
