"""Every <stage>.xdmf of the tiny real runs (tests/output/tiny_chain.py: a chain, and loose
spheres, whose snapshots have no bonds) opened with ParaView's own
readers, XDMFReader and Xdmf3ReaderT (pvbatch, off screen: tests/output/paraview_read.py), at
each time step against the snapshot file it names (h5py): the time, the points (beads) and their
coordinates, the cells (a two-point polyline per bond, or a vertex per bead without bonds) and
the point-data arrays radius, fibre and velocity with their sizes and values. Skipped without
fibrenet or pvbatch (Debian's paraview and python3-paraview)."""
import json
import shutil
import subprocess
import tempfile
import unittest
from pathlib import Path

import h5py
import numpy as np

from tests.output.tiny_chain import HAVE_FIBRENET, ROOT, STAGES, WHY_NOT, run_chain, run_spheres

PVBATCH = shutil.which("pvbatch")
READERS = ("XDMFReader", "Xdmf3ReaderT")
ARRAYS = {"radius": 1, "fibre": 1, "velocity": 3}  # the point data of the XDMF file, components


@unittest.skipUnless(HAVE_FIBRENET, WHY_NOT)
@unittest.skipUnless(PVBATCH, "no pvbatch: install Debian's paraview and python3-paraview (make deps)")
class ParaView(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        root = Path(cls.dir.name)
        _, chain, _ = run_chain(root)
        cls.files = [chain / f"{stage}.xdmf" for stage in STAGES] + [run_spheres(root) / "dynamics.xdmf"]
        out = root / "paraview.json"
        done = subprocess.run([PVBATCH, "--force-offscreen-rendering",
                               str(ROOT / "tests" / "output" / "paraview_read.py"), str(out),
                               *map(str, cls.files)],
                              capture_output=True, text=True, timeout=600)
        if done.returncode != 0:
            raise AssertionError(f"pvbatch failed (exit {done.returncode}):\n{done.stderr[-3000:]}")
        cls.read = json.loads(out.read_text())

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_every_snapshot_reads_as_written(self):
        for xdmf in self.files:
            snapshots = sorted(xdmf.with_suffix(".snapshots").glob("*.h5"))
            for reader in READERS:
                got = self.read[str(xdmf)][reader]
                self.assertNotIn("error", got, f"{xdmf}, {reader}")
                steps = got["steps"]
                self.assertEqual(len(steps), len(snapshots), f"{xdmf}, {reader}: time steps")
                for step, path in zip(steps, snapshots):
                    with self.subTest(file=xdmf.name, reader=reader, snapshot=path.name):
                        self.check(step, path)

    def check(self, step: dict, path: Path) -> None:
        with h5py.File(path, "r") as f:
            x = f["position"][()]
            bonds = len(f["bonds/pairs"])
            self.assertAlmostEqual(step["time"], float(f.attrs["time"]), delta=1e-12 * max(1.0, step["time"]))
            self.assertEqual(step["points"], len(x))
            self.assertEqual(step["cells"], bonds if bonds else len(x))
            self.assertEqual(step["points_per_cell"], [2] if bonds else [1])
            self.assertAlmostEqual(step["coordinate_sum"] / x.sum(), 1.0, places=9)
            self.assertEqual(sorted(step["arrays"]), sorted(ARRAYS))
            for name, components in ARRAYS.items():
                tuples, comps, total = step["arrays"][name]
                self.assertEqual((tuples, comps), (len(x), components), name)
                expected = float(np.sum(f[name][()]))
                self.assertAlmostEqual(total, expected, delta=1e-9 * max(abs(expected), 1e-30), msg=name)


if __name__ == "__main__":
    unittest.main()
