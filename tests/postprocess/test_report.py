"""report() on synthetic stage files: PNGs per stage, index.html and report.md."""
import re
import subprocess
import tempfile
import unittest
from pathlib import Path

import h5py
import numpy as np

from fibrenet_post import creping
from fibrenet_post.report import report
from fibrenet_post.stagefile import REQUIRED_ATTRIBUTES, run_stages
from tests.postprocess import synthetic

ROOT = Path(__file__).resolve().parents[2]


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.run_dir = synthetic.write_run(Path(cls.dir.name) / "run")
        cls.index = report(cls.run_dir)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_stage_files_in_chain_order(self):
        stages = run_stages(self.run_dir)
        self.assertEqual([s.name for s in stages], ["generate", "deposit", "zd", "tensile"])
        self.assertEqual([s.kind for s in stages], [None, None, "zd_compression", "tensile"])
        self.assertEqual(stages[1].structure["orientation"].shape, (2, 2))
        self.assertEqual(len(stages[1].last_snapshot().radius), 1200)

    def test_report(self):
        out = self.run_dir / "report"
        self.assertEqual(self.index, out / "index.html")
        md = (out / "report.md").read_text()
        html = self.index.read_text()
        expected = [f"{s}_{k}.png" for s in ("generate", "deposit") for k in
                    ("top_height", "top_fibre", "section", "timeseries")]
        expected += [f"zd_{k}.png" for k in ("stress_density", "energy", "transition", "clusters")]
        expected += ["tensile_stress_strain.png", "tensile_energy.png"]
        for name in expected:
            self.assertTrue((out / name).stat().st_size > 1000, name)
            self.assertIn(f'src="{name}"', html)
            self.assertIn(f"({name})", md)
        self.assertFalse(any("checkpoint" in p.name for p in out.iterdir()))
        # /structure: the 4 orientation values as the 2×2 tensor, the anisotropy attribute
        self.assertEqual(md.count("| orientation a_xx, a_xy, a_yy | 0.600, 0.050, 0.400 |"), 2)
        self.assertEqual(md.count("| anisotropy (major/minor eigenvalue) | 1.576 |"), 2)
        self.assertEqual(md.count("| mean fibre length [mm] | 0.78 |"), 2)
        # the deposit's pressure drop (/curve attribute), alone and per basis weight
        self.assertEqual(md.count("| pressure drop across the fibres [Pa] | 282.6 |"), 1)
        self.assertEqual(md.count("| pressure drop per basis weight [Pa per g/m²] | 14.13 |"), 1)
        self.assertNotIn("Warning", md)
        # the ZD fit (truth n = 2.67, 2 % noise) and the cluster figures are in the tables
        n = float(re.search(r"\| n \| ([\d.]+) ± ([\d.]+) \|", md).group(1))
        self.assertAlmostEqual(n, 2.67, delta=0.05)
        self.assertIn("| bridging / clusters | 0.28 | 0.28 |", md)
        self.assertIn("| modulus E [MPa] | 100 |", md)

    def test_minimal_files(self):
        # /curve with only the required columns (and the tensile stage's figures), no parameters,
        # no snapshots; a curve that lacks stress; a tensile curve without the stage's figures (a
        # file of an earlier layout); a file with nothing at all; a file that is not HDF5.
        d = Path(self.dir.name) / "minimal"
        d.mkdir()
        zd, _ = synthetic.zd_curve()
        tension, figures = synthetic.tensile_curve()
        figures = {k: figures[k] for k in REQUIRED_ATTRIBUTES["tensile"]}
        synthetic.write_stage(d / "a.h5", curve=({k: zd[k] for k in ("strain", "density", "stress")}, {}))
        synthetic.write_stage(d / "b.h5", curve=({k: tension[k] for k in ("strain", "stress")}, figures))
        synthetic.write_stage(d / "c.h5", curve=({"strain": tension["strain"]}, figures))
        synthetic.write_stage(d / "f.h5", curve=({k: tension[k] for k in ("strain", "stress")}, {}))
        synthetic.write_stage(d / "d.h5")
        (d / "e.h5").write_bytes(b"not HDF5")
        with self.assertWarnsRegex(UserWarning, "e.h5: not readable"):
            md = (report(d).parent / "report.md").read_text()
        self.assertIn("a: ZD compression", md)
        self.assertIn("b: tension", md)
        self.assertIn("/curve lacks stress: not analysed", md)
        self.assertIn("/curve lacks attribute modulus, attribute intercept, attribute fit_strain, ", md)

    def test_crepe_stage(self):
        # the crepe stage's figures, its broken-bond curve, the side view coloured by the speed
        # relative to the Yankee (a bead moving with the surface is at rest relative to it) and,
        # with more than two snapshots, the animation of them
        d = Path(self.dir.name) / "crepe"
        d.mkdir()
        t = np.linspace(0, 4e-4, 50)
        curve = {"time": t, "time_since_impact": t, "fibre_bonds_broken": t / 1.25e-3,
                 "adhesives_broken": t / 4e-4, "blade_force_x": np.ones_like(t)}
        attrs = {"machine_speed": 33.3, "reel_speed": 26.7, "crepe_frequency": 2500.0,
                 "crepe_amplitude": 5e-5, "fragments": 3.0, "dust_mass": 2e-9}
        net = synthetic.network(fibres=4, beads=10)
        net["velocity"][:] = [33.3, 0, 0]
        net["velocity"][0] = [33.3, 0, 3.0]
        text = synthetic.parameters([("crepe", "crepe")])
        later = {**net, "position": net["position"] + [1e-4, 0, 0]}
        synthetic.write_stage(d / "crepe.h5", text, [net, later, later], curve=(curve, attrs))
        stage = run_stages(d)[0]
        self.assertEqual(stage.kind, "crepe")
        speed = creping.relative_speed(stage.last_snapshot(), 33.3)
        self.assertAlmostEqual(speed[0], 3.0)
        self.assertEqual(float(np.max(speed[1:])), 0.0)
        md = (report(d).parent / "report.md").read_text()
        self.assertIn("crepe: creping", md)
        self.assertIn("| crepe frequency [1/cm] | 25 |", md)
        self.assertIn("| dust (≤ 0.4 mm) [µg] | 2 |", md)
        self.assertIn("32.0 % of the fibre–fibre bonds and 100.0 % of the adhesive bonds", md)
        for name in ("crepe_broken.png", "crepe_side.png", "crepe_impact.gif"):
            self.assertTrue((d / "report" / name).stat().st_size > 1000, name)

    def test_unknown_layout_is_reported(self):
        # an orientation of another shape, a non-scalar figure and a snapshot whose linked file
        # is missing are warned about and named in the report, not silently dropped
        d = Path(self.dir.name) / "unknown"
        d.mkdir()
        data, attrs = synthetic.structure()
        data["orientation"] = data["orientation"].reshape(2, 2)
        attrs["thickness"] = [1e-4, 2e-4]
        synthetic.write_stage(d / "deposit.h5", structure=(data, attrs))
        with h5py.File(d / "deposit.h5", "a") as f:
            f["snapshots/000000"] = h5py.ExternalLink("deposit.snapshots/000000.h5", "/")
        with self.assertWarnsRegex(UserWarning, "orientation has shape"):
            md = (report(d).parent / "report.md").read_text()
        self.assertIn("Warning: /structure/orientation has shape (2, 2), not the 4 values", md)
        self.assertIn("Warning: /structure attribute thickness is not a number (shape (2,))", md)
        self.assertIn("Warning: /snapshots/000000: its file deposit.snapshots/000000.h5 is missing", md)
        self.assertNotIn("orientation a_xx", md)
        self.assertIn("| basis weight [g/m²] | 20 |", md)

    def test_command_line(self):
        d = Path(self.dir.name) / "cli"
        d.mkdir()
        synthetic.write_stage(d / "tensile.h5", curve=synthetic.tensile_curve())
        done = subprocess.run(["/usr/bin/python3", str(ROOT / "postprocess" / "report.py"), str(d)],
                              capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout.strip(), str(d / "report" / "index.html"))
        self.assertTrue((d / "report" / "tensile_stress_strain.png").exists())


if __name__ == "__main__":
    unittest.main()
