"""report.py and sweep.py on what fibrenet really writes: the tiny chain of tests/output/tiny_chain.py
(generate → deposit → emboss → bond → zd_compression → tensile), then the report of its output
and a sweep of the bond strength factor restarted from its checkpoints, as cases/sweep_tensile
does (skipped when fibrenet is not built). About a minute on two cores."""
import csv
import math
import re
import shlex
import tempfile
import unittest
from pathlib import Path

import h5py
import numpy as np

from fibrenet_post.page import number
from tests.output.tiny_chain import FIBRENET, HAVE_FIBRENET, ROOT, STAGES, WHY_NOT, run, run_chain

FORMING = ("generate", "deposit", "emboss", "bond")  # the stages that write /structure


def sections(md: str) -> dict[str, str]:
    """The report's sections by title ('## title')."""
    return {part.split("\n", 1)[0]: part.split("\n", 1)[1] if "\n" in part else ""
            for part in md.split("\n## ")[1:]}


@unittest.skipUnless(HAVE_FIBRENET, WHY_NOT)
class RealOutputTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.root = Path(cls.dir.name)
        cls.case, cls.run_dir, cls.chain = run_chain(cls.root)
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
        self.assertEqual(sorted(last), sorted(STAGES))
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
        # the tension table shows the figures the stage wrote
        with h5py.File(self.run_dir / "tensile.h5", "r") as f:
            figures = dict(f["curve"].attrs)
        tension = self.sections["tensile: tension"]
        self.assertIn(f"| modulus E [MPa] | {number(figures['modulus'] * 1e-6)} |", tension)
        self.assertIn(f"| strength σ_c [kPa] | {number(figures['strength'] * 1e-3)} |", tension)
        self.assertIn(f"over strain ≤ {figures['fit_strain']:.4g}", tension)

    def test_sweep_from_the_run(self):
        # as cases/sweep_tensile: the bond strength factor τ_b swept from the bond stage on, the
        # network formed once (the base run's emboss checkpoint)
        out = self.root / "sweep"
        key = "stages.bond.strength_scale"
        done = run(["/usr/bin/python3", str(ROOT / "postprocess" / "sweep.py"), str(self.case),
                    "--set", f"{key}=0.5,1,2", "--from", "bond", "--base", str(self.run_dir),
                    "--out", str(out), "--jobs", "2", "--fibrenet", shlex.quote(str(FIBRENET))],
                   self.root, "sweep.py")
        self.assertEqual(done.stdout.strip().splitlines()[-1], str(out / "sweep.md"))
        with open(out / "sweep.csv") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([(r["run"], r[key], r["stage"]) for r in rows],
                         [(t, t, s) for t in ("0.5", "1", "2") for s in ("zd_compression", "tensile")])
        for r in rows:
            with h5py.File(out / r["run"] / f"{r['stage']}.h5", "r") as f:
                figures, stress = dict(f["curve"].attrs), f["curve/stress"][()]
            if r["kind"] == "zd_compression":
                self.assertEqual(float(r["max_stress"]), float(np.max(stress)))
                self.assertGreater(float(r["max_stress"]), 0, r)
                self.assertAlmostEqual(float(r["transverse_modulus"]), 1.1e9)
            else:  # the figures the stage wrote
                self.assertEqual(float(r["bond_strength_scale"]), float(r[key]))
                for column, attribute in (("modulus", "modulus"), ("strength", "strength"),
                                          ("elastic_strain", "elastic_strain_at_failure")):
                    self.assertEqual(float(r[column]), figures[attribute], (r["run"], column))
                self.assertTrue(math.isfinite(float(r["modulus"])) and float(r["modulus"]) > 0, r)
        # the run at τ_b = 1 is the base run again, from its emboss checkpoint
        with h5py.File(self.run_dir / "zd_compression.h5", "r") as f:
            base = float(np.max(f["curve/stress"][()]))
        self.assertEqual(float(rows[2]["max_stress"]), base)
        md = (out / "sweep.md").read_text()
        self.assertEqual(md.count("zd_compression: ok; tensile: ok"), 3, md)
        html = (out / "sweep.html").read_text()
        images = re.findall(r"!\[[^]]*\]\(([^)]+)\)", md)
        self.assertEqual(images, ["zd_compression_stress_density.png", "tensile_strain_parts.png",
                                  "tensile_envelope.png", "tensile_energy_at_peak.png"])
        for name in images:
            self.assertGreater((out / name).stat().st_size, 1000, name)
            self.assertIn(f'src="{name}"', html)
        self.assertIn("σ_c ∝ τ_b^l at ρ = ", md)  # one network, three bond strengths


if __name__ == "__main__":
    unittest.main()
