"""Network pictures: polylines split at periodic wraps and broken fibres; PNGs written."""
import tempfile
import unittest
from pathlib import Path

import numpy as np

from fibrenet_post import structure
from fibrenet_post.stagefile import Box, Snapshot
from tests.postprocess import synthetic

BOX = Box(np.zeros(3), np.array(synthetic.BOX))


def snapshot(net: dict) -> Snapshot:
    return Snapshot(0.0, 0, net["position"], net["radius"], net["fibre"], net["global_id"])


def one_fibre(x0: float, beads: int = 10, radius: float = 1e-5) -> dict:
    """A fibre along x from x0 with spacing 2a, wrapped into the 1 mm box."""
    x = (x0 + 2 * radius * np.arange(beads)) % synthetic.BOX[0]
    return {"position": np.column_stack([x, np.full(beads, 5e-4), np.full(beads, radius)]),
            "radius": np.full(beads, radius), "fibre": np.zeros(beads, int),
            "global_id": np.arange(beads)}


class PolylineTest(unittest.TestCase):
    def test_wrapped_fibre_is_split(self):
        lines = structure.polylines(snapshot(one_fibre(0.95e-3)), BOX)  # crosses x = 1 mm
        self.assertEqual([len(p) for _, p in lines], [3, 7])
        for _, p in lines:
            self.assertTrue(np.all(np.abs(np.diff(p[:, 0])) < 0.5e-3))

    def test_unwrapped_fibre_is_whole(self):
        self.assertEqual(len(structure.polylines(snapshot(one_fibre(0.2e-3)), BOX)), 1)

    def test_order_by_global_id_and_broken_fibre(self):
        net = one_fibre(0.2e-3)
        net["position"][5:, 0] += 1e-4  # a broken fibre bond opened by 100 µm
        shuffle = np.random.default_rng(0).permutation(10)
        lines = structure.polylines(snapshot({k: v[shuffle] for k, v in net.items()}), BOX)
        self.assertEqual([len(p) for _, p in lines], [5, 5])
        np.testing.assert_array_equal(lines[0][1], net["position"][:5])

    def test_network(self):
        net = synthetic.network()
        net["fibre"][:40] = -1  # loose beads are left out
        lines = structure.polylines(snapshot(net), BOX)
        self.assertEqual(sum(len(p) for _, p in lines), len(net["radius"]) - 40)
        self.assertGreater(len(lines), 29)  # some of the 29 fibres cross a side
        for _, p in lines:
            self.assertTrue(np.all(np.abs(np.diff(p, axis=0)) <= 2.1e-5))
        # without the box the extent of the beads stands in for it
        self.assertEqual(len(structure.polylines(snapshot(net), None)), len(lines))


class PictureTest(unittest.TestCase):
    def test_pngs(self):
        snap = snapshot(synthetic.network())
        with tempfile.TemporaryDirectory() as d:
            paths = [structure.top_view(snap, BOX, Path(d) / "top.png"),
                     structure.top_view(snap, None, Path(d) / "fibre.png", colour="fibre"),
                     structure.cross_section(snap, BOX, Path(d) / "section.png")]
            for p in paths:
                self.assertEqual(p.read_bytes()[:8], b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    unittest.main()
