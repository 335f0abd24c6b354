"""Strain energy by deformation mode over a test (thesis Figures 6, 8 and 10).

Modes: normal (stretching/compression), shear, bending and twist of the bonds, and fibre–fibre
contact; a share is ε_i / Σ_j ε_j, kinetic energy excluded (Figure 6 normalisation).
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from .plotting import save

MODES = ("normal", "shear", "bending", "twist", "contact")


def strain_energy(curve: dict[str, np.ndarray]) -> np.ndarray:
    """Σ_i ε_i over the modes the curve records."""
    return sum((curve[f"energy_{m}"] for m in MODES if f"energy_{m}" in curve),
               np.zeros(len(next(iter(curve.values())))))


def energy_shares(curve: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """ε_i / Σ ε_j per recorded mode; NaN where there is no strain energy yet."""
    total = strain_energy(curve)
    with np.errstate(invalid="ignore", divide="ignore"):
        return {m: np.where(total > 0, curve[f"energy_{m}"] / total, np.nan)
                for m in MODES if f"energy_{m}" in curve}


def crossover(x: np.ndarray, rising: np.ndarray, falling: np.ndarray) -> float | None:
    """First x at which `rising` overtakes `falling` (linear interpolation), e.g. the relative
    density where contact energy overtakes bending + shear (0.27 in the thesis, Figure 8)."""
    d = np.asarray(rising) - np.asarray(falling)
    for k in range(1, len(d)):
        if d[k - 1] < 0 <= d[k]:
            return float(x[k - 1] + (x[k] - x[k - 1]) * -d[k - 1] / (d[k] - d[k - 1]))
    return None


def quasi_static_ratio(curve: dict[str, np.ndarray], floor: float = 1e-2, end: int | None = None) -> float:
    """Largest kinetic / strain energy where the strain energy is above `floor` of its maximum
    (earlier both are tiny and the ratio means nothing), over the points up to index `end`
    (inclusive; all when None: a tensile test stops at the peak stress, after which breaking
    bonds release energy); small (≲ 1e-2) means quasi-static."""
    U = strain_energy(curve)[:None if end is None else end + 1]
    if "kinetic" not in curve or not U.max() > 0:
        return float("nan")
    keep = U > floor * U.max()
    return float(np.max(curve["kinetic"][:len(U)][keep] / U[keep]))


def kinetic_ratio_at(curve: dict[str, np.ndarray], index: int) -> float:
    """Kinetic / strain energy at one point of the curve (e.g. the peak stress of a tensile test;
    the largest ratio of quasi_static_ratio may lie early, where a residual strain energy of the
    formed sheet still rings)."""
    U = strain_energy(curve)[index]
    return float(curve["kinetic"][index] / U) if "kinetic" in curve and U > 0 else float("nan")


def plot_partition(x: np.ndarray, shares: dict[str, np.ndarray], xlabel: str, path: Path,
                   title: str) -> Path:
    """Figure 6: the normalised strain energy of each mode against strain (or density)."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for m, s in shares.items():
        ax.plot(x, s, label=m)
    ax.set(xlabel=xlabel, ylabel="ε_i / Σ ε_j", ylim=(0, 1), title=title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return save(fig, path)


def plot_transition(relative_density: np.ndarray, shares: dict[str, np.ndarray],
                    contacts_per_fibre: np.ndarray | None, path: Path) -> Path:
    """Figure 8: bending + shear against contact share over relative density, with the
    contacts per fibre in an inset."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    zero = np.zeros_like(relative_density)
    ax.plot(relative_density, shares.get("bending", zero) + shares.get("shear", zero),
            label="bending + shear")
    ax.plot(relative_density, shares.get("contact", zero), label="contact")
    x = crossover(relative_density, shares.get("contact", zero),
                  shares.get("bending", zero) + shares.get("shear", zero))
    if x is not None:
        ax.axvline(x, color="grey", ls=":", label=f"crossover {x:.3f}")
    ax.set(xlabel="relative density ρ/ρ_f", ylabel="share of strain energy", ylim=(0, 1),
           title="Bending/shear → contact")
    ax.legend(fontsize=8, loc="center left")
    ax.grid(alpha=0.3)
    if contacts_per_fibre is not None:
        inset = ax.inset_axes([0.62, 0.55, 0.34, 0.36])
        inset.plot(relative_density, contacts_per_fibre, color="k", lw=1)
        inset.set_xlabel("ρ/ρ_f", fontsize=7)
        inset.set_ylabel("contacts / fibre", fontsize=7)
        inset.tick_params(labelsize=6)
    return save(fig, path)


def plot_shares_by_density(density: np.ndarray, tau: np.ndarray, shares: dict[str, np.ndarray],
                           path: Path) -> Path:
    """Figure 10: the strain energy split of each network at its peak stress, in order of density
    (and bond strength factor τ_b where several were run)."""
    order = np.lexsort((tau, density))
    several = len(np.unique(tau)) > 1
    labels = [f"{density[k]:.0f}" + (f"\nτ_b {tau[k]:.3g}" if several else "") for k in order]
    fig, ax = plt.subplots(figsize=(max(6.4, 0.5 * len(order)), 4.2))
    bottom = np.zeros(len(order))
    for m, s in shares.items():
        v = np.nan_to_num(np.asarray(s)[order])
        ax.bar(range(len(order)), v, bottom=bottom, label=m)
        bottom += v
    ax.set_xticks(range(len(order)), labels, fontsize=7)
    ax.set(xlabel="density [kg/m³]", ylabel="share of strain energy at peak stress", ylim=(0, 1),
           title="Energy split at failure")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    return save(fig, path)


def plot_timeseries(series: dict[str, np.ndarray], path: Path, title: str) -> Path:
    """The energies a stage records over time (/timeseries), log scale: kinetic decay ends a
    deposition, strain energy builds under a platen."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    t = series["time"]
    for name, v in series.items():
        if name in ("time", "step", "bonds", "broken") or not np.any(v > 0):
            continue
        ax.semilogy(t[v > 0], v[v > 0], label=name, lw=1)
    ax.set(xlabel="time [s]", ylabel="energy [J]", title=title)
    ax.grid(True, which="both", alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, ncol=2)
    return save(fig, path)
