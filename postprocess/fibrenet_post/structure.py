"""Pictures of a network state (thesis Figure 4): top view and x–z cross-section.

Fibres are drawn as the polylines through their bead centres, in global-id order. A periodic
box stores each bead inside it, so a fibre that crosses a side jumps by a box length between
consecutive beads; the polyline is split there (and where a broken fibre bond has opened).
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.ticker import FuncFormatter

from .plotting import save
from .stagefile import Box, Snapshot


def _lengths(snap: Snapshot, box: Box | None) -> np.ndarray:
    """Box lengths, or the extent of the beads where the box is not known (0 → infinite)."""
    L = box.lengths if box is not None else np.ptp(snap.position, axis=0)
    return np.where(L > 0, L, np.inf)


def polylines(snap: Snapshot, box: Box | None) -> list[tuple[int, np.ndarray]]:
    """(fibre id, k×3 bead centres) per unbroken, unwrapped run of a fibre: a fibre is split
    where consecutive beads are more than half a box length apart in any direction (a periodic
    wrap) or farther apart than 4 (a_i + a_j) (a broken fibre bond). Non-fibre beads are left out."""
    on = np.flatnonzero(snap.fibre >= 0)
    gid = snap.global_id[on] if snap.global_id is not None else on
    order = on[np.lexsort((gid, snap.fibre[on]))]
    x, f, r = snap.position[order], snap.fibre[order], snap.radius[order]
    step = np.diff(x, axis=0)
    cut = ((f[1:] != f[:-1]) | np.any(np.abs(step) > _lengths(snap, box) / 2, axis=1)
           | (np.linalg.norm(step, axis=1) > 4 * (r[1:] + r[:-1])))
    return [(int(f[p[0]]), x[p]) for p in np.split(np.arange(len(x)), np.flatnonzero(cut) + 1)
            if len(p)]


def _millimetres(ax: plt.Axes, labels: tuple[str, str]) -> None:
    """Tick labels in mm for axes whose data are in metres."""
    ticks = FuncFormatter(lambda v, _: f"{v * 1e3:g}")
    ax.xaxis.set_major_formatter(ticks)
    ax.yaxis.set_major_formatter(ticks)
    ax.set(xlabel=f"{labels[0]} [mm]", ylabel=f"{labels[1]} [mm]")


def _limits(snap: Snapshot, box: Box | None) -> tuple[np.ndarray, np.ndarray]:
    if box is not None:
        return box.lo, box.hi
    return snap.position.min(axis=0), snap.position.max(axis=0)


def top_view(snap: Snapshot, box: Box | None, path: Path, colour: str = "height") -> Path:
    """x–y view, segments drawn bottom to top, coloured by height z ("height") or by fibre id
    ("fibre"), line width the fibre width."""
    segments, z, fibre = [], [], []
    for fid, p in polylines(snap, box):
        segments.extend(np.stack([p[:-1, :2], p[1:, :2]], axis=1))
        z.extend((p[:-1, 2] + p[1:, 2]) / 2)
        fibre.extend([fid] * (len(p) - 1))
    radius = dict(zip(snap.fibre.tolist(), snap.radius.tolist()))
    width = np.array([2 * radius[f] for f in fibre])
    lo, hi = _limits(snap, box)
    order = np.argsort(z)
    fig, ax = plt.subplots(figsize=(7, float(np.clip(7 * (hi[1] - lo[1]) / (hi[0] - lo[0]) + 0.6, 2, 12))))
    points_per_metre = 0.75 * 7 * 72 / (hi[0] - lo[0])
    lines = LineCollection([segments[k] for k in order],
                           linewidths=np.maximum(width[order] * points_per_metre, 0.3), capstyle="round")
    if colour == "height":
        lines.set_array(np.asarray(z)[order] * 1e6)
        lines.set_cmap("viridis")
        fig.colorbar(lines, ax=ax, label="z [µm]", shrink=0.8)
    else:
        lines.set_color(plt.get_cmap("tab20")(np.asarray(fibre)[order] % 20))
    ax.add_collection(lines)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), aspect="equal",
           title=f"Top view, coloured by {colour} (t = {snap.time:.4g} s)")
    _millimetres(ax, ("x", "y"))
    return save(fig, path)


def cross_section(snap: Snapshot, box: Box | None, path: Path, y: float | None = None,
                  width: float | None = None) -> Path:
    """x–z slice of the beads with |y − y_c| ≤ width/2 (default: the middle, a tenth of the box
    or four fibre widths if wider), circles of the bead radius coloured by fibre; the z axis is
    stretched when the network is flatter than a quarter of its width (stated in the title)."""
    lo, hi = _limits(snap, box)
    y = (lo[1] + hi[1]) / 2 if y is None else y
    width = max((hi[1] - lo[1]) / 10, 8 * float(np.mean(snap.radius))) if width is None else width
    k = np.flatnonzero(np.abs(snap.position[:, 1] - y) <= width / 2)
    x, z, r = snap.position[k, 0], snap.position[k, 2], snap.radius[k]
    z_lo, z_hi = (z - r).min() if k.size else 0.0, (z + r).max() if k.size else 1.0
    stretch = max(1.0, round(0.25 * (hi[0] - lo[0]) / max(z_hi - z_lo, 1e-30)))
    fig, ax = plt.subplots(figsize=(10, 3.2))
    ax.add_collection(EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy",
                                        offsets=np.column_stack([x, z]), offset_transform=ax.transData,
                                        facecolors=plt.get_cmap("tab20")(snap.fibre[k] % 20),
                                        edgecolors="none"))
    ax.set(xlim=(lo[0], hi[0]), ylim=(z_lo, z_hi), aspect=stretch,
           title=f"Cross-section at y = {y * 1e3:.3g} mm (slab {width * 1e3:.2g} mm)"
                 + (f", z stretched ×{stretch:g}" if stretch > 1 else ""))
    _millimetres(ax, ("x", "z"))
    return save(fig, path)

