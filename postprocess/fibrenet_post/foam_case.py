"""Writes a fibreFoam case directory (docs/coupling.md, "Setting up a case"): a uniform box mesh
(blockMeshDict), the fluid's initial and boundary conditions, PISO controls and
constant/couplingProperties naming the DEM case file. The validation tests make their cases with
it; cases/ holds cases written by hand in the same layout."""
from dataclasses import dataclass, field
from pathlib import Path

HEADER = """FoamFile
{{
    version 2.0;
    format ascii;
    class {cls};
    object {obj};
}}
"""

# The patch sides of a box, with the blockMesh faces of hex (0 1 2 3 4 5 6 7).
SIDES = {
    "xmin": "(0 4 7 3)", "xmax": "(1 2 6 5)",
    "ymin": "(0 1 5 4)", "ymax": "(3 7 6 2)",
    "zmin": "(0 3 2 1)", "zmax": "(4 5 6 7)",
}


@dataclass
class Patch:
    """A side of the box: 'wall' (no slip, or moving with `velocity`), 'inlet' (fixed velocity),
    'outlet' (fixed pressure 0) or 'cyclic' (paired with the opposite side)."""
    kind: str
    velocity: tuple = (0.0, 0.0, 0.0)


@dataclass
class FoamCase:
    lo: tuple                       # [m]
    hi: tuple                       # [m]
    cells: tuple                    # per axis
    patches: dict                   # side name -> Patch (all six sides)
    delta_t: float                  # [s], the fluid step
    end_time: float                 # [s]
    rho: float                      # [kg/m^3]
    nu: float                       # [m^2/s]
    dem_case: str                   # the DEM case file's text (written as dem.toml)
    exchange: tuple = ("velocity", "momentum", "voidfraction")
    initial_velocity: object = (0.0, 0.0, 0.0)  # a vector, or a function of the cell centre
    write_interval: float = 0.0     # [s]; 0: only the end
    extra_coupling: dict = field(default_factory=dict)
    pressure_probe: str = ""        # a side whose mean pressure is logged (postProcessing/)

    def write(self, directory):
        d = Path(directory)
        for sub in ("system", "constant", "0"):
            (d / sub).mkdir(parents=True, exist_ok=True)
        (d / "dem.toml").write_text(self.dem_case)
        put = lambda rel, cls, obj, body: (d / rel).write_text(HEADER.format(cls=cls, obj=obj) + body)
        put("system/blockMeshDict", "dictionary", "blockMeshDict", self._block_mesh())
        put("system/controlDict", "dictionary", "controlDict", self._control())
        put("system/fvSchemes", "dictionary", "fvSchemes", FV_SCHEMES)
        put("system/fvSolution", "dictionary", "fvSolution", FV_SOLUTION)
        put("system/decomposeParDict", "dictionary", "decomposeParDict", DECOMPOSE)
        put("constant/couplingProperties", "dictionary", "couplingProperties", self._coupling())
        put("0/U", "volVectorField", "U", self._field("[0 1 -1 0 0 0 0]", vector=True))
        put("0/p", "volScalarField", "p", self._field("[0 2 -2 0 0 0 0]", vector=False))
        return d

    def _block_mesh(self):
        (x0, y0, z0), (x1, y1, z1) = self.lo, self.hi
        pts = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
               (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
        verts = "\n".join(f"    ({x!r} {y!r} {z!r})" for x, y, z in pts)
        nx, ny, nz = self.cells
        patches = []
        for side, p in self.patches.items():
            if p.kind == "cyclic":
                other = side[0] + ("max" if side.endswith("min") else "min")
                patches.append(f"    {side} {{ type cyclic; neighbourPatch {other}; "
                               f"faces ({SIDES[side]}); }}")
            else:
                kind = "wall" if p.kind == "wall" else "patch"
                patches.append(f"    {side} {{ type {kind}; faces ({SIDES[side]}); }}")
        return (f"scale 1;\nvertices\n(\n{verts}\n);\n"
                f"blocks\n(\n    hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz}) simpleGrading (1 1 1)\n);\n"
                f"edges ();\nboundary\n(\n" + "\n".join(patches) + "\n);\nmergePatchPairs ();\n")

    def _control(self):
        write = self.write_interval or self.end_time
        return (f"application fibreFoam;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\n"
                f"endTime {self.end_time!r};\ndeltaT {self.delta_t!r};\n"
                f"writeControl adjustableRunTime;\nwriteInterval {write!r};\npurgeWrite 0;\n"
                f"writeFormat ascii;\nwritePrecision 10;\nwriteCompression off;\n"
                f"timeFormat general;\ntimePrecision 8;\nrunTimeModifiable false;\n"
                + (PRESSURE_PROBE.format(side=self.pressure_probe) if self.pressure_probe else ""))

    def _coupling(self):
        extra = "".join(f"{k} {v};\n" for k, v in self.extra_coupling.items())
        return (f'demCase "dem.toml";\ndemOutput "dem";\nrho {self.rho!r};\nnu {self.nu!r};\n'
                f"exchange ({' '.join(self.exchange)});\n" + extra)

    def _cell_values(self, f):
        """A nonuniform internal field of f(cell centre), in blockMesh's order (x fastest)."""
        n = self.cells
        h = [(self.hi[a] - self.lo[a]) / n[a] for a in range(3)]
        rows = []
        for k in range(n[2]):
            for j in range(n[1]):
                for i in range(n[0]):
                    c = [self.lo[a] + (idx + 0.5) * h[a] for a, idx in enumerate((i, j, k))]
                    rows.append("({!r} {!r} {!r})".format(*f(*c)))
        return f"nonuniform List<vector> {len(rows)}\n(\n" + "\n".join(rows) + "\n)"

    def _field(self, dims, vector):
        fmt = (lambda v: f"uniform ({v[0]!r} {v[1]!r} {v[2]!r})") if vector else \
              (lambda v: "uniform 0")
        zero = (0.0, 0.0, 0.0)
        bcs = []
        for side, p in self.patches.items():
            if p.kind == "cyclic":
                bc = "type cyclic;"
            elif vector:
                bc = ("type zeroGradient;" if p.kind == "outlet" else
                      f"type fixedValue; value {fmt(p.velocity)};")
            else:
                bc = "type fixedValue; value uniform 0;" if p.kind == "outlet" else \
                     "type zeroGradient;"
            bcs.append(f"    {side} {{ {bc} }}")
        if vector and callable(self.initial_velocity):
            internal = self._cell_values(self.initial_velocity)
        else:
            internal = fmt(self.initial_velocity) if vector else fmt(zero)
        return (f"dimensions {dims};\ninternalField {internal};\n"
                f"boundaryField\n{{\n" + "\n".join(bcs) + "\n}\n")


# The area-averaged kinematic pressure of a side, every fluid step: with p = 0 at the outlet it is
# the pressure drop across the forming mat and the wire, divided by the fluid density.
PRESSURE_PROBE = """functions
{{
    pressureDrop
    {{
        type surfaceFieldValue;
        libs ("libfieldFunctionObjects.so");
        regionType patch;
        name {side};
        operation areaAverage;
        fields (p);
        writeFields false;
        writeControl timeStep;
        writeInterval 1;
    }}
}}
"""

FV_SCHEMES = """ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    default none;
    div(phi,U) Gauss limitedLinearV 1;
    div(((nu*voidfraction)*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
"""

FV_SOLUTION = """solvers
{
    p { solver PCG; preconditioner DIC; tolerance 1e-10; relTol 0.01; }
    pFinal { $p; relTol 0; }
    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-10; relTol 0; }
}
PISO
{
    momentumPredictor yes;
    nCorrectors 2;
    nNonOrthogonalCorrectors 0;
    pRefCell 0;
    pRefValue 0;
}
"""

DECOMPOSE = """numberOfSubdomains 2;
method simple;
coeffs { n (1 1 2); }
"""
