#!/usr/bin/env python3
"""Time to solution of a whole stage chain (docs/benchmarks.md, "Time to solution").

Runs `fibrenet run CASE --output DIR` once and prints, for each stage, its wall time (from the
moment the previous stage ended to the stage's end line, so its set-up and writing included),
its steps, beads and bead-steps per second, and as the last line `total: <seconds> s`, the wall
time of the whole chain. The beads of a stage are those of its last snapshot.
  usage: time_to_solution.py FIBRENET CASE [DIR]      (DIR default: a temporary directory)
"""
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


def main(fibrenet, case, out):
    start = last = time.monotonic()
    rows = []
    with subprocess.Popen([fibrenet, "run", case, "--output", out], stderr=subprocess.PIPE,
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
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__.strip().splitlines()[-1].strip())
    if len(sys.argv) == 4:
        main(sys.argv[1], sys.argv[2], sys.argv[3])
    else:
        with tempfile.TemporaryDirectory(prefix="fibrenet-tts-") as d:
            main(sys.argv[1], sys.argv[2], d)
