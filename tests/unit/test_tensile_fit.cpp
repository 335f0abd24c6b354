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
  // the peak at the third point: a quarter of its strain holds one point, the fit takes three
  const std::vector<double> strain = {0, 0.01, 0.02, 0.03}, stress = {1, 3, 4, 1};
  const TensileFit r = fit_tensile(strain, stress);
  EXPECT_TRUE(r.unmeasured.empty()) << r.unmeasured;
  EXPECT_DOUBLE_EQ(r.fit_strain, 0.02);
  EXPECT_NEAR(r.modulus, 150, 1e-9);  // the line through (0, 1), (0.01, 3), (0.02, 4)
  EXPECT_DOUBLE_EQ(r.strength, 4);
}

// A curve that does not measure the figures gets none, and the reason: the peak at the first
// point, fewer than 3 points up to the peak (the window would reach into the failure), no
// positive stress, a falling line, no point at all.
TEST(TensileFit, NoFiguresFromACurveThatDoesNotMeasureThem) {
  const std::vector<double> strain = {0, 1e-4, 2e-4, 3e-4};
  struct Case {
    std::vector<double> strain, stress;
    const char* reason;
  } cases[] = {{strain, {5, 2, 1, 0.5}, "the peak stress is at the first point"},
               {strain, {0, 2.6e3, 1e2, 50}, "only 2 points up to the peak stress"},
               {{0, 1e-4}, {0, 2.6e3}, "only 2 points up to the peak stress"},
               {strain, {-4, -3, -1, -2}, "the stress never rose above zero"},
               {{0, 1e-4, 2e-4, 3e-4, 4e-4, 5e-4, 6e-4, 7e-4, 8e-4},
                {3, 2, 1, 2, 3, 4, 5, 6, 10},
                "not a positive modulus"},
               {{}, {}, "the curve has no point"}};
  for (const Case& c : cases) {
    const TensileFit r = fit_tensile(c.strain, c.stress);
    EXPECT_NE(r.unmeasured.find(c.reason), std::string::npos) << r.unmeasured;
    EXPECT_EQ(r.modulus, 0) << c.reason;
    EXPECT_EQ(r.strength, 0) << c.reason;
    EXPECT_EQ(r.strain_at_failure, 0) << c.reason;
  }
  EXPECT_TRUE(fit_tensile(strain, {0, 1, 2, 1}).unmeasured.empty());
}
