"""ZD compression: the stress–density power law P = A (ρ − ρ_th)^n (thesis §5, Figure 7)."""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from .plotting import save
from .powerlaw import PowerLaw, fit_power_law


def loading(curve: dict[str, np.ndarray]) -> np.ndarray:
    """Indices of the loading branch: from the start to the largest strain (unloading excluded)."""
    return np.arange(int(np.argmax(curve["strain"])) + 1)


def fit_window(curve: dict[str, np.ndarray], min_fraction: float = 1e-2) -> tuple[np.ndarray, np.ndarray]:
    """Density and stress of the loading branch where the stress is at least min_fraction of its
    maximum: below that the platen force of a DEM run is dynamic noise around zero, and the fit
    spans the two decades of stress above it, the range of the thesis' Figure 7."""
    idx = loading(curve)
    rho, P = curve["density"][idx], curve["stress"][idx]
    keep = P >= min_fraction * np.nanmax(P)
    return rho[keep], P[keep]


def fit_compression(curve: dict[str, np.ndarray], min_fraction: float = 1e-2,
                    rho_th: float | None = None) -> PowerLaw:
    """The power law fitted to one curve's window (fit_window)."""
    return fit_power_law(*fit_window(curve, min_fraction), rho_th)


def fit_compression_at(curve: dict[str, np.ndarray], rho_th: float,
                       min_fraction: float = 1e-2) -> PowerLaw:
    """The power law of one curve's window at a given threshold (an ensemble's), over the window's
    densities above it."""
    rho, P = fit_window(curve, min_fraction)
    above = rho > rho_th
    return fit_power_law(rho[above], P[above], rho_th)


def fit_compression_ensemble(curves: list[dict[str, np.ndarray]], min_fraction: float = 1e-2,
                             rho_th: float | None = None) -> PowerLaw:
    """One power law fitted to the windows of several samples' curves together (each point of
    each curve weighing alike), ρ_th shared."""
    windows = [fit_window(c, min_fraction) for c in curves]
    return fit_power_law(np.concatenate([w[0] for w in windows]),
                         np.concatenate([w[1] for w in windows]), rho_th)


def plot_stress_density(series: list[tuple[str, np.ndarray, np.ndarray, PowerLaw | None]],
                        path: Path, title: str = "ZD compression") -> Path:
    """Figure 7: stress against density (log–log), and against ρ − ρ_th where the power law is
    a straight line of slope n; series are (label, density, stress, fit or None)."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2))
    for k, (label, rho, P, fit) in enumerate(series):
        colour = f"C{k}"
        positive = P > 0
        left.loglog(rho[positive], P[positive], ".", ms=2, color=colour, alpha=0.5)
        if fit is None:
            left.plot([], [], ".", color=colour, label=label)
            continue
        text = f"{label}: n = {fit.n:.3g} ± {fit.n_err:.2g}"
        above = positive & (rho > fit.rho_th)
        right.loglog(rho[above] - fit.rho_th, P[above], ".", ms=2, color=colour, alpha=0.5)
        r = np.geomspace(max(rho[above].min(), fit.rho_th * (1 + 1e-6)), rho.max(), 100)
        left.loglog(r, fit(r), "-", color=colour, label=text)
        right.loglog(r - fit.rho_th, fit(r), "-", color=colour, label=f"{text}, ρ_th = {fit.rho_th:.1f}")
    left.set(xlabel="density ρ [kg/m³]", ylabel="stress P [Pa]", title=title)
    right.set(xlabel="ρ − ρ_th [kg/m³]", ylabel="stress P [Pa]", title="P = A (ρ − ρ_th)^n")
    for ax in (left, right):
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    return save(fig, path)
