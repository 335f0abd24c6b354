"""A mechanical test stage's two methods side by side (docs/accuracy.md; not a ctest): the demo
sheet (the checkpoints of the demo chain in DEMO) tested by `fibrenet run --from STAGE`, dynamic
at several strain rates and quasistatic at several increments and tolerances. Per run: the
process CPU time, and the error against the last run (the slowest dynamic) and the one before it
(the finest quasistatic). zd_compression: error = max_k |σ_k − σ_ref,k| / σ_ref(end) over the
strains 0.02, 0.04, … MAX_STRAIN; tensile: the relative errors of the modulus and of the strength.
Run from the repository root:

  /usr/bin/python3 tests/benchmarks/stage_methods.py STAGE FIBRENET DEMO OUT.csv [CASE_LINES
      [MAX_STRAIN [RUNS]]]

CASE_LINES: lines added to the case before the stage's keys, "\\n"-separated (as the bond stage's
strengths, for unbreakable bonds: the earlier stages of DEMO's checkpoint must match); RUNS: a
Python list of (method, {key: value}) replacing the stage's default list below.
"""
import csv, os, resource, subprocess, sys, time
import h5py
import numpy as np

stage, fibrenet, demo, out = sys.argv[1:5]
extra = sys.argv[5].split("\\n") if len(sys.argv) > 5 else []  # lines of the case before the stage keys
max_strain = float(sys.argv[6]) if len(sys.argv) > 6 and sys.argv[6] else {"zd_compression": 0.3, "tensile": 0.05}[stage]
runs_arg = sys.argv[7] if len(sys.argv) > 7 else None
base = os.path.abspath("cases/demo/case.toml")
if stage == "zd_compression":
    removed, duration = 'remove = ["stages.tensile"]', "20 ms"
    runs = [("dynamic", {"strain_rate": "1000 1/s"}), ("dynamic", {"strain_rate": "300 1/s"}),
            ("dynamic", {"strain_rate": "100 1/s"}),
            ("quasistatic", {"increment": 0.02, "tolerance": 1e-4}),
            ("quasistatic", {"increment": 0.005, "tolerance": 1e-3}),
            ("quasistatic", {"increment": 0.005, "tolerance": 1e-4}),
            ("quasistatic", {"increment": 0.005, "tolerance": 1e-5}),
            ("quasistatic", {"increment": 0.0025, "tolerance": 1e-4}),
            ("quasistatic", {"increment": 0.001, "tolerance": 1e-4}),
            ("quasistatic", {"increment": 0.001, "tolerance": 1e-5}),
            ("dynamic", {"strain_rate": "30 1/s"})]
elif stage == "tensile":
    removed, duration = "", "200 ms"
    runs = [("dynamic", {"strain_rate": "50 1/s"}), ("dynamic", {"strain_rate": "15 1/s"}),
            ("dynamic", {"strain_rate": "5 1/s"}),
            ("quasistatic", {"increment": 1e-4, "tolerance": 1e-4}),
            ("quasistatic", {"increment": 1e-4, "tolerance": 1e-5}),
            ("quasistatic", {"increment": 5e-5, "tolerance": 1e-5}),
            ("quasistatic", {"increment": 2.5e-5, "tolerance": 1e-5}),
            ("quasistatic", {"increment": 2.5e-5, "tolerance": 1e-6}),
            ("dynamic", {"strain_rate": "1.5 1/s"})]
else:
    sys.exit(f"stage_methods.py: STAGE is zd_compression or tensile, not {stage!r}")
if runs_arg: runs = eval(runs_arg)
rows = []
for method, keys in runs:
    lines = [f'base = "{base}"'] + ([removed] if removed else []) + extra + [f"[stages.{stage}]",
             f"max_strain = {max_strain}", f'method = "{method}"', f'duration = "{duration}"']
    for k, v in keys.items():
        lines.append(f'{k} = "{v}"' if isinstance(v, str) else f"{k} = {v}")
    case = os.path.join(demo, "measure.toml")
    open(case, "w").write("\n".join(lines) + "\n")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    subprocess.run([fibrenet, "run", case, "--output", demo, "--from", stage],
                   check=True, stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    with h5py.File(os.path.join(demo, f"{stage}.h5")) as f:
        strain, stress = f["/curve/strain"][()], f["/curve/stress"][()]
        figures = (f["/curve"].attrs.get("modulus", np.nan), f["/curve"].attrs.get("strength", np.nan))
    rows.append((method, keys, cpu, time.time() - t0, strain, stress, figures))
    print(method, keys, f"cpu {cpu:.2f} s", f"σ(end) {stress[-1]:.4g}", f"figures {figures}",
          f"load {os.getloadavg()[0]:.2f}", flush=True)
grid = np.arange(0.02, max_strain + 1e-9, 0.02)
def errors(r, ref):
    if stage == "tensile":
        return [abs(r[6][k] / ref[6][k] - 1) for k in range(2)]
    s, sr = (np.interp(grid, x[4], x[5]) for x in (r, ref))  # the stress at the strains of grid
    return [np.max(np.abs(s - sr)) / sr[-1]]
names = ["modulus", "strength"] if stage == "tensile" else ["stress"]
with open(out, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["method", "keys", "cpu_s", "wall_s"] + [f"{n}_error_vs_slowest_dynamic" for n in names]
               + [f"{n}_error_vs_finest_qs" for n in names])
    for r in rows:
        w.writerow([r[0], ";".join(f"{k}={v}" for k, v in r[1].items()), f"{r[2]:.3f}", f"{r[3]:.2f}"]
                   + [f"{e:.3e}" for e in errors(r, rows[-1]) + errors(r, rows[-2])])
print(open(out).read())
