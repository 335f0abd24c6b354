"""In-plane tension: modulus, strength and strain to failure (thesis §6, Figures 9, 11, 12, 15).

The tensile stage fits them and writes them to its /curve (dem/src/analysis/tensile_fit.cpp,
attributes in docs/output.md); this module reads them and draws them. Definitions
(docs/postprocess.md):
- modulus E: slope of a straight line σ_0 + E ε fitted to stress against strain from the start
  up to a quarter of the strain at peak stress (at least 3 points): early enough that the curve
  is still linear and few bonds have broken, long enough to average the dynamic noise;
- strength σ_c: the largest stress;
- strain at failure ε_c: the strain at that largest stress (not where the stress later drops);
- elastic part ε_c^e = (σ_c − σ_0) / E (the strain at which the modulus line reaches σ_c: a
  residual stress σ_0 of the formed sheet is no strain), inelastic part ε_c^ie = ε_c − ε_c^e
  (bond breakage, Figure 12).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from .plotting import save
from .powerlaw import ModulusLaw, StrengthLaw

# TensileResult's fields and the /curve attributes the tensile stage writes them to.
ATTRIBUTES = {"modulus": "modulus", "intercept": "intercept", "fit_strain": "fit_strain",
              "strength": "strength", "strain_at_failure": "strain_at_failure",
              "elastic_strain": "elastic_strain_at_failure",
              "inelastic_strain": "inelastic_strain_at_failure"}


@dataclass(frozen=True)
class TensileResult:
    modulus: float
    strength: float
    strain_at_failure: float
    elastic_strain: float
    inelastic_strain: float
    fit_strain: float   # upper end of the modulus window
    intercept: float    # stress intercept of the modulus line
    peak: int           # index of the peak stress


def result(curve: dict[str, np.ndarray], attrs: dict[str, Any]) -> TensileResult:
    """The figures the tensile stage wrote to its /curve (attrs: its attributes, every one of
    ATTRIBUTES present), and the row of the peak stress in `curve`."""
    peak = int(np.nanargmax(curve["stress"]))
    return TensileResult(peak=peak, **{field: float(attrs[name]) for field, name in ATTRIBUTES.items()})


def plot_curve(curve: dict[str, np.ndarray], r: TensileResult, path: Path, title: str = "Tension") -> Path:
    """Stress–strain with the modulus line and the failure point; broken bonds on a second axis."""
    eps, sig = curve["strain"], curve["stress"]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(eps, sig / 1e3, label="stress")
    line = np.array([0.0, r.elastic_strain])
    ax.plot(line, (r.modulus * line + r.intercept) / 1e3, "--",
            label=f"E = {r.modulus / 1e6:.4g} MPa (fit to ε ≤ {r.fit_strain:.3g})")
    ax.plot(r.strain_at_failure, r.strength / 1e3, "o", label=f"σ_c = {r.strength / 1e3:.4g} kPa")
    ax.set(xlabel="strain", ylabel="stress [kPa]", title=title)
    ax.grid(alpha=0.3)
    if "broken_bonds" in curve:
        twin = ax.twinx()
        twin.plot(eps, curve["broken_bonds"], color="grey", lw=1, label="broken bonds")
        if "broken_fibre_bonds" in curve:
            twin.plot(eps, curve["broken_fibre_bonds"], color="grey", lw=1, ls=":",
                      label="broken fibre bonds")
        twin.set_ylabel("broken bonds (cumulative)")
        twin.legend(fontsize=8, loc="lower right")
    ax.legend(fontsize=8, loc="upper left")
    return save(fig, path)


def plot_modulus_law(rho: np.ndarray, E: np.ndarray, law: ModulusLaw, path: Path) -> Path:
    """Figure 9: modulus against density with E ∝ (ρ − ρ_th)^n (and the exponents per half)."""
    f = law.full
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.loglog(rho - f.rho_th, E, "o", label="runs")
    x = np.geomspace((rho - f.rho_th).min(), (rho - f.rho_th).max(), 100)
    ax.loglog(x, f(x + f.rho_th), "-", label=f"n = {f.n:.3g} ± {f.n_err:.2g}, ρ_th = {f.rho_th:.1f}")
    for name, half in (("low", law.low), ("high", law.high)):
        if half is not None:
            ax.plot([], [], " ", label=f"{name}-density half: n = {half.n:.3g} ± {half.n_err:.2g}")
    ax.set(xlabel="ρ − ρ_th [kg/m³]", ylabel="modulus E [Pa]", title="E ∝ (ρ − ρ_th)^n")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return save(fig, path)


def plot_strength_law(rho: np.ndarray, sigma: np.ndarray, tau: np.ndarray, law: StrengthLaw,
                      path: Path) -> Path:
    """Figure 11: strength over τ_b^l against ρ − ρ_th; the runs of all bond strengths collapse."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for t in np.unique(tau):
        k = tau == t
        ax.loglog(rho[k] - law.rho_th, sigma[k] / t ** law.l, "o", label=f"τ_b = {t:.3g}")
    x = np.geomspace((rho - law.rho_th).min(), (rho - law.rho_th).max(), 100)
    ax.loglog(x, law(x + law.rho_th, 1.0), "-",
              label=f"m = {law.m:.3g} ± {law.m_err:.2g}, l = {law.l:.3g} ± {law.l_err:.2g}, "
                    f"ρ_th = {law.rho_th:.1f}")
    ax.set(xlabel="ρ − ρ_th [kg/m³]", ylabel="σ_c / τ_b^l [Pa]", title="σ_c ∝ (ρ − ρ_th)^m τ_b^l")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return save(fig, path)


def plot_strain_parts(rho: np.ndarray, tau: np.ndarray, results: list[TensileResult], path: Path) -> Path:
    """Figure 12: strain at failure and its elastic and inelastic parts against density, a line
    per bond strength factor τ_b."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, t in enumerate(np.unique(tau)):
        order = [i for i in np.argsort(rho) if tau[i] == t]
        suffix = f", τ_b = {t:.3g}" if len(np.unique(tau)) > 1 else ""
        for style, attr, label in (("o-", "strain_at_failure", "total ε_c"),
                                   ("s--", "elastic_strain", "elastic ε_c^e"),
                                   ("^:", "inelastic_strain", "inelastic ε_c^ie")):
            ax.plot(rho[order], [getattr(results[i], attr) for i in order], style, color=f"C{k}",
                    label=label + suffix)
    ax.set(xlabel="density [kg/m³]", ylabel="strain", title="Strain to failure")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return save(fig, path)


def plot_failure_envelope(rho: np.ndarray, tau: np.ndarray, results: list[TensileResult],
                          path: Path) -> Path:
    """Figure 15: strength against strain at failure, the runs of each bond strength factor joined
    in order of density (the thesis finds a C shape)."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, t in enumerate(np.unique(tau)):
        order = [i for i in np.argsort(rho) if tau[i] == t]
        eps = [results[i].strain_at_failure for i in order]
        sig = [results[i].strength / 1e3 for i in order]
        ax.plot(eps, sig, "-", color="grey", lw=1)
        points = ax.scatter(eps, sig, c=rho[order], marker="os^vD"[k % 5], cmap="viridis",
                            vmin=rho.min(), vmax=rho.max(), zorder=3, label=f"τ_b = {t:.3g}")
    fig.colorbar(points, ax=ax, label="density [kg/m³]")
    ax.set(xlabel="strain at failure ε_c", ylabel="strength σ_c [kPa]", title="Failure envelope")
    ax.grid(alpha=0.3)
    if len(np.unique(tau)) > 1:
        ax.legend(fontsize=8)
    return save(fig, path)
