"""Modulus, strength and the strain parts of a tensile curve (thesis Figures 9, 12)."""
import unittest

from fibrenet_post.tensile import analyse
from tests.postprocess.synthetic import tensile_curve


class TensileTest(unittest.TestCase):
    def test_bilinear_curve(self):
        # slope 1e8 Pa up to 0.7 × 1.4 MPa (ε = 0.0098), then linear to 1.4 MPa at ε = 0.03
        c, _ = tensile_curve(E=1e8, strength=1.4e6, strain_at_failure=0.03)
        r = analyse(c["strain"], c["stress"])
        self.assertAlmostEqual(r.modulus / 1e8, 1.0, places=9)
        self.assertAlmostEqual(r.strength, 1.4e6, places=3)
        self.assertAlmostEqual(r.strain_at_failure, 0.03, places=12)
        self.assertAlmostEqual(r.elastic_strain, 0.014, places=9)
        self.assertAlmostEqual(r.inelastic_strain, 0.016, places=9)
        self.assertLessEqual(r.fit_strain, 0.25 * 0.03)

    def test_window_past_the_knee_lowers_the_modulus(self):
        c, _ = tensile_curve(E=1e8, strength=1.4e6, strain_at_failure=0.03)
        self.assertLess(analyse(c["strain"], c["stress"], fit_strain=0.02).modulus, 0.95e8)

    def test_offset_curve(self):
        # a curve that starts at a residual stress: the intercept absorbs it, E is the slope
        c, _ = tensile_curve(E=5e7, strength=2e5, strain_at_failure=0.01)
        r = analyse(c["strain"], c["stress"] + 1e3)
        self.assertAlmostEqual(r.modulus / 5e7, 1.0, places=8)
        self.assertAlmostEqual(r.intercept, 1e3, places=3)
        # the residual stress is no strain: the elastic part is where the line reaches σ_c
        # (σ_c − σ_0) / E = 2e5 / 5e7, not σ_c / E = 2.01e5 / 5e7
        self.assertAlmostEqual(r.elastic_strain, 2e5 / 5e7, places=12)
        self.assertAlmostEqual(r.inelastic_strain, 0.01 - 2e5 / 5e7, places=12)


if __name__ == "__main__":
    unittest.main()
