#!/usr/bin/python3
"""Bond sub-steps side by side (docs/benchmarks.md): each stage of a case's chain by stage_bench
with one step for all forces and with the bonds on N sub-steps, alternated twice, from the
same checkpoints; prints per stage the step, the steps, the CPU time and the simulated time per
CPU second of both, and their ratio.

Usage: bond_substeps.py BUILD_DIR [CASE=cases/demo/case.toml] [N=4]
The chain is run once into BUILD_DIR/bond_substeps/<case name> (kept for reruns).
"""
import re
import subprocess
import sys
from pathlib import Path

STAGES = ("deposit", "press", "zd_compression", "tensile")


def bench(stage_bench, case, out, stage):
    text = subprocess.run([str(stage_bench), str(case), str(out), stage], check=True,
                          capture_output=True, text=True).stdout
    dt = float(re.search(r"dt ([0-9.e+-]+) s", text).group(1))
    steps, cpu = re.search(r"(\d+) steps in [0-9.]+ s wall, ([0-9.]+) s CPU stepping", text).groups()
    return dt, int(steps), float(cpu)


def main():
    build = Path(sys.argv[1]).resolve()
    root = Path(__file__).resolve().parents[2]
    case = Path(sys.argv[2]).resolve() if len(sys.argv) > 2 else root / "cases/demo/case.toml"
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 4
    out = build / "bond_substeps" / case.parent.name
    if not (out / "tensile.checkpoint.h5").exists():
        chain = subprocess.run([str(build / "dem/fibrenet"), "run", str(case), "--output", str(out)],
                               capture_output=True, text=True)
        if chain.returncode:
            sys.exit(f"bond_substeps.py: the chain of {case} failed:\n{chain.stderr[-2000:]}")
    split = out / f"substeps_{n}.toml"
    split.write_text(f'base = "{case}"\n[integration]\nbond_substeps = {n}\n')
    stage_bench = build / "tests/benchmarks/stage_bench"
    print(f"{case.relative_to(root) if case.is_relative_to(root) else case}, bonds on {n} sub-steps"
          " against one step, each stage twice alternately from the same checkpoint (stage_bench)")
    print("stage            sub-steps  dt [s]     steps     CPU [s]  simulated µs / CPU s  ratio")
    for stage in STAGES:
        rows = {1: [], n: []}
        for _ in range(2):
            rows[1].append(bench(stage_bench, case, out, stage))
            rows[n].append(bench(stage_bench, split, out, stage))
        rate = {}
        for k, runs in rows.items():
            dt, steps, _ = runs[0]
            cpu = min(r[2] for r in runs)
            rate[k] = dt * steps * 1e6 / cpu
        for k, runs in rows.items():
            dt, steps, _ = runs[0]
            cpu = min(r[2] for r in runs)
            ratio = f"{rate[k] / rate[1]:.2f}" if k != 1 else ""
            print(f"{stage:16s} {k:9d}  {dt:.3e}  {steps:8d}  {cpu:8.2f}  {rate[k]:20.2f}  {ratio}")


if __name__ == "__main__":
    main()
