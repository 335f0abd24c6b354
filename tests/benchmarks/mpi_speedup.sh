#!/usr/bin/env bash
# The DEM on 2 MPI ranks against 1 (docs/parallel.md): B1 (10,000 spheres; b1_settling), B2
# at 10^5 beads (b2_deposition 4000 steps, 5000 fibres) and the deposit stage of
# cases/forming_realistic (11,502 beads, its first 10^5 steps: `fibrenet run --np`), each run
# alternately on 1 and 2 ranks REPS times, one thread per rank, with LIGGGHTS' B1 on 1 and 2 ranks
# beside them (in.b1 with processors * * 1); and rcb_weights on 2 ranks, RCB by bead counts
# against RCB by measured time. Prints each pair's bead-steps per second and ratio,
# and the load average.
#   usage: tests/benchmarks/mpi_speedup.sh BUILD_DIR [REPS]      (REPS default 3)
set -euo pipefail
build=${1:?usage: mpi_speedup.sh BUILD_DIR [REPS]}
reps=${2:-3}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

rate() {  # ranks, command...: bead-steps per second by the wall clock
  local n=$1; shift
  mpirun -np "$n" --bind-to core "$@" | sed -n 's/^bead-steps per second: \([0-9.e+]*\) (wall clock).*/\1/p'
}
pairs() {  # name, command...
  local name=$1; shift
  for r in $(seq "$reps"); do
    one=$(rate 1 "$@"); two=$(rate 2 "$@")
    awk -v n="$name" -v a="$one" -v b="$two" 'BEGIN { printf "%-8s 1 rank %.3e, 2 ranks %.3e: %.2fx\n", n, a, b, b / a }'
  done
}
echo "== load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
pairs B1 "$build/tests/benchmarks/b1_settling" --steps 10000
pairs B2 "$build/tests/benchmarks/b2_deposition" 4000 5000 1
# The deposit: generate and the deposit's first 10^5 steps of the case (its chain cut there),
# with the whole stage's row interval (1 ms / 200 rows): a rank gathers the scene at each row and
# at each of the stage's 400 settling checks.
cat > "$work/deposit.toml" <<TOML
base = "$here/../../cases/forming_realistic/case.toml"
remove = ["stages.press", "stages.bond", "stages.zd_compression", "stages.tensile",
          "stages.deposit.duration"]
[output]
timeseries_every = "5 us"
[stages.deposit]
steps = 100000
TOML
deposit_rate() {  # ranks: the deposit's bead-steps per second from its closing progress line
  "$build/dem/fibrenet" run "$work/deposit.toml" -o "$work/out$1" --np "$1" 2>&1 |
    sed -n 's/^fibrenet: deposit step .*  \([0-9.e+]*\) steps\/s  done in .*/\1/p' |
    tail -n 1 | awk '{ printf "%.4e", $1 * 11502 }'
}
for r in $(seq "$reps"); do
  one=$(deposit_rate 1); two=$(deposit_rate 2)
  awk -v a="$one" -v b="$two" 'BEGIN { printf "%-8s 1 rank %.3e, 2 ranks %.3e: %.2fx\n", "deposit", a, b, b / a }'
done
# RCB by bead counts against RCB by measured time on 2 ranks (rcb_weights.cpp: bonded fibres in
# contact in one part of the box, loose beads in the other).
for r in $(seq "$reps"); do
  beads=$(rate 2 "$build/tests/benchmarks/rcb_weights" --weights beads)
  timed=$(rate 2 "$build/tests/benchmarks/rcb_weights" --weights time)
  awk -v a="$beads" -v b="$timed" 'BEGIN { printf "%-8s RCB by beads %.3e, by time %.3e: %.2fx\n", "weights", a, b, b / a }'
done
if command -v liggghts > /dev/null; then
  "$build/tests/benchmarks/b1_settling" --steps 1 --write-data "$work/b1.data" > /dev/null
  sed 's/^processors .*/processors   * * 1/' "$here/in.b1" > "$work/in.b1"
  loop() {  # ranks: the loop time of 10,000 steps
    (cd "$work" && mpirun -np "$1" --bind-to core liggghts -in in.b1 -var data b1.data \
       -var final final -var steps 10000 -log none | sed -n 's/^Loop time of \([0-9.e+-]*\) on .* for 10000 steps.*/\1/p' | head -n 1)
  }
  for r in $(seq "$reps"); do
    one=$(loop 1); two=$(loop 2)
    awk -v a="$one" -v b="$two" 'BEGIN { printf "%-8s 1 rank %.3e, 2 ranks %.3e: %.2fx\n", "LIGGGHTS", 1e8 / a, 1e8 / b, a / b }'
  done
fi
echo "== load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
