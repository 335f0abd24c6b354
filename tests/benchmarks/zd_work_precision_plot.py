#!/usr/bin/python3
"""Plots and tables of the ZD compression work–precision sweep (docs/accuracy.md).

Usage: zd_work_precision_plot.py ZD.csv [FIGURE_DIR]
ZD.csv is the output of tests/benchmarks/zd_work_precision; its last run is the reference. The
error of a run is max_k |σ_k − σ_ref,k| / σ_ref(0.3) over the recorded strains. Writes
FIGURE_DIR/accuracy_zd_front.png (error against CPU time) and accuracy_zd_curves.png (the
stress–strain curves), and prints the runs, the front and the cheapest run within 1 % and 0.1 %
as Markdown.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from work_precision_plot import front  # noqa: E402


def read(path):
    runs, strains = [], []
    with open(path) as f:
        for row in csv.reader(f):
            if row[0] == "kind":
                strains = [float(c[1:]) for c in row[7:]]
            elif row[0] == "run":
                runs.append({"scheme": row[1], "level": float(row[2]), "rate": float(row[3]),
                             "mass_scale": float(row[4]), "cpu": float(row[5]),
                             "evaluations": int(row[6]), "stress": [float(c) for c in row[7:]]})
    return runs, strains


def label(r):
    if r["scheme"] == "fire":
        return f"FIRE, Δε = {r['rate']:g}, tol {r['level']:g}"
    scheme, _, substeps = r["scheme"].partition("/")
    damp = f"viscous α = {r['level']:g}/s" if scheme == "viscous" else f"local α_l = {r['level']:g}"
    split = f", bonds on {substeps} sub-steps" if substeps else ""
    return f"{damp}, ε̇ = {r['rate']:g}/s, mass × {r['mass_scale']:g}{split}"


def main():
    runs, strains = read(sys.argv[1])
    out = sys.argv[2] if len(sys.argv) > 2 else "docs/figures"
    os.makedirs(out, exist_ok=True)
    ref = runs[-1]
    scale = ref["stress"][-1]
    for r in runs:
        r["error"] = max(abs(a - b) for a, b in zip(r["stress"], ref["stress"])) / scale
    others = runs[:-1]

    print("| scheme | CPU s | force evaluations | error |")
    print("| --- | --- | --- | --- |")
    for r in others:
        print(f"| {label(r)} | {r['cpu']:.3g} | {r['evaluations']} | {r['error']:.2e} |")
    print(f"\nReference: {label(ref)} ({ref['cpu']:.3g} CPU s, {ref['evaluations']} evaluations).")
    print("\nFront:")
    for cost, err, r in front([(r["cpu"], r["error"], r) for r in others]):
        print(f"- {cost:.3g} s, {err:.2e}: {label(r)}")
    for tol in (1e-2, 1e-3):
        ok = [r for r in others if r["error"] <= tol]
        if ok:
            best = min(ok, key=lambda r: r["cpu"])
            print(f"\nCheapest within {tol:.1%}: {label(best)} ({best['cpu']:.3g} s, "
                  f"error {best['error']:.2e}).")
        else:
            print(f"\nNo run within {tol:.1%}.")

    styles = {"viscous": ("o", "C0"), "local": ("s", "C1"), "fire": ("^", "C2"),
              "viscous/2": ("v", "C3"), "viscous/4": ("D", "C4")}
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for scheme, (marker, colour) in styles.items():
        pts = sorted((r["cpu"], r["error"], r) for r in others if r["scheme"] == scheme)
        if scheme == "viscous":
            for level in sorted({r["level"] for _, _, r in pts}):
                sel = [(c, e, r["rate"]) for c, e, r in pts if r["level"] == level]
                ax.loglog([p[0] for p in sel], [p[1] for p in sel], marker=marker, color=colour,
                          ls="-" if level == min(r["level"] for _, _, r in pts) else "--",
                          label=f"viscous α = {level:g}/s, ε̇ = {max(p[2] for p in sel):g}…"
                                f"{min(p[2] for p in sel):g}/s, mass × 100")
        elif scheme.startswith("viscous/"):
            if pts:
                ax.loglog([c for c, _, _ in pts], [e for _, e, _ in pts], marker=marker,
                          color=colour, ls=":",
                          label=f"viscous α = 2000/s, bonds on {scheme[8:]} sub-steps, mass × 100")
        elif scheme == "local":
            ax.loglog([c for c, _, _ in pts], [e for _, e, _ in pts], marker=marker,
                      color=colour, label="local α_l = 0.5, rates 3000…100/s, mass × 100")
        else:
            for tol, ls in zip(sorted({r["level"] for _, _, r in pts}, reverse=True),
                               ["-", "--", ":", "-."]):
                sel = sorted((c, e) for c, e, r in pts if r["level"] == tol)
                ax.loglog(*zip(*sel), marker=marker, color=colour, ls=ls,
                          label=f"FIRE, tol {tol:g}, Δε = 0.02…0.005")
    for tol in (1e-2, 1e-3):
        ax.axhline(tol, color="grey", lw=0.6)
    ax.set_xlabel("CPU time [s]")
    ax.set_ylabel("max |σ − σ_ref| / σ_ref(0.3)")
    ax.set_title("ZD compression to 30 % strain, demo sheet (635 beads)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "accuracy_zd_front.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(7, 5))
    for r in runs:
        if r is ref or r["scheme"] != "fire" and r["rate"] in (3000, 100) and r["level"] in (2000, 0.5):
            ax.plot(strains, [s / 1e3 for s in r["stress"]],
                    lw=2.5 if r is ref else 1, label=label(r) + (" (reference)" if r is ref else ""))
    ax.set_xlabel("strain")
    ax.set_ylabel("stress [kPa]")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "accuracy_zd_curves.png"), dpi=120)


if __name__ == "__main__":
    main()
