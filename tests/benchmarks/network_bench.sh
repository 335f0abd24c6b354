#!/usr/bin/env bash
# B3 ZD compression, B4 tension and B5 a coupled forming step (docs/benchmarks.md):
#   tests/benchmarks/network_bench.sh BUILD_DIR [WORK_DIR=/tmp/fibrenet-bench] [B5_DURATION="0.1 ms"]
# B3, B4: cases/demo's chain runs once into WORK_DIR/demo (not again while its checkpoints are
# there); stage_bench then times the zd_compression and tensile stages from the checkpoints
# before them. B5: the deposit of cases/dry_forming (fibreFoam, in a scratch copy, since a run
# writes into its case) and the same deposit with the embedded flow of cases/demo, both cut
# after the deposit and to B5_DURATION of forming, one after the other; then, if perf is there,
# the coupled run again under `perf record` for the shares of the fluid solver and the exchange.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: network_bench.sh BUILD_DIR [WORK_DIR] [B5_DURATION]}" && pwd)
work=${2:-/tmp/fibrenet-bench}
duration=${3:-0.1 ms}
fibrenet=$build/dem/fibrenet
stage_bench=$build/tests/benchmarks/stage_bench
mkdir -p "$work"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"

# The finished lines of each stage (not the running ones).
finished() { grep -E "^fibrenet: .*(done in|generate:)" || true; }

if [ ! -f "$work/demo/zd_compression.checkpoint.h5" ]; then
  "$fibrenet" run "$root/cases/demo/case.toml" --output "$work/demo" 2>&1 | finished
fi
echo "== B3 ZD compression (cases/demo, from the bond stage's checkpoint)"
"$stage_bench" "$root/cases/demo/case.toml" "$work/demo" zd_compression
echo "== B4 tension (cases/demo, from the zd_compression stage's checkpoint)"
"$stage_bench" "$root/cases/demo/case.toml" "$work/demo" tensile

# B5. to_deposit BASE FILE: FILE extends the case file BASE with its chain cut after the deposit,
# which lasts $duration.
to_deposit() {
  cat > "$2" <<EOF
base = "$1"
remove = ["stages.press", "stages.bond", "stages.zd_compression", "stages.tensile"]

[stages.deposit]
duration = "$duration"
EOF
}

b5=$work/b5
rm -rf "$b5"
mkdir -p "$b5/embedded"
to_deposit "$root/cases/demo/case.toml" "$b5/embedded/case.toml"
cp -r "$root/cases/dry_forming" "$b5/dry_forming"
to_deposit "$root/cases/dry_forming/dem.toml" "$b5/dry_forming/dem.toml"
echo "== B5 forming, $duration of deposit: embedded flow (cases/demo), load $(cut -d' ' -f1 /proc/loadavg)"
"$fibrenet" run "$b5/embedded/case.toml" --output "$b5/embedded/out" 2>&1 | finished | tee "$b5/embedded.log"
echo "== B5 forming, $duration of deposit: coupled, fibreFoam (cases/dry_forming), load $(cut -d' ' -f1 /proc/loadavg)"
"$fibrenet" run "$b5/dry_forming" > /dev/null
finished < "$b5/dry_forming/log.fibreFoam" | tee "$b5/coupled.log"
grep "DEM step" "$b5/dry_forming/log.fibreFoam" || true
# Bead-steps per second by the wall clock of the deposit stage, from its last progress line.
rate() {
  awk '/generate:/ { for (k = 1; k <= NF; ++k) if ($k ~ /^beads/) n = $(k - 1) }
       /deposit step.*done in/ { for (k = 1; k <= NF; ++k) if ($k == "steps/s") r = $(k - 1) }
       END { printf "%.4g", n * r }' "$1"
}
coupled=$(rate "$b5/coupled.log")
echo "B5 deposit, bead-steps per second (wall clock, with output): embedded $(rate "$b5/embedded.log"), coupled $coupled"
echo "== B5 split of the embedded deposit (stage_bench)"
"$stage_bench" "$b5/embedded/case.toml" "$b5/embedded/out" deposit

if command -v perf > /dev/null; then
  echo "== B5 coupled under perf: shares of the deposit stage (fibreFoam's samples, inclusive)"
  rm -rf "$b5/dry_forming/dem" "$b5/dry_forming"/[1-9]* "$b5/dry_forming"/0.*
  perf record -q -F 199 --call-graph dwarf,16384 -o "$b5/perf.data" -- "$fibrenet" run "$b5/dry_forming" > /dev/null 2>&1
  perf report -i "$b5/perf.data" --comm fibreFoam --children --sort sym --stdio -g none 2>/dev/null |
    awk -v rate="$coupled" '/Deposit::run_coupled$/ { all = $1 } /Driver::advance$/ { dem = $1 } /GridCoupling::apply$/ { drag = $1 }
         /FoamFluid::advance$/ { fluid = $1 } /GridCoupling::exchange$/ { ex = $1 }
         /GridCoupling::set_fluid_velocity$/ { sv = $1 } /FoamFluid::velocity$/ { fv = $1 }
         END { a = all + 0
               printf "deposit stage %s of the samples: DEM stepping %.1f %% (of which drag on the beads %.1f %%), fluid solver (PISO) %.1f %%, exchange %.1f %% (void fraction and sources %.1f, fluid velocity to the DEM %.1f)\n",
                      all, 100 * dem / a, 100 * drag / a, 100 * fluid / a, 100 * (ex + sv + fv) / a, 100 * ex / a, 100 * (sv + fv) / a
               printf "coupled DEM bead-steps per second without the fluid and the exchange: %.4g\n", rate * a / dem }'
fi
