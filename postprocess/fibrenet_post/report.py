"""The report of a run: RUN_DIR/report/index.html and report.md with a PNG per figure, for
every stage file present (structure pictures, energies over time, and the thesis' analyses of
the ZD compression and tensile curves, Figures 4 and 6–12)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import clusters, compression, creping, energy, structure, tensile
from .page import Page, Section, number
from .stagefile import Stage, run_stages

THESIS_ZD = ("thesis Figure 7: n = 2.67, … 4.1 for E_t = 1.1, 10, 100 GPa; bending/shear → "
             "contact at relative density 0.27 (Figure 8)")
# (/structure attribute, label, display scale); the orientation tensor follows them, then ANISOTROPY
STRUCTURE = [("basis_weight", "basis weight [g/m²]", 1e3), ("thickness", "thickness [µm]", 1e6),
             ("density", "density [kg/m³]", 1.0), ("relative_density", "relative density", 1.0),
             ("fibres", "fibres", 1.0), ("length_mean", "mean fibre length [mm]", 1e3),
             ("length_sd", "fibre length s.d. [mm]", 1e3), ("shape_factor", "shape factor", 1.0),
             ("contacts_per_fibre", "contacts per fibre", 1.0), ("bonds_per_fibre", "bonds per fibre", 1.0)]
ANISOTROPY = ("anisotropy", "anisotropy (major/minor eigenvalue)", 1.0)
# (TensileResult field, label, display scale)
TENSILE = [("modulus", "modulus E [MPa]", 1e-6),
           ("strength", "strength σ_c [kPa]", 1e-3),
           ("strain_at_failure", "strain at failure ε_c", 1.0),
           ("elastic_strain", "elastic part (σ_c − σ_0)/E", 1.0),
           ("inelastic_strain", "inelastic part", 1.0)]


def _scalar_row(stage: Stage, key: str, label: str, scale: float) -> list[list[str]]:
    """The table row of a scalar /structure attribute; none if absent, a problem if not a number."""
    value = stage.structure.get(key)
    if isinstance(value, (int, float)):
        return [[label, number(value * scale)]]
    if value is not None:
        stage.problem(f"/structure attribute {key} is not a number (shape {np.shape(value)}): not shown")
    return []


def _pressure_drop_rows(stage: Stage) -> list[list[str]]:
    """A deposit's pressure drop across the fibres (/curve attribute pressure_drop, docs/coupling.md
    (G11)) and the same per basis weight."""
    drop = stage.curve_attrs.get("pressure_drop")
    if drop is None:
        return []
    if not isinstance(drop, (int, float)):
        stage.problem(f"/curve attribute pressure_drop is not a number (shape {np.shape(drop)}): not shown")
        return []
    rows = [["pressure drop across the fibres [Pa]", number(drop)]]
    weight = stage.structure.get("basis_weight")
    if isinstance(weight, (int, float)) and weight > 0:
        rows.append(["pressure drop per basis weight [Pa per g/m²]", number(drop / (weight * 1e3))])
    return rows


def _structure(stage: Stage, out: Path) -> Section:
    """Figures of /structure and pictures of the last snapshot (Figure 4)."""
    s = Section(f"{stage.name}: structure")
    rows = [row for item in STRUCTURE for row in _scalar_row(stage, *item)]
    a = stage.structure.get("orientation")  # 2×2 (stagefile reads the layout)
    if a is not None:
        rows.append(["orientation a_xx, a_xy, a_yy", f"{a[0, 0]:.3f}, {a[0, 1]:.3f}, {a[1, 1]:.3f}"])
    rows += _scalar_row(stage, *ANISOTROPY)
    rows += _pressure_drop_rows(stage)
    if rows:
        s.tables.append((["quantity", "value"], rows))
    snap, box = stage.last_snapshot(), stage.box()
    if snap is not None and np.any(snap.fibre >= 0):
        s.paragraphs.append(f"Last snapshot: t = {snap.time:.4g} s, step {snap.step}, "
                            f"{len(snap.radius)} beads.")
        for colour in ("height", "fibre"):
            structure.top_view(snap, box, out / f"{stage.name}_top_{colour}.png", colour)
            s.images.append(f"{stage.name}_top_{colour}.png")
        structure.cross_section(snap, box, out / f"{stage.name}_section.png")
        s.images.append(f"{stage.name}_section.png")
    return s


def _compression(stage: Stage, out: Path) -> Section:
    """Figures 6–8 and the power-law fit of one ZD compression curve."""
    c, attrs = stage.curve, stage.curve_attrs
    s = Section(f"{stage.name}: ZD compression", [THESIS_ZD])
    try:
        fit = compression.fit_compression(c)
        s.tables.append((["P = A (ρ − ρ_th)^n", "value"], [
            ["n", number(fit.n, fit.n_err)], ["A [Pa·(m³/kg)^n]", number(fit.A, fit.A_err)],
            ["ρ_th [kg/m³]", number(fit.rho_th, fit.rho_th_err)], ["points fitted", str(fit.points)],
            ["rms of ln P", number(fit.rms_log)],
            ["E_t [GPa]", number(attrs.get("transverse_modulus", np.nan) / 1e9)]]))
    except ValueError as error:
        fit = None
        s.paragraphs.append(f"No power-law fit: {error}.")
    compression.plot_stress_density([(stage.name, c["density"], c["stress"], fit)],
                                    out / f"{stage.name}_stress_density.png")
    s.images.append(f"{stage.name}_stress_density.png")
    shares = energy.energy_shares(c)
    if shares:
        energy.plot_partition(c["strain"], shares, "compressive strain", out / f"{stage.name}_energy.png",
                              "Strain energy by mode (Figure 6)")
        s.images.append(f"{stage.name}_energy.png")
        s.paragraphs.append(f"Quasi-static check: max kinetic/strain energy = "
                            f"{number(energy.quasi_static_ratio(c), digits=2)}.")
    rel = clusters.relative_density(c, attrs.get("fibre_density"))
    if shares and np.all(np.isfinite(rel)):
        energy.plot_transition(rel, shares, c.get("contacts_per_fibre"), out / f"{stage.name}_transition.png")
        s.images.append(f"{stage.name}_transition.png")
    if any(k in c for k in ("contacts_per_fibre", "clusters", "bridging_clusters")):
        cs = clusters.summarise(c, attrs.get("fibre_density"))
        s.tables.append((["at the largest compression", "this run", "thesis"], [
            ["strain", number(cs.strain), ""], ["relative density", number(cs.relative_density), ""],
            ["contacts per fibre", number(cs.contacts_per_fibre), ""],
            ["clusters", number(cs.clusters), ""], ["bridging clusters", number(cs.bridging_clusters), ""],
            ["bridging / clusters", number(cs.bridging_fraction), "0.28"],
            ["contact energy in bridging clusters", number(cs.bridging_energy_share), "0.86"],
            ["relative density where bridging begins", number(cs.bridging_onset), "0.13"]]))
        clusters.plot_clusters(c, out / f"{stage.name}_clusters.png")
        s.images.append(f"{stage.name}_clusters.png")
    return s


def _tensile(stage: Stage, out: Path) -> Section:
    """Modulus, strength, strain at failure (the stage's own figures), Figure 10's energy split
    over strain, and broken bonds."""
    c, attrs = stage.curve, stage.curve_attrs
    r = tensile.result(c, attrs)
    s = Section(f"{stage.name}: tension")
    s.tables.append((["quantity", "value"],
                     [[label, number(getattr(r, name) * scale)] for name, label, scale in TENSILE]))
    s.paragraphs.append(f"Modulus: straight-line fit over strain ≤ {r.fit_strain:.4g} (a quarter of ε_c); "
                        "ε_c is the strain at peak stress. Density "
                        f"{number(attrs.get('density'))} kg/m³, bond strength factor "
                        f"{number(attrs.get('bond_strength_scale'))}.")
    s.paragraphs.append("Quasi-static check: max kinetic/strain energy up to peak stress = "
                        f"{number(energy.quasi_static_ratio(c, end=r.peak), digits=2)}.")
    if "broken_bonds" in c:
        s.paragraphs.append(f"Broken bonds: {c['broken_bonds'][r.peak]:.0f} at peak stress, "
                            f"{c['broken_bonds'][-1]:.0f} at the end.")
    tensile.plot_curve(c, r, out / f"{stage.name}_stress_strain.png", f"{stage.name}: stress–strain")
    s.images.append(f"{stage.name}_stress_strain.png")
    shares = energy.energy_shares(c)
    if shares:
        energy.plot_partition(c["strain"], shares, "strain", out / f"{stage.name}_energy.png",
                              "Strain energy by mode")
        s.images.append(f"{stage.name}_energy.png")
    return s


# (/curve attribute of the crepe stage, label, display scale)
CREPE = [("crepe_frequency", "crepe frequency [1/cm]", 1e-2), ("crepe_amplitude", "crepe amplitude [µm]", 1e6),
         ("profile_length", "profile length on the blade face [mm]", 1e3),
         ("fibre_bonds_broken_at_0375ms", "fibre–fibre bonds broken 0.375 ms after impact", 1.0),
         ("fragments", "fragments", 1.0), ("dust_mass", "dust (≤ 0.4 mm) [µg]", 1e9),
         ("lint_mass", "lint [µg]", 1e9), ("fragment_speed", "fragment speed [m/s]", 1.0)]


def _creping(stage: Stage, out: Path) -> Section:
    """The crepe stage's figures, the broken-bond curve and the side view at the blade (Figure 5)."""
    c, attrs = stage.curve, stage.curve_attrs
    s = Section(f"{stage.name}: creping")
    s.tables.append((["quantity", "value"], [[label, number(attrs[k] * scale)]
                                             for k, label, scale in CREPE if k in attrs]))
    s.paragraphs.append(f"Machine speed {number(attrs.get('machine_speed'))} m/s, reel speed "
                        f"{number(attrs.get('reel_speed'))} m/s; at the end "
                        f"{100 * c['fibre_bonds_broken'][-1]:.1f} % of the fibre–fibre bonds and "
                        f"{100 * c['adhesives_broken'][-1]:.1f} % of the adhesive bonds are broken.")
    creping.plot_broken(c, out / f"{stage.name}_broken.png")
    s.images.append(f"{stage.name}_broken.png")
    snap = stage.last_snapshot()
    if snap is not None and snap.velocity is not None and "machine_speed" in attrs:
        creping.side_view(snap, attrs["machine_speed"], out / f"{stage.name}_side.png")
        s.images.append(f"{stage.name}_side.png")
        if len(stage.snapshots) > 2:  # the stage's frames
            creping.animation(stage, attrs["machine_speed"], out / f"{stage.name}_impact.gif")
            s.images.append(f"{stage.name}_impact.gif")
    return s


def report(run_dir: str | Path) -> Path:
    """Write RUN_DIR/report/ (index.html, report.md, PNGs) for the stage files present; returns
    the path of index.html."""
    run_dir = Path(run_dir)
    out = run_dir / "report"
    out.mkdir(parents=True, exist_ok=True)
    stages = run_stages(run_dir)
    page = Page(f"FibreNet run {run_dir.resolve().name}")
    if not stages:
        page.sections.append(Section("No results", [f"No stage files (*.h5) in {run_dir}."]))
    for stage in stages:
        if stage.structure or stage.snapshots:
            page.sections.append(_structure(stage, out))
        if stage.problems:
            page.sections.append(Section(f"{stage.name}: warnings", [
                f"Warning: {p}." for p in stage.problems]))
        if "time" in stage.timeseries:
            energy.plot_timeseries(stage.timeseries, out / f"{stage.name}_timeseries.png",
                                   f"{stage.name}: energies")
            page.sections.append(Section(f"{stage.name}: energies over time",
                                         images=[f"{stage.name}_timeseries.png"]))
        if stage.kind is None:
            continue
        if stage.missing:
            page.sections.append(Section(f"{stage.name}: {stage.kind}",
                                         [f"/curve lacks {', '.join(stage.missing)}: not analysed."]))
        elif stage.kind == "zd_compression":
            page.sections.append(_compression(stage, out))
        elif stage.kind == "crepe":
            page.sections.append(_creping(stage, out))
        else:
            page.sections.append(_tensile(stage, out))
    page.write(out, "report", "index.html")
    return out / "index.html"
