"""Prints the fibreFoam mat-permeability table of docs/coupling.md ("Drag in a mat"): fixed
random mats of MatPermeability's kind (a = 10 um, 0.5 mm, periodic 1 mm cube, air at Re = 0.01)
at solid fractions 0.02, 0.05 and 0.1, planar with the flow across and along the plane and
isotropic, on several cells and kernel half-widths, k against Davies, Drummond & Tahir's arrays
averaged over the orientations, and Jackson & James. Not a test (about 3 minutes):

    /usr/bin/python3 -m tests.coupling.mat_permeability_table

FIBRENET_TEST_DIR sets where the cases run (build/tests/coupling by default)."""
import math
import sys

from tests.coupling.test_fibrefoam import MatPermeability

RUNS = ((5, 0.3), (10, 0.3), (10, 0.15), (20, 0.15), (20, 0.075), (40, 0.0375))  # cells, h [mm]


def reference(kind, phi, a):
    if kind == "across":  # Davies (1952)
        return a ** 2 / (16 * phi ** 1.5 * (1 + 56 * phi ** 3))
    if kind == "isotropic":  # Jackson & James (1986)
        return a ** 2 * 3 * (-math.log(phi) - 0.931) / (20 * phi)
    par = (-math.log(phi) - 1.476 + 2 * phi - phi ** 2 / 2) / (4 * phi)  # Drummond & Tahir (1984)
    perp = (-math.log(phi) - 1.476 + 2 * phi - 1.774 * phi ** 2 + 4.076 * phi ** 3) / (8 * phi)
    return a ** 2 * 2 / (1 / par + 1 / perp)


def main():
    m = MatPermeability()
    for kind in ("across", "along", "isotropic"):
        for target in (0.02, 0.05, 0.1):
            fibres = m.mat(phi=target, isotropic=kind == "isotropic")
            phi = len(fibres) * math.pi * m.A ** 2 * 0.5e-3 / m.BOX ** 3
            ref = reference(kind, phi, m.A)
            cells = RUNS if kind == "across" and target == 0.05 else RUNS[1:3] + RUNS[4:5]
            row = []
            for n, h in cells:
                k = m.permeability(f"table_{kind}_{target}_{n}_{h}", fibres, n, h * n,
                                   m.MU * 7.5e-3 / ref, axis=0 if kind == "along" else 2)
                row.append(f"{1 / n:.3g} mm, h {h} mm: {k / ref - 1:+.3f}")
            print(f"{kind}, phi = {phi:.4f}: " + "; ".join(row), flush=True)


if __name__ == "__main__":
    sys.exit(main())
