"""report.py and sweep.py on what fibrenet really writes (issue 14, item 3): a tiny chain
generate → deposit → bond → zd_compression → tensile run by the fibrenet program (FIBRENET, by
default build/dem/fibrenet; skipped when it is not built), then the report of its output and a
two-point sweep of a stage key restarted from its checkpoints. About 20 s on two cores."""
import csv
import math
import os
import re
import shlex
import subprocess
import tempfile
import unittest
from pathlib import Path

import h5py
import numpy as np

from fibrenet_post.page import number

ROOT = Path(__file__).resolve().parents[2]
FIBRENET = Path(os.environ.get("FIBRENET", ROOT / "build" / "dem" / "fibrenet"))
FORMING = ("generate", "deposit", "bond")  # the stages that write /structure
# Ten 0.4 mm fibres in a 0.6 mm box (210 beads), a short deposit, bonding, and mass-scaled tests.
CASE = """
[domain]
lo = [0, 0, "-0.05 mm"]
hi = ["0.6 mm", "0.6 mm", "0.4 mm"]
periodic = ["x", "y"]

[materials.pulp]
youngs_modulus = "30 GPa"
transverse_modulus = "1.1 GPa"
friction = 0.3

[[walls]]
name = "wire"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "pulp"

[contact]
model = "linear"

[integration]
global_damping = "5000 1/s"

[[stages]]
type = "generate"
steps = 1
fibre_count = 10
slab_bottom = "0.01 mm"
slab_top = "0.08 mm"
seed = 3
[[stages.furnish]]
material = "pulp"
width = "20 um"
length = "0.4 mm"
shape_factor = 0.9

[[stages]]
type = "deposit"
duration = "20 us"
fluid_velocity = [0, 0, "-5 m/s"]

[[stages]]
type = "bond"
steps = 500
criterion = "gap"
gap = "5 um"
youngs_modulus = "10 GPa"

[[stages]]
type = "zd_compression"
duration = "1 ms"
strain_rate = "1000 1/s"
max_strain = 0.5
record_strain = 0.01
mass_scaling = 100

[[stages]]
type = "tensile"
duration = "1 ms"
strain_rate = "100 1/s"
max_strain = 0.01
record_strain = 2e-4
mass_scaling = 100
"""


def run(command: list[str], cwd: Path, what: str) -> subprocess.CompletedProcess:
    done = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=300)
    if done.returncode != 0:
        raise AssertionError(f"{what} failed (exit {done.returncode}):\n{done.stdout[-3000:]}\n"
                             f"{done.stderr[-3000:]}")
    return done


def sections(md: str) -> dict[str, str]:
    """The report's sections by title ('## title')."""
    return {part.split("\n", 1)[0]: part.split("\n", 1)[1] if "\n" in part else ""
            for part in md.split("\n## ")[1:]}


@unittest.skipUnless(FIBRENET.is_file() and os.access(FIBRENET, os.X_OK),
                     f"no fibrenet program at {FIBRENET}: build it (make), or set FIBRENET")
class RealOutputTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.root = Path(cls.dir.name)
        cls.case = cls.root / "case.toml"
        cls.case.write_text(CASE)
        cls.run_dir = cls.root / "run"
        cls.chain = run([str(FIBRENET), "run", str(cls.case), "--output", str(cls.run_dir)], cls.root,
                        "fibrenet run")
        # the report from another directory: the snapshot links resolve beside the stage file
        cls.report = run(["/usr/bin/python3", str(ROOT / "postprocess" / "report.py"), str(cls.run_dir)],
                         cls.root, "report.py")
        cls.out = cls.run_dir / "report"
        cls.md = (cls.out / "report.md").read_text()
        cls.html = (cls.out / "index.html").read_text()
        cls.sections = sections(cls.md)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_every_stage_ends_its_progress_at_100_percent(self):
        # zd_compression and tensile end by their own criterion, before their duration
        last = {}
        for line in self.chain.stderr.splitlines():
            words = line.split()
            if len(words) > 2 and words[0] == "fibrenet:" and words[2] == "step":  # progress
                last[words[1]] = line
        self.assertEqual(sorted(last), sorted(["generate", "deposit", "bond", "zd_compression",
                                               "tensile"]))
        for stage, line in last.items():
            self.assertIn("(100%)", line, stage)
            self.assertIn("done in", line, stage)

    def test_snapshots_are_linked_files(self):
        # the layout the readers must follow: /snapshots/NNNNNN → <stage>.snapshots/NNNNNN.h5
        for stage in FORMING:
            with h5py.File(self.run_dir / f"{stage}.h5", "r") as f:
                names = sorted(f["snapshots"])
                self.assertTrue(names, stage)
                link = f["snapshots"].get(names[-1], getlink=True)
                self.assertIsInstance(link, h5py.ExternalLink, stage)
                self.assertEqual(link.filename, f"{stage}.snapshots/{names[-1]}.h5")
                step = int(f["snapshots"][names[-1]].attrs["step"])
                beads = int(f["structure"].attrs["beads"])
            self.assertRegex(self.sections[f"{stage}: structure"],
                             rf"Last snapshot: t = \S+ s, step {step}, {beads} beads\.")

    def test_report_shows_the_structure_as_written(self):
        for stage in FORMING:
            with h5py.File(self.run_dir / f"{stage}.h5", "r") as f:
                a = f["structure/orientation"][()]
                attrs = dict(f["structure"].attrs)
            self.assertEqual(a.shape, (4,), "OutputFile::write_structure writes a_xx, a_xy, a_yx, a_yy")
            self.assertEqual(a[1], a[2])
            w = np.linalg.eigvalsh(a.reshape(2, 2))
            self.assertAlmostEqual(attrs["anisotropy"], w[1] / w[0], places=9)
            text = self.sections[f"{stage}: structure"]
            self.assertIn(f"| orientation a_xx, a_xy, a_yy | {a[0]:.3f}, {a[1]:.3f}, {a[3]:.3f} |", text)
            self.assertIn(f"| anisotropy (major/minor eigenvalue) | {number(attrs['anisotropy'])} |", text)
            for key, label, scale in (("basis_weight", "basis weight [g/m²]", 1e3),
                                      ("thickness", "thickness [µm]", 1e6), ("fibres", "fibres", 1),
                                      ("bonds_per_fibre", "bonds per fibre", 1)):
                self.assertIn(f"| {label} | {number(attrs[key] * scale)} |", text)
        self.assertNotIn("Warning", self.md)
        self.assertNotIn("Warning", self.report.stderr)

    def test_report_has_every_promised_section_and_plot(self):
        analysis = {"zd_compression": ("ZD compression", ["stress_density", "energy", "transition", "clusters"]),
                    "tensile": ("tension", ["stress_strain", "energy"])}
        expected = {}
        for stage in FORMING + tuple(analysis):
            expected[f"{stage}: structure"] = [f"{stage}_{k}.png" for k in ("top_height", "top_fibre", "section")]
            expected[f"{stage}: energies over time"] = [f"{stage}_timeseries.png"]
            if stage in analysis:
                title, plots = analysis[stage]
                expected[f"{stage}: {title}"] = [f"{stage}_{k}.png" for k in plots]
        self.assertEqual(list(self.sections), list(expected))
        for title, images in expected.items():
            self.assertEqual(re.findall(r"!\[[^]]*\]\(([^)]+)\)", self.sections[title]), images, title)
            for name in images:
                self.assertGreater((self.out / name).stat().st_size, 1000, name)
                self.assertIn(f'src="{name}"', self.html)
        self.assertEqual(sorted(p.name for p in self.out.glob("*.png")),
                         sorted(i for images in expected.values() for i in images))
        zd = self.sections["zd_compression: ZD compression"]
        self.assertTrue("| n |" in zd or "No power-law fit:" in zd, zd)
        self.assertIn("| contacts per fibre |", zd)
        tension = self.sections["tensile: tension"]
        modulus = re.search(r"\| modulus E \[MPa\] \| (\S+) \| (\S+) \|", tension).groups()
        self.assertEqual(modulus[0], modulus[1])  # Python's fit and the stage's own value

    def test_sweep_from_the_run(self):
        out = self.root / "sweep"
        done = run(["/usr/bin/python3", str(ROOT / "postprocess" / "sweep.py"), str(self.case),
                    "--set", "stages.zd_compression.strain_rate=1000,2000", "--from", "zd_compression",
                    "--base", str(self.run_dir), "--out", str(out), "--jobs", "1",
                    "--fibrenet", shlex.quote(str(FIBRENET))], self.root, "sweep.py")
        self.assertEqual(done.stdout.strip().splitlines()[-1], str(out / "sweep.md"))
        with open(out / "sweep.csv") as f:
            rows = list(csv.DictReader(f))
        key = "stages.zd_compression.strain_rate"
        self.assertEqual([(r["run"], r[key], r["stage"], r["kind"]) for r in rows],
                         [("1000", "1000", "zd_compression", "zd_compression"),
                          ("1000", "1000", "tensile", "tensile"),
                          ("2000", "2000", "zd_compression", "zd_compression"),
                          ("2000", "2000", "tensile", "tensile")])
        for r in rows:
            if r["kind"] == "zd_compression":
                self.assertGreater(float(r["max_stress"]), 0, r)
                self.assertAlmostEqual(float(r["transverse_modulus"]), 1.1e9)
            else:
                self.assertTrue(math.isfinite(float(r["modulus"])), r)
                self.assertAlmostEqual(float(r["modulus"]) / float(r["fibrenet_modulus"]), 1.0, places=9)
                self.assertAlmostEqual(float(r["strength"]) / float(r["fibrenet_strength"]), 1.0, places=9)
        # the run at 1000 1/s is the base run again, from its zd_compression checkpoint
        with h5py.File(self.run_dir / "zd_compression.h5", "r") as f:
            base = float(np.max(f["curve/stress"][()]))
        self.assertAlmostEqual(float(rows[0]["max_stress"]) / base, 1.0, places=9)
        md = (out / "sweep.md").read_text()
        self.assertEqual(md.count("zd_compression: ok; tensile: ok"), 2, md)


if __name__ == "__main__":
    unittest.main()
