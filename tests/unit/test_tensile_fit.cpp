// The tensile figures of a stress–strain curve (tensile_fit.hpp) on bilinear curves of known
// modulus, strength and strain at failure.
#include "fibredem/analysis/tensile_fit.hpp"
#include <gtest/gtest.h>
#include <algorithm>

using namespace fibredem;

namespace {

struct Points {
  std::vector<double> strain, stress;
};

// Slope E up to 0.7 σ_c, then linear to σ_c at ε_c, then a linear drop to zero over ε_c / 3;
// 401 points evenly spaced in strain, offset by a residual stress σ_0.
Points bilinear(double E, double strength, double eps_c, double sigma0 = 0) {
  const double eps_y = 0.7 * strength / E, end = 4.0 / 3.0 * eps_c;
  Points p;
  for (int k = 0; k <= 400; ++k) {
    const double e = end * k / 400;
    const double s = e <= eps_y   ? E * e
                     : e <= eps_c ? 0.7 * strength + 0.3 * strength * (e - eps_y) / (eps_c - eps_y)
                                  : strength * (end - e) / (end - eps_c);
    p.strain.push_back(e);
    p.stress.push_back(s + sigma0);
  }
  return p;
}

}  // namespace

TEST(TensileFit, BilinearCurve) {
  const Points p = bilinear(1e8, 1.4e6, 0.03);
  const TensileFit r = fit_tensile(p.strain, p.stress);
  EXPECT_NEAR(r.modulus / 1e8, 1.0, 1e-9);
  EXPECT_NEAR(r.strength, 1.4e6, 1e-3);
  EXPECT_NEAR(r.strain_at_failure, 0.03, 1e-12);
  EXPECT_NEAR(r.elastic_strain, 0.014, 1e-9);
  EXPECT_NEAR(r.inelastic_strain, 0.016, 1e-9);
  // the window: every point up to a quarter of ε_c, its end the last of them
  const double last = *std::prev(std::upper_bound(p.strain.begin(), p.strain.end(), 0.25 * 0.03));
  EXPECT_EQ(r.fit_strain, last);
}

TEST(TensileFit, ResidualStressIsTheInterceptAndNoStrain) {
  const Points p = bilinear(5e7, 2e5, 0.01, 1e3);
  const TensileFit r = fit_tensile(p.strain, p.stress);
  EXPECT_NEAR(r.modulus / 5e7, 1.0, 1e-8);
  EXPECT_NEAR(r.intercept, 1e3, 1e-3);
  // (σ_c − σ_0) / E = 2e5 / 5e7, not σ_c / E = 2.01e5 / 5e7
  EXPECT_NEAR(r.elastic_strain, 2e5 / 5e7, 1e-12);
  EXPECT_NEAR(r.inelastic_strain, 0.01 - 2e5 / 5e7, 1e-12);
}

TEST(TensileFit, AtLeastThreePoints) {
  // the peak at the second point: a quarter of its strain holds one point, the fit takes three
  const std::vector<double> strain = {0, 0.01, 0.02, 0.03}, stress = {1, 3, 2, 1};
  const TensileFit r = fit_tensile(strain, stress);
  EXPECT_DOUBLE_EQ(r.fit_strain, 0.02);
  EXPECT_NEAR(r.modulus, 50, 1e-9);  // the line through (0, 1), (0.01, 3), (0.02, 2)
  EXPECT_DOUBLE_EQ(r.strength, 3);
}
