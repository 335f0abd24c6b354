#!/usr/bin/env python3
"""The communication and load model of the DEM on MPI ranks (docs/parallel.md, "Model").

1. Checks the model's ghost counts and message sizes against B1 (b1_settling: 10^4 spheres
   settling, a list build every ~30 steps) cut into 2 to 8 ranks (oversubscribed: only the counts
   at the last list build are used).
2. Predicts strong and weak scaling of a 10^7-bead sheet to 64 and 1024 ranks, and the largest
   sheet at 20 g/m^2 whose forming chain one 2-core machine, and 100 of them, run in an hour.

usage: tests/benchmarks/scaling_model.py BUILD_DIR [--steps 300]
"""
import argparse
import math
import os
import re
import subprocess

# B1 (tests/benchmarks/b1_settling.cpp): 10^4 spheres of a = 1 mm, skin 0.3 a, no bonds, in a
# 50 mm square box periodic in x and y, uniform in x and y.
B1_BEADS, B1_SIDE, B1_RADIUS = 10000, 50e-3, 1e-3
# The ghost cut-off: max(2 a_max + s, longest bond + s); for fibres (bonds of 2a) both are 2.3 a.
def ghost_cutoff(a):
    return 2 * a + 0.3 * a

# A ghost's state sent every step: x, v, w (9 doubles) and q for fibres (13).
SPHERE_BYTES, FIBRE_BYTES = 8 * 9, 8 * 13


def grid(ranks, lx, ly):
    """The brick grid of parallel/brick_grid.hpp: the factorisation with the least cut."""
    best = None
    for nx in range(1, ranks + 1):
        if ranks % nx:
            continue
        ny = ranks // nx
        cut = (nx - 1) * ly + (ny - 1) * lx
        if best is None or cut < best[0]:
            best = (cut, nx, ny)
    return best[1], best[2]


def ghosts(n_beads, lx, ly, ranks, r):
    """Ghosts of one rank, the beads within r of its brick (periodic sheet, uniform density), and
    the ranks it exchanges with."""
    nx, ny = grid(ranks, lx, ly)
    bx, by = lx / nx, ly / ny
    sigma = n_beads / (lx * ly)
    ex = min(bx + 2 * r, lx) if nx > 1 else bx
    ey = min(by + 2 * r, ly) if ny > 1 else by
    # The other ranks it exchanges with: one or two along each split direction, and the corners.
    cx, cy = min(nx - 1, 2), min(ny - 1, 2)
    return sigma * (ex * ey - bx * by), cx + cy + cx * cy


def measure(build, steps, ranks):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMP_NUM_THREADS="1")
    out = subprocess.run(["mpirun", "-np", str(ranks), "--oversubscribe",
                          f"{build}/tests/benchmarks/b1_settling", "--steps", str(steps)],
                         env=env, capture_output=True, text=True, check=True).stdout
    rows = re.findall(r"rank \d+ of \d+: (\d+) owned, (\d+) ghosts, \d+ pairs, \d+ bonds, "
                      r"(\d+) neighbours, (\d+) doubles", out)
    return [tuple(int(v) for v in row) for row in rows]


