"""Synthetic stage files in exactly the layout the C++ stages write (docs/postprocess.md,
"Input files"), so that postprocess/ is tested without fibrenet."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import h5py
import numpy as np

FIBRE_DENSITY = 1500.0  # kg/m³, wall density
BOX = (1e-3, 1e-3, 4e-4)  # m


def parameters(stages: list[tuple[str, str]], box: tuple[float, float, float] = BOX,
               extra: str = "") -> str:
    """Resolved-case TOML with the domain and the stage chain [(name, type)]."""
    text = (f"[domain]\nlo = [0.0, 0.0, 0.0]\nhi = [{box[0]!r}, {box[1]!r}, {box[2]!r}]\n"
            f'periodic = ["x", "y"]\n\n[materials.pulp]\ndensity = {FIBRE_DENSITY!r}\n{extra}')
    return text + "".join(f'\n[[stages]]\ntype = "{t}"\nname = "{n}"\n' for n, t in stages)


def network(fibres: int = 30, beads: int = 40, radius: float = 1e-5, box=BOX,
            seed: int = 0) -> dict[str, np.ndarray]:
    """Straight fibres of random in-plane direction, bead spacing 2a, wrapped into the periodic
    x–y box (so many cross a side); fibres stacked in z."""
    rng = np.random.default_rng(seed)
    pos = []
    for f in range(fibres):
        start = rng.uniform(0, 1, 2) * box[:2]
        phi = rng.uniform(0, np.pi)
        s = 2 * radius * np.arange(beads)
        xy = (start + np.outer(s, [np.cos(phi), np.sin(phi)])) % np.asarray(box[:2])
        pos.append(np.column_stack([xy, np.full(beads, radius * (1 + 2 * f % 10))]))
    n = fibres * beads
    pairs = np.array([(k, k + 1) for k in range(n - 1) if (k + 1) % beads], dtype=np.int32)
    return {"position": np.vstack(pos), "velocity": np.zeros((n, 3)), "radius": np.full(n, radius),
            "fibre": np.repeat(np.arange(fibres, dtype=np.int32), beads),
            "global_id": np.arange(n, dtype=np.int64), "bonds/pairs": pairs}


def write_stage(path: Path, parameters_text: str | None = None,
                snapshots: list[dict[str, np.ndarray]] = (), timeseries: dict[str, np.ndarray] | None = None,
                curve: tuple[dict[str, np.ndarray], dict[str, Any]] | None = None,
                structure: tuple[dict[str, np.ndarray], dict[str, Any]] | None = None) -> Path:
    """One stage file: /parameters (dataset), /snapshots/NNNNNN, /timeseries, /curve, /structure."""
    with h5py.File(path, "w") as f:
        if parameters_text is not None:
            f["parameters"] = parameters_text
        for k, snap in enumerate(snapshots):
            g = f.create_group(f"snapshots/{k:06d}")
            g.attrs["time"], g.attrs["step"] = 1e-4 * (k + 1), 100 * (k + 1)
            for name, data in snap.items():
                g[name] = data
        groups = {"timeseries": None if timeseries is None else (timeseries, {}), "curve": curve,
                  "structure": structure}
        for group, content in groups.items():
            if content is None:
                continue
            g = f.create_group(group)
            for name, data in content[0].items():
                g[name] = data
            g.attrs.update(content[1])
    return Path(path)


def timeseries(points: int = 50) -> dict[str, np.ndarray]:
    t = np.linspace(0, 1e-3, points)
    ts = {k: np.full(points, 1e-9) for k in ("bond_normal", "bond_shear", "bond_bending", "bond_twist",
                                             "contact_normal", "contact_tangential", "wall")}
    ts.update(time=t, kinetic=1e-6 * np.exp(-t / 2e-4))
    ts["total"] = sum(ts[k] for k in ts if k != "time")
    return ts


def structure(thickness: float = 1e-4) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """/structure as OutputFile::write_structure writes it: the orientation tensor as 4 values
    a_xx, a_xy, a_yx, a_yy, everything else scalar attributes."""
    bw, a = 0.02, np.array([0.6, 0.05, 0.05, 0.4])
    w = np.linalg.eigvalsh(a.reshape(2, 2))
    return ({"orientation": a},
            {"basis_weight": bw, "thickness": thickness, "density": bw / thickness,
             "relative_density": bw / thickness / FIBRE_DENSITY, "fibres": 30.0, "beads": 1200.0,
             "length_mean": 7.8e-4, "length_sd": 0.0, "shape_factor": 1.0,
             "anisotropy": w[1] / w[0], "contacts_per_fibre": 3.5, "bonds_per_fibre": 0.0})


def zd_curve(A: float = 2.0, n: float = 2.67, rho_th: float = 63.3, rho0: float = 50.0,
             strain_max: float = 0.8, points: int = 400, noise: float = 0.0, seed: int = 0,
             transverse_modulus: float = 1.1e9, crossover_strain: float = 0.4,
             ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """A ZD compression /curve: P = A (ρ − ρ_th)^n (0 below ρ_th), ρ = ρ0 / (1 − ε). Energy: the
    contact share is s = ε²/(ε² + ε_x²), bending 0.6 (1 − s), shear 0.3 (1 − s), normal 0.07 (1 − s),
    twist 0.03 (1 − s); clusters 1 + 50 ε, of which bridging 0.28 (ε − 0.3)/(ε_max − 0.3) for
    ε > 0.3, carrying 0.86 (ε − 0.3)/(ε_max − 0.3) of the contact energy."""
    rng = np.random.default_rng(seed)
    eps = np.linspace(0, strain_max, points)
    rho = rho0 / (1 - eps)
    P = A * np.clip(rho - rho_th, 0, None) ** n * np.exp(rng.normal(0, noise, points))
    U = 1e-6 * eps ** 2
    s = eps ** 2 / (eps ** 2 + crossover_strain ** 2)
    clusters = 1 + 50 * eps
    ramp = np.clip((eps - 0.3) / (strain_max - 0.3), 0, None) * (eps > 0.3)
    bw, h0 = 0.02, 0.02 / rho0
    data = {"time": eps * 1e-3, "strain": eps, "thickness": h0 * (1 - eps), "density": rho, "stress": P,
            "energy_normal": 0.07 * (1 - s) * U, "energy_shear": 0.3 * (1 - s) * U,
            "energy_bending": 0.6 * (1 - s) * U, "energy_twist": 0.03 * (1 - s) * U,
            "energy_contact": s * U, "kinetic": 1e-3 * U, "contacts_per_fibre": 2 + 20 * eps,
            "clusters": clusters, "bridging_clusters": 0.28 * ramp * clusters,
            "bridging_energy_share": 0.86 * ramp}
    return data, {"basis_weight": bw, "area": 1e-6, "fibre_density": FIBRE_DENSITY,
                  "transverse_modulus": transverse_modulus}


def tensile_curve(E: float = 1e8, strength: float = 1.4e6, strain_at_failure: float = 0.03,
                  yield_fraction: float = 0.7, density: float = 150.0, tau: float = 1.0,
                  points: int = 401) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """A bilinear tensile /curve: slope E up to yield_fraction × strength, then linear to the
    strength at strain_at_failure, then a linear drop to zero over a third of that strain; its
    attributes are the figures the tensile stage writes, exact for this curve (the fit window,
    a quarter of the strain at failure, lies in the first, straight part)."""
    eps_y = yield_fraction * strength / E
    end = 4 / 3 * strain_at_failure
    eps = np.linspace(0, end, points)
    sig = np.interp(eps, [0, eps_y, strain_at_failure, end], [0, yield_fraction * strength, strength, 0])
    broken = np.where(eps > eps_y, np.floor(1000 * (eps - eps_y) / end), 0)
    U = 0.5 * sig * eps * 1e-9
    data = {"time": eps * 1e-2, "strain": eps, "stress": sig, "broken_bonds": broken,
            "broken_fibre_bonds": np.zeros(points), "energy_normal": 0.3 * U, "energy_shear": 0.05 * U,
            "energy_bending": 0.6 * U, "energy_twist": 0.01 * U, "energy_contact": 0.04 * U,
            "kinetic": 1e-3 * U}
    elastic = strength / E
    return data, {"density": density, "bond_strength_scale": tau, "modulus": E, "intercept": 0.0,
                  "fit_strain": float(eps[eps <= 0.25 * strain_at_failure][-1]), "strength": strength,
                  "strain_at_failure": strain_at_failure, "elastic_strain_at_failure": elastic,
                  "inelastic_strain_at_failure": strain_at_failure - elastic}


def write_run(run_dir: Path) -> Path:
    """A run with the stages generate, deposit (forming), zd_compression and tensile."""
    run_dir.mkdir(parents=True, exist_ok=True)
    chain = [("generate", "generate"), ("deposit", "deposit"), ("zd", "zd_compression"),
             ("tensile", "tensile")]
    text = parameters(chain)
    net = network()
    write_stage(run_dir / "generate.h5", text, [net], timeseries(), structure=structure(3e-4))
    write_stage(run_dir / "deposit.h5", text, [net, net], timeseries(), curve=({}, {"pressure_drop": 282.6}),
                structure=structure())
    write_stage(run_dir / "deposit.checkpoint.h5", text, [net])
    write_stage(run_dir / "zd.h5", text, [net], timeseries(), curve=zd_curve(noise=0.02))
    write_stage(run_dir / "tensile.h5", text, [net], timeseries(), curve=tensile_curve())
    return run_dir
