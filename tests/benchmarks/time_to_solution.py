#!/usr/bin/env python3
"""Time to solution of a whole stage chain (docs/benchmarks.md, "Time to solution").

Runs `fibrenet run CASE --output DIR [--np N]` once and prints, for each stage, its wall time
(from the moment the previous stage ended to the stage's end line, so its set-up and writing
included), its steps, beads and bead-steps per second, and as the last line `total: <seconds> s`,
the wall time of the whole chain. The beads of a stage are those of its last snapshot.
  usage: time_to_solution.py FIBRENET CASE [--output DIR] [--np N]
         (DIR default: a temporary directory; N: MPI ranks, default 1)
"""
import argparse
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py

# The end-of-stage line of `fibrenet run` (dem/src/case/run.cpp, Driver::report).
END = re.compile(r"^fibrenet: (\S+) step (\d+) \(100%\).*done in ")


def beads_of(results):
    """Beads in the last snapshot linked from a stage's results file."""
    with h5py.File(results, "r") as f:
        last = sorted(f["snapshots"].keys())[-1]
        return f["snapshots"][last]["fibre"].shape[0]


def main(fibrenet, case, out, ranks):
    start = last = time.monotonic()
    rows = []
    command = [fibrenet, "run", case, "--output", out, "--np", str(ranks)]
    with subprocess.Popen(command, stderr=subprocess.PIPE,
                          stdout=subprocess.DEVNULL, text=True, bufsize=1) as run:
        for line in run.stderr:
            sys.stderr.write(line)
            m = END.match(line)
            if m:
                now = time.monotonic()
                rows.append((m.group(1), int(m.group(2)), now - last))
                last = now
    total = time.monotonic() - start
    if run.returncode != 0:
        sys.exit(f"time_to_solution: {fibrenet} run {case} failed (exit {run.returncode})")
    if not rows:
        sys.exit(f"time_to_solution: no stage of {case} printed its end line")
    print(f"{'stage':<16} {'wall [s]':>9} {'steps':>10} {'beads':>7} {'bead-steps/s':>13}")
    for name, steps, wall in rows:
        beads = beads_of(Path(out) / f"{name}.h5")
        print(f"{name:<16} {wall:9.1f} {steps:10d} {beads:7d} {beads * steps / wall:13.3g}")
    print(f"total: {total:.1f} s")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description="Time to solution of a stage chain.")
    parser.add_argument("fibrenet")
    parser.add_argument("case")
    parser.add_argument("--output", help="output directory (default: a temporary one)")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks (fibrenet run --np)")
    a = parser.parse_args()
    if a.output:
        main(a.fibrenet, a.case, a.output, a.np)
    else:
        with tempfile.TemporaryDirectory(prefix="fibrenet-tts-") as d:
            main(a.fibrenet, a.case, d, a.np)
