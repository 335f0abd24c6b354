"""Validation of fibreFoam, the coupled CFD-DEM solver (docs/coupling.md, "Validation").
Each test writes an OpenFOAM case, runs it with `fibrenet run CASE_DIR` and reads the DEM results.
Environment: FIBRENET (the fibrenet program), FIBRENET_TEST_DIR (where the cases go)."""
import math
import os
import shutil
import subprocess
import sys
import unittest
from pathlib import Path

import h5py
import numpy as np
from scipy.optimize import brentq

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "postprocess"))
from fibrenet_post.foam_case import FoamCase, Patch  # noqa: E402

FIBRENET = os.environ.get("FIBRENET", "build/dem/fibrenet")
WORK = Path(os.environ.get("FIBRENET_TEST_DIR", "build/tests/coupling"))

WATER = dict(rho=998.0, nu=1.0e-6)  # [kg/m^3], [m^2/s]
G = 9.81


def material(density, youngs_modulus):
    """The [materials.solid] table of the test scenes."""
    return (f'[materials.solid]\ndensity = "{density}"\nyoungs_modulus = "{youngs_modulus}"\n'
            f'poisson_ratio = 0.3\nrestitution = 0.5\nfriction = 0.3')


def dem_scene(bodies, duration, snapshot="1 ms", material_density="2500 kg/m^3"):
    """A DEM case in a closed 40 x 40 x 80 mm box: `bodies` ([[spheres]] or [[fibres]] tables),
    gravity, linear contacts (they set the DEM's critical step), one coupled deposit stage."""
    return f"""gravity = [0, 0, "-9.81 m/s^2"]
[domain]
lo = ["-20 mm", "-20 mm", "0 mm"]
hi = ["20 mm", "20 mm", "80 mm"]
{material(material_density, "1 GPa")}
{bodies}
[output]
snapshot_every = "{snapshot}"
[[stages]]
type = "deposit"
fluid = "coupled"
duration = "{duration}"
min_duration = "{duration}"
"""


