#!/usr/bin/python3
"""Plots and tables of the work–precision sweeps (docs/accuracy.md).

Usage: work_precision_plot.py RESULTS.csv [FIGURE_DIR]
RESULTS.csv is the output of build/tests/benchmarks/work_precision. Writes
FIGURE_DIR/accuracy_{static,frequency,hertz}.png (default docs/figures) and prints, per problem,
the Pareto front (no other setting both cheaper and more accurate) and the cheapest setting
within 1 % and 0.1 %, as Markdown.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIELDS = ["problem", "scheme", "safety", "damping", "level", "mass_scale", "bonds", "dt", "cpu_s",
          "error", "cpu_to_1pct", "cpu_to_0.1pct"]


def read(path):
    runs, traces = [], {}
    with open(path) as f:
        for row in csv.reader(f):
            if row[0] == "run" and row[1] != "problem":
                r = dict(zip(FIELDS, row[1:]))
                for k in FIELDS[2:]:
                    if k not in ("damping",):
                        r[k] = float(r[k])
                runs.append(r)
            elif row[0] == "trace" and row[1] != "id":
                traces.setdefault(int(row[1]), []).append((float(row[2]), float(row[3])))
    return runs, traces


def label(r):
    d = r["damping"]
    damp = "undamped" if d == "none" else (
        f"viscous α={r['level']:g}ω₁" if d == "viscous" else f"local α={r['level']:g}")
    ms = f", mass×{r['mass_scale']:g}" if r["mass_scale"] != 1 else ""
    nb = f", {int(r['bonds'])} bonds" if r["bonds"] else ""
    return f"{r['scheme']}, dt={r['safety']:g}·dt_c, {damp}{ms}{nb}"


def front(points):
    """The (cost, error, run) points no other point beats in both."""
    best, out = math.inf, []
    for cost, err, r in sorted(points, key=lambda p: (p[0], p[1])):
        if err < best:
            out.append((cost, err, r))
            best = err
    return out


def table(title, pts, unit="CPU s"):
    print(f"\n#### {title}: the front\n")
    print(f"| {unit} | error | setting |")
    print("| --- | --- | --- |")
    for cost, err, r in front(pts):
        print(f"| {cost:.3g} | {err:.2e} | {label(r)} |")
    for tol in (1e-2, 1e-3):
        ok = [p for p in pts if p[1] <= tol]
        if ok:
            cost, err, r = min(ok, key=lambda p: p[0])
            print(f"\nCheapest within {tol:.1%}: {label(r)} ({cost:.3g} {unit}, error {err:.2e}).")
        else:
            print(f"\nNo setting reaches {tol:.1%}.")


def main():
    runs, traces = read(sys.argv[1])
    out = sys.argv[2] if len(sys.argv) > 2 else "docs/figures"
    os.makedirs(out, exist_ok=True)

    # Static: error against CPU time during each relaxation; the front of time-to-tolerance.
    static = [r for r in runs if r["problem"] == "static"]
    fig, ax = plt.subplots(figsize=(8, 5.5))
    colours = {"viscous": "tab:blue", "local": "tab:orange"}
    for k, r in enumerate(static):
        t = traces.get(k, [])
        style = "-" if r["scheme"] == "euler" else "--"
        ax.loglog([p[0] for p in t], [max(p[1], 1e-6) for p in t], style, lw=0.6, alpha=0.6,
                  color=colours[r["damping"]] if r["bonds"] == 20 else "tab:green")
    for tol in (1e-2, 1e-3):
        ax.axhline(tol, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("CPU time [s]")
    ax.set_ylabel("|δ/δ_Timoshenko − 1|")
    ax.set_title("Cantilever tip load: relaxation error against CPU time\n"
                 "blue viscous, orange local (20 bonds), green 40 bonds; solid Euler, dashed Verlet")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "accuracy_static.png"), dpi=120)
    for tol, key in ((1e-2, "cpu_to_1pct"), (1e-3, "cpu_to_0.1pct")):
        pts = [(r[key], r["error"], r) for r in static if math.isfinite(r[key])]
        print(f"\n#### Static deflection within {tol:.1%}: the fastest settings\n")
        print("| CPU s to stay within | final error | setting |")
        print("| --- | --- | --- |")
        for cost, err, r in sorted(pts, key=lambda p: p[0])[:8]:
            print(f"| {cost:.3g} | {err:.2e} | {label(r)} |")
        slow = [r for r in static if not math.isfinite(r[key])]
        if slow:
            print(f"\nNot within {tol:.1%} by the end: " + "; ".join(label(r) for r in slow))

    for problem, name, xlabel in (("freq", "frequency", "CPU time for 6 periods [s]"),
                                  ("hertz", "hertz", "CPU time per impact [s]")):
        rs = [r for r in runs if r["problem"] == problem]
        fig, ax = plt.subplots(figsize=(8, 5.5))
        groups = {}
        for r in rs:
            key = (r["scheme"], r["damping"], r["level"], r["mass_scale"], r["bonds"])
            groups.setdefault(key, []).append(r)
        for key, g in sorted(groups.items()):
            g.sort(key=lambda r: r["cpu_s"])
            ax.loglog([r["cpu_s"] for r in g], [max(r["error"], 1e-9) for r in g], "o-", ms=3,
                      label=label(g[0]).split(", dt=")[0] + ", " + label(g[0]).split(", ", 2)[-1]
                      if problem == "freq" else g[0]["scheme"])
        for tol in (1e-2, 1e-3):
            ax.axhline(tol, color="grey", lw=0.8, ls=":")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("|T/T₁ − 1|" if problem == "freq" else "|δ_max/δ_Hertz − 1|")
        ax.set_title("First bending period, over dt (points)" if problem == "freq"
                     else "Hertz impact peak overlap, over dt (points)")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"accuracy_{name}.png"), dpi=120)
        table("First bending period" if problem == "freq" else "Hertz impact",
              [(r["cpu_s"], r["error"], r) for r in rs])


if __name__ == "__main__":
    main()
