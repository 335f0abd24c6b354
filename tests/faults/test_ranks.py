"""`fibrenet run CASE --np 2` (docs/parallel.md): the chain of tests/cases/ranks_chain.toml on two
MPI ranks against one process, then with a deposit stage (the embedded flow's drag on ranks), and
an error on the ranks printed once with the results before it kept. Environment: FIBRENET (the
fibrenet program), FIBRENET_TEST_DIR."""
import os
import shutil
import subprocess
import unittest
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
FIBRENET = os.environ.get("FIBRENET", str(ROOT / "build/dem/fibrenet"))
WORK = Path(os.environ.get("FIBRENET_TEST_DIR", ROOT / "build/tests/faults/Ranks"))
CHAIN = ROOT / "tests/cases/ranks_chain.toml"


def run(case, out, *extra):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.run([FIBRENET, "run", str(case), "-o", str(out), *extra], env=env,
                          capture_output=True, text=True, timeout=600)


def series(out, name, stage="dynamics"):
    with h5py.File(out / f"{stage}.h5", "r") as f:
        return f["timeseries"][name][()]


def deposit_case():
    """The chain with a deposit in place of the dynamics stage: the fibres carried onto the wire by
    air at 20 m/s, with the mat's branch of the drag."""
    deposit = 'type = "deposit"\nfluid_velocity = [0, 0, "-20 m/s"]'
    text = CHAIN.read_text().replace('type = "dynamics"', deposit)
    case = WORK / "deposit.toml"
    case.write_text(text)
    return case


class Ranks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(WORK, ignore_errors=True)
        WORK.mkdir(parents=True)
        cls.one = run(CHAIN, WORK / "one")
        cls.two = run(CHAIN, WORK / "two", "--np", "2")

    def test_both_runs_end_well(self):
        for r in (self.one, self.two):
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        # One line at each stage's end (the lines between come every 2 s): rank 1 prints nothing.
        for r in (self.one, self.two):
            self.assertEqual(r.stderr.count("(100%)"), 2, r.stderr)
        for name in ("generate.h5", "dynamics.h5", "dynamics.checkpoint.h5", "resolved.toml"):
            self.assertTrue((WORK / "two" / name).exists(), name)
        # Rank 0 writes the files one process writes; rank 1 writes none.
        names = [sorted(p.name for p in (WORK / d).iterdir()) for d in ("one", "two")]
        self.assertEqual(names[0], names[1])

    def test_same_rows_as_one_process(self):
        # The same steps and times; the kinetic energy equal to round-off until the fibres pile
        # up on the wire (the first half: 1e-10 measured, tolerance 1e-8), then as two
        # realisations of one pile (at the end 7e-4 measured, tolerance 5 %).
        one, two = WORK / "one", WORK / "two"
        np.testing.assert_array_equal(series(one, "step"), series(two, "step"))
        np.testing.assert_array_equal(series(one, "time"), series(two, "time"))
        k1, k2 = series(one, "kinetic"), series(two, "kinetic")
        half = len(k1) // 2
        np.testing.assert_allclose(k2[:half], k1[:half], rtol=1e-8)
        self.assertLess(abs(k2[-1] - k1[-1]) / k1[-1], 0.05)
        self.assertGreater(series(one, "contact_normal").max(), 0)  # the fibres touch

    def test_a_deposit_on_ranks_gives_the_rows_and_pressure_drop_of_one_process(self):
        # As the dynamics stage: round-off over the first half (measured 3e-10 at most, tolerance
        # 1e-8), two realisations of one pile at the end; the pressure drop is the drag of the last
        # step summed over the ranks (measured 2e-5 apart, tolerance 2 %).
        case = deposit_case()
        one, two = run(case, WORK / "deposit_one"), run(case, WORK / "deposit_two", "--np", "2")
        for r in (one, two):
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        a, b = WORK / "deposit_one", WORK / "deposit_two"
        np.testing.assert_array_equal(series(a, "time", "deposit"), series(b, "time", "deposit"))
        k1, k2 = series(a, "kinetic", "deposit"), series(b, "kinetic", "deposit")
        half = len(k1) // 2
        np.testing.assert_allclose(k2[:half], k1[:half], rtol=1e-8)
        drops = []
        for out in (a, b):
            with h5py.File(out / "deposit.h5", "r") as f:
                drops.append(f["curve"].attrs["pressure_drop"])
        self.assertGreater(drops[0], 0)
        self.assertLess(abs(drops[1] - drops[0]) / drops[0], 0.02, drops)

    def test_an_error_on_the_ranks_is_printed_once_and_keeps_the_stages_before(self):
        # A press to a gap above the sheet: refused when the stage starts, on every rank.
        press = '\n[[stages]]\ntype = "press"\ntarget_thickness = "1 mm"\nduration = "10 us"\n'
        text = CHAIN.read_text() + press
        case = WORK / "press.toml"
        case.write_text(text)
        r = run(case, WORK / "press", "--np", "2")
        self.assertEqual(r.returncode, 1, r.stderr[-2000:])
        self.assertEqual(r.stderr.count("fibrenet: error:"), 1, r.stderr)
        self.assertIn("is not below the network's thickness", r.stderr)
        self.assertNotIn("(rank 1)", r.stderr)
        with h5py.File(WORK / "press" / "dynamics.h5", "r") as f:  # the stage before, whole
            self.assertEqual(len(f["timeseries"]["time"]), len(series(WORK / "one", "time")))

if __name__ == "__main__":
    unittest.main()
