"""A stand-in for `fibrenet run CASE --output DIR [--from STAGE]` in the sweep tests. The case is
read as fibrenet reads it: `FIBRENET resolve CASE` of the real program (FIBRENET, default
build/dem/fibrenet) resolves it (bases merged, stages named), and is what `resolve` prints here.
`run` writes DIR/<stage>.h5 and DIR/<stage>.checkpoint.h5 for every stage (from STAGE on, which
needs the checkpoint of the stage before it, as fibrenet does), with a synthetic /curve whose
laws are known:
- tensile: ρ = generate.basis_weight / press.target_thickness, E = 1e3 (ρ − ρ_th)^N_E,
  σ_c = 50 (ρ − ρ_th)^M τ_b^L (τ_b = the bond stage's strength_scale), ε_c = 1.5 σ_c / E,
  times a deterministic ±1 % scatter;
- zd_compression: n rising from 2.67 to 4.1 as log E_t goes 1.1 → 100 GPa ([materials.pulp]),
  with a 1 % log-normal noise drawn from the generate stage's seed.
A test stage with `restore = false` stops as fibrenet does on an instability: its curve (the
first half) is written marked stopped_by_error = 1, then the run exits with 1.
"""
import math
import os
import subprocess
import sys
import tomllib
import zlib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import synthetic  # noqa: E402

RHO_TH, N_E, M, L = 63.3, 2.0, 1.88, 1.08
FIBRENET = os.environ.get("FIBRENET", str(Path(__file__).resolve().parents[2] / "build" / "dem" / "fibrenet"))


def zd_exponent(transverse_modulus: float) -> float:
    """2.67 at E_t = 1.1 GPa to 4.1 at 100 GPa, linear in log E_t (the thesis' Figure 7 ends)."""
    return 2.67 + 1.43 * math.log10(transverse_modulus / 1.1e9) / math.log10(100 / 1.1)


def main(argv: list[str]) -> int:
    if argv[:1] == ["resolve"]:
        return subprocess.run([FIBRENET, *argv]).returncode
    if len(argv) not in (4, 6) or argv[0] != "run" or argv[2] != "--output" or argv[4:5] not in ([], ["--from"]):
        print("usage: fake_fibrenet.py resolve CASE | run CASE --output DIR [--from STAGE]", file=sys.stderr)
        return 2
    done = subprocess.run([FIBRENET, "resolve", argv[1]], capture_output=True, text=True)
    if done.returncode != 0:
        print(done.stderr, end="", file=sys.stderr)
        return done.returncode
    text = done.stdout
    case = tomllib.loads(text)
    out = Path(argv[3])
    out.mkdir(parents=True, exist_ok=True)
    stages = {s["name"]: s for s in case["stages"]}
    names = list(stages)
    first = names.index(argv[5]) if len(argv) == 6 else 0
    if first > 0 and not (out / f"{names[first - 1]}.checkpoint.h5").exists():
        print(f"--from {argv[5]}: no checkpoint of {names[first - 1]}", file=sys.stderr)
        return 1
    scatter = 1 + 0.01 * ((zlib.crc32(text.encode()) % 201) / 100 - 1)
    for name in names[first:]:
        stage = stages[name]
        if stage["type"] == "tensile":
            rho = stages["generate"]["basis_weight"] / stages["press"]["target_thickness"]
            tau = stages["bond"]["strength_scale"]
            E = 1e3 * (rho - RHO_TH) ** N_E * scatter
            strength = 50 * (rho - RHO_TH) ** M * tau ** L / scatter
            curve = synthetic.tensile_curve(E, strength, 1.5 * strength / E, density=rho, tau=tau)
        elif stage["type"] == "zd_compression":
            E_t = case["materials"]["pulp"]["transverse_modulus"]
            curve = synthetic.zd_curve(n=zd_exponent(E_t), noise=0.01, seed=stages["generate"]["seed"],
                                       transverse_modulus=E_t)
        else:
            curve = None
        if not stage.get("restore", True) and curve is not None:
            columns, attrs = curve
            half = len(next(iter(columns.values()))) // 2
            synthetic.write_stage(out / f"{name}.h5", text, curve=(
                {k: v[:half] for k, v in columns.items()}, {**attrs, "stopped_by_error": 1.0}))
            print(f"fibrenet: error: unstable in stage {name}", file=sys.stderr)
            return 1
        synthetic.write_stage(out / f"{name}.h5", text, curve=curve)
        synthetic.write_stage(out / f"{name}.checkpoint.h5", text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
