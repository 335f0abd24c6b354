#!/usr/bin/env bash
# The project's C++ sources are formatted as .clang-format says (docs/development.md):
#   tests/format/check_format.sh [CLANG_FORMAT=clang-format]
# The files are those git tracks (git ls-files), so build directories, OpenFOAM's lnInclude and
# anything untracked are never read. Exit status 1 and the names of the files that clang-format
# would change, with the command that fixes them; 0 when every file is formatted.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
clang_format=${1:-clang-format}
command -v "$clang_format" > /dev/null ||
  { echo "error: $clang_format not found (apt-get install clang-format)" >&2; exit 1; }
cd "$root"
git rev-parse --is-inside-work-tree > /dev/null 2>&1 ||
  { echo "error: $root is not a git work tree: the files to check come from git ls-files" >&2; exit 1; }
mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h' '*.C' '*.H')
((${#files[@]} > 0)) || { echo "error: git ls-files lists no C++ file in $root" >&2; exit 1; }
# clang-format names each violation "FILE:LINE:COL: error: code should be clang-formatted".
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
"$clang_format" --dry-run -Werror "${files[@]}" 2> "$log" || status=$?
mapfile -t bad < <(sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' "$log" | sort -u)
if ((status != 0 || ${#bad[@]} > 0)); then
  if ((${#bad[@]} == 0)); then
    echo "error: $clang_format failed (exit status $status):" >&2
    cat "$log" >&2
    exit 1
  fi
  echo "error: ${#bad[@]} of ${#files[@]} C++ files are not formatted as .clang-format says:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "fix: $clang_format -i FILE... (each file above; all of them:" \
       "$clang_format -i \$(git ls-files -- '*.cpp' '*.hpp' '*.h' '*.C' '*.H'))" >&2
  exit 1
fi
echo "format: all ${#files[@]} C++ files are formatted ($("$clang_format" --version))"