def closed_box(dem, end_time, delta_t=1e-3, exchange=("velocity", "momentum", "voidfraction")):
    wall = Patch("wall")
    return FoamCase(lo=(-0.02, -0.02, 0.0), hi=(0.02, 0.02, 0.08), cells=(10, 10, 20),
                    patches={s: wall for s in ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")},
                    delta_t=delta_t, end_time=end_time, dem_case=dem, exchange=exchange, **WATER)


def run(case, name, processes=1):
    d = WORK / name
    subprocess.run(["rm", "-rf", str(d)], check=True)
    case.write(d)
    cmd = [FIBRENET, "run", str(d)] + (["--np", str(processes)] if processes > 1 else [])
    return d, subprocess.run(cmd, capture_output=True, text=True)


def last_snapshot(dem_dir):
    with h5py.File(Path(dem_dir) / "deposit.h5", "r") as f:
        snap = f["snapshots"][sorted(f["snapshots"])[-1]]
        return {k: snap[k][()] for k in ("position", "velocity", "global_id")}


def tirado(p):
    """Slender-body resistances per unit length / mu (Tirado & Garcia de la Torre 1979)."""
    gt = -0.207 + 0.980 / p - 0.133 / p ** 2
    gn = 0.839 + 0.185 / p + 0.233 / p ** 2
    return 2 * math.pi / (math.log(p) + gt), 4 * math.pi / (math.log(p) + gn)


class SphereTerminalVelocity(unittest.TestCase):
    """A glass sphere (a = 50 um) settles in water to the Schiller-Naumann terminal velocity
    (tolerance < 3 %; Re = 0.73, reached after 11 relaxation times)."""

    def test_terminal_velocity(self):
        sphere = '[[spheres]]\nmaterial = "solid"\nradius = "50 um"\npositions = [["0.3 mm", "0.7 mm", "60 mm"]]'
        d, r = run(closed_box(dem_scene(sphere, "15 ms"), 0.015), "sphere")
        self.assertEqual(r.returncode, 0, r.stderr)
        v = last_snapshot(d / "dem")["velocity"][0]
        a, rho_p, rho_f, mu = 50e-6, 2500.0, WATER["rho"], WATER["rho"] * WATER["nu"]
        weight = (rho_p - rho_f) * G * 4 / 3 * math.pi * a ** 3

        def excess(u):
            re = rho_f * u * 2 * a / mu
            return 0.5 * 24 / re * (1 + 0.15 * re ** 0.687) * rho_f * math.pi * a * a * u * u - weight

        expected = brentq(excess, 1e-9, 1.0)
        error = (-v[2] - expected) / expected
        print(f"sphere terminal velocity {-v[2]:.6g} m/s, Schiller-Naumann {expected:.6g}: "
              f"error {error:.2e}")
        self.assertLess(abs(error), 0.01)


class FibreSedimentation(unittest.TestCase):
    """A straight fibre (p = 20) sinks broadside and end-on at the slender-body velocities; their
    ratio is 2 (ln p + g_t) / (ln p + g_n) (tolerance < 5 %)."""

    def sink(self, vertical):
        pts = ('[["0.3 mm", "0.2 mm", "60 mm"], ["0.3 mm", "0.2 mm", "61 mm"]]' if vertical else
               '[["-0.2 mm", "0.2 mm", "60 mm"], ["0.8 mm", "0.2 mm", "60 mm"]]')
        fibre = f'[[fibres]]\nmaterial = "solid"\nradius = "25 um"\npoints = {pts}'
        dem = dem_scene(fibre, "12 ms", material_density="1500 kg/m^3")
        d, r = run(closed_box(dem, 0.012), f"fibre_{'end_on' if vertical else 'broadside'}")
        self.assertEqual(r.returncode, 0, r.stderr)
        return float(np.mean(last_snapshot(d / "dem")["velocity"][:, 2]))

    def test_broadside_and_end_on(self):
        a, p, mu = 25e-6, 20.0, WATER["rho"] * WATER["nu"]
        xi_t, xi_n = tirado(p)
        load = (1500.0 - WATER["rho"]) * G * math.pi * a * a  # per unit length (cylinder mass)
        u_n, u_t = -self.sink(False), -self.sink(True)
        e_n, e_t = load / (xi_n * mu), load / (xi_t * mu)
        ratio, expected = u_t / u_n, xi_n / xi_t
        print(f"fibre broadside {u_n:.6g} m/s (slender body {e_n:.6g}), end-on {u_t:.6g} "
              f"({e_t:.6g}); ratio {ratio:.5f} vs {expected:.5f}: error {ratio / expected - 1:.2e}")
        self.assertLess(abs(u_n / e_n - 1), 0.02)
        self.assertLess(abs(u_t / e_t - 1), 0.02)
        self.assertLess(abs(ratio / expected - 1), 0.05)


def internal_field(path):
    """The internalField of an ascii OpenFOAM field file as an array (uniform: one row)."""
    text = Path(path).read_text()
    body = text.split("internalField", 1)[1].split(";", 1)[0].strip()
    if body.startswith("uniform"):
        return np.array([[float(x) for x in body[7:].strip(" ()").split()]])
    rows = body.split("(", 1)[1].rsplit(")", 1)[0]
    return np.array([[float(x) for x in r.strip("()").split()] for r in rows.split("\n") if r.strip("() ")])


class FixedBed(unittest.TestCase):
    """Flow through a fixed bed of 1331 spheres (d = 1 mm, simple cubic, solid fraction 0.403)
    filling a periodic 12 mm cube, driven by a mean pressure gradient G, with the Koch-Hill law:
    the superficial velocity against Kozeny-Carman with Macdonald's inertial term,
    G = 180 mu U phi^2 / (eps^3 d^2) + 1.8 rho U^2 phi / (eps^3 d) (tolerance < 10 %)."""

    def test_superficial_velocity(self):
        n, box, d = 11, 12e-3, 1e-3
        s = box / n
        beads = "\n".join(
            f'[[fibres]]\nmaterial = "solid"\nradius = "0.5 mm"\nbeads = [[{(i + .5) * s!r}, '
            f'{(j + .5) * s!r}, {(k + .5) * s!r}]]\nfixed_beads = [0]'
            for i in range(n) for j in range(n) for k in range(n))
        dem = f"""[domain]
lo = [0, 0, 0]
hi = [{box!r}, {box!r}, {box!r}]
periodic = ["x", "y", "z"]
{material("2500 kg/m^3", "1 MPa")}
{beads}
[integration]
dt = "0.1 ms"          # the beads are fixed: no interaction sets a step
[[stages]]
type = "deposit"
fluid = "coupled"
sphere_drag = "KochHill"
buoyancy = false
duration = "30 ms"
min_duration = "30 ms"
"""
        G = 137.0
        cyc = Patch("cyclic")
        case = FoamCase(lo=(0.0, 0.0, 0.0), hi=(box,) * 3, cells=(4, 4, 4),
                        patches={side: cyc for side in ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")},
                        delta_t=1e-3, end_time=0.03, dem_case=dem,
                        extra_coupling={"drivingPressureGradient": f"(0 0 {G})"}, **WATER)
        out, r = run(case, "fixed_bed")
        self.assertEqual(r.returncode, 0, r.stderr)
        u = internal_field(out / "0.03" / "U")[:, 2]
        eps_cells = internal_field(out / "0.03" / "voidfraction")[:, 0]
        superficial = float(np.mean(eps_cells * u))
        phi = n ** 3 * math.pi * d ** 3 / 6 / box ** 3
        eps, mu, rho = 1 - phi, WATER["rho"] * WATER["nu"], WATER["rho"]
        a2, a1 = 1.8 * rho * phi / (eps ** 3 * d), 180 * mu * phi ** 2 / (eps ** 3 * d ** 2)
        expected = (-a1 + math.sqrt(a1 * a1 + 4 * a2 * G)) / (2 * a2)
        error = superficial / expected - 1
        print(f"fixed bed (phi = {phi:.4f}, void fraction in the cells {eps_cells.min():.4f}-"
              f"{eps_cells.max():.4f}): superficial velocity {superficial:.5g} m/s, "
              f"Kozeny-Carman/Macdonald {expected:.5g}: error {error:+.3f}")
        self.assertLess(abs(error), 0.10)


class MatPermeability(unittest.TestCase):
    """A fixed random planar mat of straight fibres (a = 10 um, 0.5 mm, solid fraction 0.05 and
    0.1) filling a periodic 1 mm cube, air driven across it at Re = 0.01 by a mean pressure
    gradient G: the permeability k = mu U_s / G against Davies' filter media (tolerance 30 %), and
    within 5 % of itself over a factor 2 in cell size (0.2, 0.1, 0.05 mm) and in kernel half-width
    (0.3, 0.15 mm), the mat's segments reading the flow averaged over eight fibre spacings (G12)
    (docs/coupling.md, "Drag in a mat"). The dilute law's result is printed beside."""
    A, BOX, MU, RHO = 10e-6, 1e-3, 1.8e-5, 1.2

    def mat(self, phi=0.05, length=0.5e-3, seed=7, isotropic=False):
        rng = np.random.default_rng(seed)
        segments, fibres, volume = math.ceil(length / (2 * self.A)), [], 0.0
        while volume < phi * self.BOX ** 3:
            c, azimuth = rng.uniform(0, self.BOX, 3), rng.uniform(0, 2 * math.pi)
            t = np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
            if isotropic:
                t = rng.normal(size=3)
                t /= np.linalg.norm(t)
            fibres.append([c + (k * length / segments - length / 2) * t for k in range(segments + 1)])
            volume += math.pi * self.A ** 2 * length
        return fibres

    def permeability(self, name, fibres, cells, kernel_width, G, mat_drag=True, axis=2):
        box = self.BOX
        text = [f'[domain]\nlo = [0, 0, 0]\nhi = [{box!r}, {box!r}, {box!r}]\n'
                f'periodic = ["x", "y", "z"]', material("1500 kg/m^3", "1 GPa"),
                '[contact]\nmodel = "none"']
        for f in fibres:
            beads = ", ".join(f"[{p[0]!r}, {p[1]!r}, {p[2]!r}]" for p in f)
            text.append(f'[[fibres]]\nmaterial = "solid"\nradius = "10 um"\nbeads = [{beads}]\n'
                        f'fixed_beads = [{", ".join(str(i) for i in range(len(f)))}]')
        text.append(f'[integration]\ndt = "0.1 ms"          # the beads are fixed\n[[stages]]\n'
                    f'type = "deposit"\nfluid = "coupled"\nbuoyancy = false\n'
                    f'kernel_width = {kernel_width!r}\nmat_drag = {str(mat_drag).lower()}\n'
                    f'duration = "3 ms"\nmin_duration = "3 ms"')
        cyc = Patch("cyclic")
        case = FoamCase(lo=(0.0,) * 3, hi=(box,) * 3, cells=(cells,) * 3,
                        patches={side: cyc for side in ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")},
                        delta_t=1e-4, end_time=3e-3, dem_case="\n".join(text) + "\n",
                        extra_coupling={"drivingPressureGradient":
                                        "({} {} {})".format(*(G if a == axis else 0 for a in range(3)))},
                        rho=self.RHO, nu=self.MU / self.RHO)
        out, r = run(case, name)
        self.assertEqual(r.returncode, 0, r.stderr)
        u = internal_field(out / "0.003" / "U")[:, axis]
        eps = internal_field(out / "0.003" / "voidfraction")[:, 0]
        return self.MU * float(np.mean(eps * u)) / G

    def test_against_davies_and_the_mesh(self):
        for phi_target, runs in ((0.05, ((5, 1.5), (10, 3.0), (10, 1.5), (20, 3.0))),
                                 (0.1, ((10, 3.0), (10, 1.5)))):
            fibres = self.mat(phi=phi_target)
            phi = len(fibres) * math.pi * self.A ** 2 * 0.5e-3 / self.BOX ** 3
            davies = self.A ** 2 / (16 * phi ** 1.5 * (1 + 56 * phi ** 3))
            G = self.MU * 7.5e-3 / davies  # U_s about 7.5 mm/s: Re = 0.01
            k = {(cells, width): self.permeability(f"mat_{phi_target}_{cells}_{width}", fibres,
                                                   cells, width, G)
                 for cells, width in runs}
            print(f"mat (phi = {phi:.4f}), k/Davies - 1 by cell edge and kernel half-width: " +
                  ", ".join(f"{1 / c:.2f} mm, {w / c:.3f} mm: {v / davies - 1:+.3f}"
                            for (c, w), v in k.items()))
            for v in k.values():
                self.assertLess(abs(v / davies - 1), 0.30)
            # Neighbours in the list differ by a factor 2 in the cell edge or in the kernel.
            values = list(k.values())
            for x, y in zip(values, values[1:]):
                self.assertLess(abs(y / x - 1), 0.05)
        name = "mat_0.1_10_1.5"
        self.assertIn("read the flow averaged over a half-width",
                      (WORK / name / "log.fibreFoam").read_text())
        dilute = self.permeability("mat_dilute", fibres, 10, 1.5, G, mat_drag=False)
        print(f"dilute law (phi = {phi:.4f}): {dilute / davies - 1:+.3f}")
        self.assertNotIn("read the flow averaged", (WORK / "mat_dilute" / "log.fibreFoam").read_text())

    def test_along_the_plane_and_isotropic(self):
        """The planar mat with the flow along its plane against Drummond & Tahir's arrays averaged
        over the orientations, 2 / (1/k_par + 1/k_perp), and an isotropic 3-D mat against Jackson &
        James, at phi = 0.05 on the default kernel (1.5 cells of 0.1 mm); 30 %."""
        for isotropic, axis in ((False, 0), (True, 2)):
            fibres = self.mat(isotropic=isotropic)
            phi = len(fibres) * math.pi * self.A ** 2 * 0.5e-3 / self.BOX ** 3
            if isotropic:
                ref = self.A ** 2 * 3 * (-math.log(phi) - 0.931) / (20 * phi)
            else:
                par = (-math.log(phi) - 1.476 + 2 * phi - phi ** 2 / 2) / (4 * phi)
                perp = (-math.log(phi) - 1.476 + 2 * phi - 1.774 * phi ** 2 + 4.076 * phi ** 3) / (8 * phi)
                ref = self.A ** 2 * 2 / (1 / par + 1 / perp)
            k = self.permeability(f"mat_{'isotropic' if isotropic else 'along'}", fibres, 10, 1.5,
                                  self.MU * 7.5e-3 / ref, axis=axis)
            print(f"{'isotropic' if isotropic else 'planar, along'} mat (phi = {phi:.4f}): "
                  f"k/reference - 1 = {k / ref - 1:+.3f}")
            self.assertLess(abs(k / ref - 1), 0.30)


class JefferyOrbit(unittest.TestCase):
    """A rigid fibre (11 beads, p = 10) in the simple shear of a Couette flow (gamma = 10 1/s,
    one-way: the flow is the exact linear profile) tumbles with Jeffery's period
    T = 4 pi / (gamma sqrt(1 - lambda^2)) (tolerance < 5 %). The chain's lambda = A / (A + B) follows
    from its resistances: A = xi_n l sum s_k^2 of the segments at distances s_k from the centre,
    B = 11 * 8 pi mu a^3 of the beads' rotational drag (R1); Jeffery's equivalent aspect ratio is
    r_e = sqrt((1 + lambda) / (1 - lambda))."""

    def test_half_period(self):
        a, l, n, gamma, mu = 0.5e-3, 1e-3, 11, 10.0, 1.0
        beads = ", ".join(f'[0.015, 0.015, {(k - 5) * l!r}]' for k in range(n))
        dem = f"""[domain]
lo = [0, 0, -0.015]
hi = [0.03, 0.03, 0.015]
periodic = ["x", "y"]
{material("1000 kg/m^3", "10 MPa")}
[[fibres]]
material = "solid"
radius = "{a * 1e3} mm"
beads = [{beads}]
[output]
snapshot_every = "10 ms"
[[stages]]
type = "deposit"
fluid = "coupled"
rotational_drag = true
buoyancy = false
duration = "2 s"
min_duration = "2 s"
"""
        cyc, U = Patch("cyclic"), gamma * 0.015
        case = FoamCase(lo=(0.0, 0.0, -0.015), hi=(0.03, 0.03, 0.015), cells=(12, 12, 12),
                        patches={"xmin": cyc, "xmax": cyc, "ymin": cyc, "ymax": cyc,
                                 "zmin": Patch("wall", (-U, 0.0, 0.0)),
                                 "zmax": Patch("wall", (U, 0.0, 0.0))},
                        delta_t=0.01, end_time=2.0, rho=1000.0, nu=mu / 1000.0, dem_case=dem,
                        exchange=("velocity",), initial_velocity=lambda x, y, z: (gamma * z, 0.0, 0.0))
        d, r = run(case, "jeffery")
        self.assertEqual(r.returncode, 0, r.stderr)
        times, angles = [], []
        with h5py.File(d / "dem" / "deposit.h5", "r") as f:
            for name in sorted(f["snapshots"]):
                g = f["snapshots"][name]
                x = g["position"][()][np.argsort(g["global_id"][()])]
                e = x[-1] - x[0]
                times.append(g.attrs["time"])
                angles.append(math.atan2(e[2], e[0]))
        theta = np.unwrap(angles)
        turned = theta[0] - theta  # the fibre turns clockwise in the x-z plane
        k = int(np.argmax(turned >= math.pi))
        self.assertGreater(k, 0, "the fibre did not turn half a revolution")
        t_half = times[k - 1] + (math.pi - turned[k - 1]) / (turned[k] - turned[k - 1]) * (times[k] - times[k - 1])
        t_half -= times[0]
        xi_n = tirado(10.0)[1] * mu
        A = xi_n * l * sum(((k - 4.5) * l) ** 2 for k in range(n - 1))
        B = n * 8 * math.pi * mu * a ** 3
        lam = A / (A + B)
        expected = 2 * math.pi / (gamma * math.sqrt(1 - lam * lam))
        error = t_half / expected - 1
        print(f"Jeffery orbit: lambda {lam:.4f} (r_e {math.sqrt((1 + lam) / (1 - lam)):.3f}), "
              f"half period {t_half:.4f} s vs {expected:.4f} s: error {error:+.2e}")
        self.assertLess(abs(error), 0.05)


class ParallelRun(unittest.TestCase):
    """Two ranks (decomposePar, simple 1 x 1 x 2) give the serial result, and each rank's DEM is
    the same."""

    def test_two_ranks_match_serial(self):
        sphere = ('[[spheres]]\nmaterial = "solid"\nradius = "200 um"\n'
                  'positions = [["0.3 mm", "0.7 mm", "42 mm"], ["4 mm", "-3 mm", "39 mm"]]')
        case = closed_box(dem_scene(sphere, "20 ms"), 0.02)
        serial, r1 = run(case, "parallel_serial")
        parallel, r2 = run(case, "parallel_np2", processes=2)
        self.assertEqual(r1.returncode, 0, r1.stderr)
        self.assertEqual(r2.returncode, 0, r2.stderr)
        s, p = last_snapshot(serial / "dem"), last_snapshot(parallel / "dem")
        other = last_snapshot(parallel / "processor1" / "dem")
        np.testing.assert_array_equal(p["position"], other["position"])
        dv = np.abs(p["velocity"] - s["velocity"]).max() / np.abs(s["velocity"]).max()
        dx = np.abs(p["position"] - s["position"]).max() / 200e-6
        print(f"parallel vs serial: velocity {dv:.2e} relative, position {dx:.2e} radii")
        self.assertLess(dv, 1e-6)
        self.assertLess(dx, 1e-6)


class Exchange(unittest.TestCase):
    """What crosses is declared: one-way coupling leaves the fluid at rest; an unknown field or a
    fluid step above the Courant limit is refused with the reason."""

    sphere = '[[spheres]]\nmaterial = "solid"\nradius = "200 um"\npositions = [["0.3 mm", "0.7 mm", "42 mm"]]'

    def test_one_way_leaves_the_fluid_at_rest(self):
        d, r = run(closed_box(dem_scene(self.sphere, "5 ms"), 0.005, exchange=("velocity",)),
                   "one_way")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("internalField   uniform (0 0 0)", (d / "0.005" / "U").read_text())
        d, r = run(closed_box(dem_scene(self.sphere, "5 ms"), 0.005), "two_way")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue("internalField   nonuniform" in (d / "0.005" / "U").read_text())

    def test_unknown_field_is_refused(self):
        _, r = run(closed_box(dem_scene(self.sphere, "5 ms"), 0.005,
                              exchange=("velocity", "heat")), "bad_exchange")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("exchange: unknown field 'heat'", r.stderr)

    def test_path_with_a_space_is_refused(self):
        d = WORK / "with space"
        subprocess.run(["rm", "-rf", str(d)], check=True)
        closed_box(dem_scene(self.sphere, "5 ms"), 0.005).write(d)
        r = subprocess.run([FIBRENET, "run", str(d)], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("cannot run a case whose path contains a space", r.stderr)
        self.assertFalse((d / "constant" / "polyMesh").exists())

    def test_courant_limit_at_start(self):
        case = closed_box(dem_scene(self.sphere, "5 ms"), 0.01, delta_t=0.01)
        case.patches = dict(case.patches, zmax=Patch("inlet", (0.0, 0.0, -1.0)),
                            zmin=Patch("outlet"))
        _, r = run(case, "courant")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("Courant number at start", r.stderr)


class DryFormingCase(unittest.TestCase):
    """cases/dry_forming runs its whole chain (coupled deposit, then press, bond, ZD compression,
    tension), forms a mat on the wire whose pressure drop grows as it forms, and its network
    hands over to the DEM-only stages (`fibrenet run dem.toml --from press`). The copy's dem.toml
    extends the case's (which extends cases/demo by a path relative to it): fibreFoam reads the
    chain of bases."""

    def test_chain_and_hand_off(self):
        src = Path(__file__).resolve().parents[2] / "cases" / "dry_forming"
        d = WORK / "dry_forming"
        subprocess.run(["rm", "-rf", str(d)], check=True)
        shutil.copytree(src, d, ignore=shutil.ignore_patterns("dem", "log.*", "[0-9].*", "0.*",
                                                              "postProcessing", "polyMesh"))
        (d / "dem.toml").write_text(f'base = "{src / "dem.toml"}"\n')
        r = subprocess.run([FIBRENET, "run", str(d)], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        for stage in ("generate", "deposit", "press", "bond", "zd_compression", "tensile"):
            self.assertTrue((d / "dem" / f"{stage}.h5").exists(), stage)
        with h5py.File(d / "dem" / "deposit.h5", "r") as f:
            st = dict(f["structure"].attrs)
        self.assertLess(st["thickness"], 0.25e-3)  # settled from the 0.05-0.3 mm slab
        # The 19 fibres touch: 9 fibre pairs in contact (0.95 per fibre) with the default Coulomb
        # law, 12 with tangential = "liggghts"; a sample this small scatters by that much.
        self.assertGreater(st["contacts_per_fibre"], 0.5)
        drop = np.loadtxt(d / "postProcessing" / "pressureDrop" / "0" / "surfaceFieldValue.dat")
        early, late = drop[len(drop) // 10:len(drop) // 5, 1].min(), drop[-1, 1]
        print(f"dry forming: mat {st['thickness'] * 1e6:.0f} um, {st['density']:.0f} kg/m^3, "
              f"{st['contacts_per_fibre']:.1f} contacts per fibre; pressure drop "
              f"{early * 1.2:.3g} -> {late * 1.2:.3g} Pa")
        self.assertGreater(late, early)
        again = subprocess.run([FIBRENET, "run", str(d / "dem.toml"), "--from", "press",
                                "--output", str(d / "dem")], capture_output=True, text=True)
        self.assertEqual(again.returncode, 0, again.stderr)


if __name__ == "__main__":
    unittest.main()
