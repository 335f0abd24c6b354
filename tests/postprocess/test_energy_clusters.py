"""Energy partition and cluster statistics of a ZD curve (thesis Figures 6 and 8)."""
import unittest

import numpy as np

from fibrenet_post import clusters, energy
from tests.postprocess import synthetic


class EnergyTest(unittest.TestCase):
    def test_shares_sum_to_one(self):
        c, _ = synthetic.zd_curve()
        shares = energy.energy_shares(c)
        self.assertEqual(set(shares), set(energy.MODES))
        total = sum(shares.values())
        np.testing.assert_allclose(total[1:], 1.0)
        self.assertTrue(np.isnan(total[0]))  # no strain energy at ε = 0

    def test_quasi_static_ratio_up_to_a_point(self):
        # strain energy 0, 1, …, 9 J (the first point below 1 % of the maximum is left out),
        # kinetic 0.01 J until index 5, then 5 J (bonds breaking after the peak)
        U = np.arange(10.0)
        c = {"energy_bending": U, "kinetic": np.where(np.arange(10) <= 5, 0.01, 5.0)}
        self.assertAlmostEqual(energy.quasi_static_ratio(c, end=5), 0.01)
        self.assertAlmostEqual(energy.quasi_static_ratio(c), 5.0 / 6.0)
        self.assertAlmostEqual(energy.kinetic_ratio_at(c, 4), 0.01 / 4)
        self.assertTrue(np.isnan(energy.kinetic_ratio_at(c, 0)))

    def test_missing_mode_is_left_out(self):
        c, _ = synthetic.zd_curve()
        del c["energy_twist"]
        shares = energy.energy_shares(c)
        self.assertNotIn("twist", shares)
        np.testing.assert_allclose(sum(shares.values())[1:], 1.0)

    def test_crossover(self):
        # contact share s = ε²/(ε² + 0.4²) overtakes bending + shear 0.9 (1 − s) at ε² = 0.9 × 0.4²
        c, a = synthetic.zd_curve(crossover_strain=0.4, points=2001)
        shares = energy.energy_shares(c)
        rel = clusters.relative_density(c, a["fibre_density"])
        eps = 0.4 * np.sqrt(0.9)
        x = energy.crossover(rel, shares["contact"], shares["bending"] + shares["shear"])
        self.assertAlmostEqual(x, 50 / (1 - eps) / 1500, places=6)
        self.assertIsNone(energy.crossover(rel, shares["twist"], shares["contact"]))

    def test_quasi_static_ratio(self):
        c, _ = synthetic.zd_curve()
        self.assertAlmostEqual(energy.quasi_static_ratio(c), 1e-3)


class ClusterTest(unittest.TestCase):
    def test_summary_at_largest_compression(self):
        c, a = synthetic.zd_curve(strain_max=0.8)
        s = clusters.summarise(c, a["fibre_density"])
        self.assertAlmostEqual(s.strain, 0.8)
        self.assertAlmostEqual(s.bridging_fraction, 0.28)
        self.assertAlmostEqual(s.bridging_energy_share, 0.86)
        self.assertAlmostEqual(s.clusters, 41.0)
        self.assertAlmostEqual(s.relative_density, 50 / 0.2 / 1500)
        first = np.flatnonzero(c["strain"] > 0.3)[0]
        self.assertAlmostEqual(s.bridging_onset, 50 / (1 - c["strain"][first]) / 1500)

    def test_unloading_is_not_the_largest_compression(self):
        c, a = synthetic.zd_curve(strain_max=0.8)
        back = {k: np.concatenate([v, v[::-1][1:]]) for k, v in c.items()}  # unloading branch
        self.assertAlmostEqual(clusters.summarise(back, a["fibre_density"]).strain, 0.8)

    def test_without_cluster_data(self):
        c, _ = synthetic.zd_curve()
        c = {k: c[k] for k in ("strain", "density", "stress")}
        s = clusters.summarise(c, None)
        self.assertTrue(np.isnan(s.bridging_fraction) and np.isnan(s.relative_density))
        self.assertIsNone(s.bridging_onset)


if __name__ == "__main__":
    unittest.main()