def step_time(n_beads, lx, ly, ranks, t_bead, net, r, rebuild_every=50, t_build=0.4):
    """Seconds a step on `ranks` ranks: the owned beads' work, the ghosts' share of it (the pairs
    and bonds with a ghost are computed twice: half a bead's work each), the ghost messages and
    the two reductions, and the list builds' work on owned and ghost beads (t_build of a step's
    work per bead, every rebuild_every steps)."""
    n = n_beads / ranks
    if ranks == 1:
        return t_bead * n * (1 + t_build / rebuild_every)
    g, m = ghosts(n_beads, lx, ly, ranks, r)
    alpha, beta, alpha_reduce = net
    compute = t_bead * (n + 0.5 * g)
    build = t_bead * t_build * (n + g) / rebuild_every
    comm = m * alpha + g * FIBRE_BYTES / beta + 2 * alpha_reduce * math.ceil(math.log2(ranks))
    return compute + build + comm


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--steps", type=int, default=300)
    args = ap.parse_args()

    r = ghost_cutoff(B1_RADIUS)
    print(f"== ghosts and messages: B1, {B1_BEADS} spheres, {B1_SIDE * 1e3:.0f} mm square, "
          f"r_g = {r * 1e3:.1f} mm, {args.steps} steps")
    print("ranks  grid   ghosts a rank: model  measured mean (min-max)   ranks sent to: model  "
          "measured   bytes a step: model  measured mean")
    for ranks in (2, 3, 4, 6, 8):
        rows = measure(args.build, args.steps, ranks)
        g, m = ghosts(B1_BEADS, B1_SIDE, B1_SIDE, ranks, r)
        gm = [row[1] for row in rows]
        sent = [8 * row[3] for row in rows]
        nx, ny = grid(ranks, B1_SIDE, B1_SIDE)
        print(f"{ranks:5d}  {nx}x{ny}   {g:19.0f}  {sum(gm) / len(gm):13.0f} ({min(gm)}-{max(gm)})"
              f"   {m:18d}  {max(row[2] for row in rows):8d}   {g * SPHERE_BYTES:18.0f}"
              f"  {sum(sent) / len(sent):13.0f}")

    # Predictions. The sheet: the forming chain's furnish at 20 g/m^2 has 1278 beads per mm^2
    # (cases/forming_realistic: 11,502 beads on 9 mm^2); its chain takes about 3.4e6 steps (docs/
    # benchmarks.md, "Time to solution", with the press three times as long) at about 1e7
    # bead-steps/s per core (the deposit's 9.0e6, the press's 1.4e7).
    beads_per_mm2, chain_steps, t_bead = 1278, 3.4e6, 1e-7
    nets = {"shared memory (this machine: 33 us for 144 kB, reduction 0.6 us)": (1e-6, 4.4e9, 0.6e-6),
            "cluster (assumed: 2 us latency, 10 GB/s, 2 us a reduction level)": (2e-6, 10e9, 2e-6)}
    N = 1e7
    area = N / beads_per_mm2 * 1e-6
    L = math.sqrt(area)
    print(f"\n== strong scaling: {N:.0e} beads ({area * 1e6:.0f} mm^2 at 20 g/m^2, "
          f"{L * 1e3:.0f} mm square), {t_bead:.0e} s a bead-step on one core")
    net = nets["cluster (assumed: 2 us latency, 10 GB/s, 2 us a reduction level)"]
    r = ghost_cutoff(15e-6)  # fibres 30 um wide
    t1 = step_time(N, L, L, 1, t_bead, net, r)
    print("ranks   s/step   speed-up  efficiency   ghosts/owned")
    for ranks in (1, 2, 8, 64, 256, 1024):
        t = step_time(N, L, L, ranks, t_bead, net, r)
        g = ghosts(N, L, L, ranks, r)[0] if ranks > 1 else 0
        print(f"{ranks:5d}  {t:8.3g}  {t1 / t:8.1f}  {t1 / t / ranks:9.2f}   {g / (N / ranks):10.3f}")
    print(f"\n== weak scaling: 1e5 beads a rank, cluster network")
    l1 = math.sqrt(1e5 / beads_per_mm2 * 1e-6)
    t1 = step_time(1e5, l1, l1, 1, t_bead, net, r)
    print("ranks   beads    s/step   efficiency")
    for ranks in (1, 8, 64, 1024):
        n = 1e5 * ranks
        l = math.sqrt(n / beads_per_mm2 * 1e-6)
        t = step_time(n, l, l, ranks, t_bead, net, r)
        print(f"{ranks:5d}  {n:8.0e}  {t:8.3g}  {t1 / t:9.2f}")
    print(f"\n== the largest sheet whose chain ({chain_steps:.1e} steps) runs in an hour")
    for machines, netname in ((1, "shared memory (this machine: 33 us for 144 kB, reduction 0.6 us)"),
                              (100, "cluster (assumed: 2 us latency, 10 GB/s, 2 us a reduction level)")):
        ranks = 2 * machines
        lo, hi = 1.0, 1e10
        for _ in range(100):
            mid = math.sqrt(lo * hi)
            l = math.sqrt(mid / beads_per_mm2 * 1e-6)
            if chain_steps * step_time(mid, l, l, ranks, t_bead, nets[netname], r) <= 3600:
                lo = mid
            else:
                hi = mid
        print(f"{machines:4d} machine(s), {ranks} ranks ({netname}): {lo:.3g} beads, "
              f"{lo / beads_per_mm2:.3g} mm^2 ({math.sqrt(lo / beads_per_mm2):.1f} mm square)")


if __name__ == "__main__":
    main()
