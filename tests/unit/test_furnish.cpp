// Fibre generation (docs/forming.md, "Fibre generation"): distributions, shapes, placement and
// the structure report. Statistical checks allow 4 standard errors of the sample statistic, plus
// ℓ/2 where a length is realised as a whole number of bead spacings (that rounding moves each
// fibre by at most ℓ/2, so a mean or a standard deviation by at most ℓ/2).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "fibredem/generate/furnish.hpp"
#include "fibredem/generate/network_report.hpp"
#include "fibredem/integrate/system.hpp"

using namespace fibredem;

namespace {

Furnish furnish(double width = 20e-6) {
  Furnish f;
  f.name = "test";
  f.width = width;
  return f;
}

Domain tall_box() {
  FormingSpec spec;
  spec.size_x = spec.size_y = 0.1;
  spec.z0 = -0.05;
  spec.z1 = 0.05;
  return spec.domain();
}

std::vector<GeneratedFibre> draw(const Furnish& f, int n, uint64_t seed = 7) {
  Random random(seed);
  const Domain box = tall_box();
  std::vector<GeneratedFibre> out;
  for (int k = 0; k < n; ++k) out.push_back(make_fibre(f, 0, box, random));
  return out;
}

struct Sample {
  double mean, sd, se_mean, se_sd;
};

// Mean and standard deviation with their standard errors: SE(mean) = s/√N and, by the delta
// method, SE(s) = √((m4 − s⁴)/N) / (2s) with m4 the fourth central moment.
Sample sample(const std::vector<double>& v) {
  const double n = static_cast<double>(v.size());
  double mean = 0, m2 = 0, m4 = 0;
  for (double x : v) mean += x / n;
  for (double x : v) {
    m2 += (x - mean) * (x - mean) / n;
    m4 += std::pow(x - mean, 4) / n;
  }
  const double sd = std::sqrt(m2 * n / (n - 1));
  return {mean, sd, sd / std::sqrt(n), std::sqrt((m4 - m2 * m2) / n) / (2 * sd)};
}

// Contour lengths of n fibres drawn one at a time (keeping only the lengths).
std::vector<double> lengths(const Furnish& f, int n) {
  Random random(7);
  const Domain box = tall_box();
  std::vector<double> L;
  for (int k = 0; k < n; ++k) L.push_back(make_fibre(f, 0, box, random).contour_length());
  return L;
}

double shape_factor(const GeneratedFibre& f) {
  return (f.centres.back() - f.centres.front()).norm() / f.contour_length();
}

std::vector<Material> pulp() {
  Material m;
  m.name = "pulp";
  m.density = 1500;
  return {m};
}

// Straight fibres of one length and the given in-plane anisotropy, placed by generate_network.
NetworkReport oriented_network(double anisotropy, int count) {
  FormingSpec spec;
  spec.size_x = spec.size_y = 10e-3;
  spec.z0 = 0;
  spec.z1 = 1e-3;
  spec.fibre_count = count;
  spec.furnishes = {furnish()};
  spec.furnishes[0].length.mean = 1e-3;
  spec.furnishes[0].anisotropy = anisotropy;
  spec.seed = 11;
  return report_network(generate_network(spec, pulp()), pulp(), spec.domain());
}

FormingSpec softwood(double basis_weight_g_m2, double size) {
  FormingSpec spec;
  spec.size_x = spec.size_y = size;
  spec.z0 = 0;
  spec.z1 = 2e-3;
  spec.basis_weight = basis_weight_g_m2 * 1e-3;
  Furnish f = furnish(30e-6);
  f.name = "softwood";
  f.length.kind = LengthDistribution::Kind::Normal;
  f.length.mean = 2e-3;
  f.length.sd = 0.5e-3;
  f.length.min = 0.5e-3;
  f.shape_factor = 0.85;
  f.kinks = 1;
  f.kink_angle = 0.5;
  f.inclination_sd = 0.1;
  spec.furnishes = {f};
  return spec;
}

}  // namespace

// A length that is a whole number of spacings is realised exactly; another one is rounded to
// the nearest whole number of spacings.
TEST(Furnish, FixedLengthExact) {
  Furnish f = furnish();  // ℓ = 2a = 20 µm
  f.length.mean = 1.5e-3;
  for (const GeneratedFibre& g : draw(f, 20)) {
    ASSERT_EQ(g.centres.size(), 76u);
    EXPECT_NEAR(g.contour_length(), 1.5e-3, 1e-15);
    for (size_t k = 0; k + 1 < g.centres.size(); ++k)
      EXPECT_NEAR((g.centres[k + 1] - g.centres[k]).norm(), 20e-6, 1e-18);
  }
  f.length.mean = 1.507e-3;
  EXPECT_EQ(draw(f, 1)[0].centres.size(), 76u);
}

TEST(Furnish, NormalLengthStatistics) {
  Furnish f = furnish();
  f.length.kind = LengthDistribution::Kind::Normal;
  f.length.mean = 2e-3;
  f.length.sd = 0.5e-3;
  const double half = 10e-6;
  const Sample s = sample(lengths(f, 10000));
  EXPECT_NEAR(s.mean, 2e-3, 4 * s.se_mean + half);
  EXPECT_NEAR(s.sd, 0.5e-3, 4 * s.se_sd + half);

  // Truncated to [1.5, 2.5] mm = μ ± σ: mean μ, sd σ √(1 − 2φ(1)/(2Φ(1) − 1)).
  f.length.min = 1.5e-3;
  f.length.max = 2.5e-3;
  const std::vector<double> L = lengths(f, 10000);
  const Sample t = sample(L);
  const double phi1 = std::exp(-0.5) / std::sqrt(2 * kPi), mass1 = std::erf(1 / std::sqrt(2.0));
  EXPECT_NEAR(t.mean, 2e-3, 4 * t.se_mean + half);
  EXPECT_NEAR(t.sd, 0.5e-3 * std::sqrt(1 - 2 * phi1 / mass1), 4 * t.se_sd + half);
  for (double l : L) {
    EXPECT_GE(l, 1.5e-3 - half);
    EXPECT_LE(l, 2.5e-3 + half);
  }
}

TEST(Furnish, LogNormalLengthStatistics) {
  Furnish f = furnish();
  f.length.kind = LengthDistribution::Kind::LogNormal;
  f.length.mean = 2e-3;  // of the length itself, as is its sd
  f.length.sd = 1e-3;
  const Sample s = sample(lengths(f, 10000));
  EXPECT_NEAR(s.mean, 2e-3, 4 * s.se_mean + 10e-6);
  EXPECT_NEAR(s.sd, 1e-3, 4 * s.se_sd + 10e-6);
}

// Table frequencies by number; each within 4 binomial standard errors.
TEST(Furnish, TableLengthFrequencies) {
  Furnish f = furnish();
  f.length.kind = LengthDistribution::Kind::Table;
  f.length.lengths = {1e-3, 2e-3, 3e-3};
  f.length.weights = {1, 2, 1};
  const int n = 8000;
  int count[3] = {0, 0, 0};
  for (double l : lengths(f, n)) count[static_cast<int>(std::lround(l / 1e-3)) - 1]++;
  for (int k = 0; k < 3; ++k) {
    const double p = f.length.weights[k] / 4;
    EXPECT_NEAR(count[k] / double(n), p, 4 * std::sqrt(p * (1 - p) / n));
  }
}

// The arc is solved for each fibre's number of segments, so every fibre has the requested
// shape factor to the bisection's precision, whatever its length.
TEST(Furnish, CurlShapeFactor) {
  for (double S : {0.5, 0.7, 0.95}) {
    Furnish f = furnish();
    f.length.kind = LengthDistribution::Kind::Normal;
    f.length.mean = 1e-3;
    f.length.sd = 0.3e-3;
    f.length.min = 0.2e-3;
    f.shape_factor = S;
    for (const GeneratedFibre& g : draw(f, 200)) EXPECT_NEAR(shape_factor(g), S, 1e-9);
  }
}

// Straight fibres with two kinks: exactly two beads turn the centre-line, each by kink_angle.
TEST(Furnish, KinksTurnByTheirAngle) {
  Furnish f = furnish();
  f.length.mean = 1e-3;
  f.kinks = 2;
  f.kink_angle = 40 * kPi / 180;
  for (const GeneratedFibre& g : draw(f, 50)) {
    int kinked = 0;
    for (size_t k = 1; k + 1 < g.centres.size(); ++k) {
      const Vec3 u = g.centres[k] - g.centres[k - 1], v = g.centres[k + 1] - g.centres[k];
      const double turn = std::atan2(u.cross(v).norm(), u.dot(v));
      if (turn > 1e-9) {
        ++kinked;
        EXPECT_NEAR(turn, f.kink_angle, 1e-9);
      }
    }
    EXPECT_EQ(kinked, 2);
  }
}

// Bead frames: body x along the tangent; consecutive beads of a straight fibre differ by a
// rotation τℓ about that axis.
TEST(Furnish, TwistIsABeadOrientationField) {
  Furnish f = furnish();
  f.length.mean = 0.5e-3;
  f.twist = 2000;  // rad/m: 0.04 rad per 20 µm bond
  f.inclination_sd = 0.3;
  for (const GeneratedFibre& g : draw(f, 20)) {
    ASSERT_EQ(g.orientations.size(), g.centres.size());
    const Vec3 axis = (g.centres.back() - g.centres.front()).normalized();
    for (size_t k = 0; k < g.centres.size(); ++k)
      EXPECT_NEAR((g.orientations[k] * Vec3::UnitX() - axis).norm(), 0, 1e-12);
    for (size_t k = 0; k + 1 < g.centres.size(); ++k) {
      const Eigen::AngleAxisd rel(g.orientations[k].conjugate() * g.orientations[k + 1]);
      EXPECT_NEAR(rel.angle(), 2000 * 20e-6, 1e-12);
      EXPECT_NEAR(std::fabs(rel.axis().x()), 1, 1e-9);
    }
  }
}

// Inclination of the chord out of the plane: sd as requested (the tall box truncates nothing).
TEST(Furnish, InclinationSpread) {
  Furnish f = furnish();
  f.length.mean = 0.4e-3;
  f.inclination_sd = 0.2;
  std::vector<double> theta;
  for (const GeneratedFibre& g : draw(f, 10000)) {
    const Vec3 d = g.centres.back() - g.centres.front();
    theta.push_back(std::asin(d.z() / d.norm()));
  }
  const Sample s = sample(theta);
  EXPECT_NEAR(s.mean, 0, 4 * s.se_mean);
  EXPECT_NEAR(s.sd, 0.2, 4 * s.se_sd);
}

TEST(Furnish, InvalidFurnishIsAnError) {
  Random random(1);
  Furnish f = furnish();
  f.shape_factor = 0.3;
  try {
    make_fibre(f, 0, tall_box(), random);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("shape_factor"), std::string::npos) << e.what();
  }
  f = furnish();
  f.bead_spacing = 30e-6;  // > 2a
  EXPECT_THROW(make_fibre(f, 0, tall_box(), random), Error);
}

// ⟨cos²φ⟩ = R/(R + 1) and ⟨sin φ cos φ⟩ = 0; for the axial wrapped Cauchy with
// ρ = (R − 1)/(R + 1) both statistics have per-fibre variance (1 − ρ²)/8.
TEST(Furnish, OrientationTensorIsotropicAndAnisotropic) {
  const int n = 3000;
  for (double R : {1.0, 2.0, 4.0}) {
    const NetworkReport r = oriented_network(R, n);
    const double rho = (R - 1) / (R + 1), se = std::sqrt((1 - rho * rho) / 8 / n);
    EXPECT_NEAR(r.a_xx, R / (R + 1), 4 * se) << "R = " << R;
    EXPECT_NEAR(r.a_xy, 0, 4 * se) << "R = " << R;
    EXPECT_NEAR(r.a_xx + r.a_yy, 1, 1e-12);
    std::cout << "anisotropy " << R << ": <cos2> " << r.a_xx << " (expected " << R / (R + 1)
              << " ± " << 4 * se << "), measured ratio " << r.anisotropy << "\n";
  }
}

// Brute force over every bead pair, through the periodic boundary: no overlap between fibres,
// none within a fibre beyond 2 bonds; spacing exact; every bead inside the slab.
TEST(Placement, NoOverlapsBruteForce) {
  FormingSpec spec;
  spec.size_x = 0.6e-3;
  spec.size_y = 0.5e-3;
  spec.z0 = 0;
  spec.z1 = 0.3e-3;
  spec.fibre_count = 30;
  Furnish f = furnish();
  f.length.mean = 0.6e-3;  // about the box: most fibres cross the boundary
  f.shape_factor = 0.8;
  f.kinks = 1;
  f.kink_angle = 0.6;
  f.inclination_sd = 0.2;
  spec.furnishes = {f};
  const std::vector<GeneratedFibre> fibres = generate_network(spec, pulp());
  const Domain box = spec.domain();
  struct Bead {
    Vec3 x;
    size_t fibre, index;
  };
  std::vector<Bead> beads;
  int outside = 0;
  for (size_t n = 0; n < fibres.size(); ++n)
    for (size_t k = 0; k < fibres[n].centres.size(); ++k) {
      const Vec3& x = fibres[n].centres[k];
      beads.push_back({x, n, k});
      EXPECT_GE(x.z(), spec.z0 + 10e-6 - 1e-15);
      EXPECT_LE(x.z(), spec.z1 - 10e-6 + 1e-15);
      outside += x.x() < 0 || x.x() >= spec.size_x || x.y() < 0 || x.y() >= spec.size_y;
      if (k > 0) {
        EXPECT_NEAR((x - fibres[n].centres[k - 1]).norm(), 20e-6, 1e-17);
      }
    }
  EXPECT_GT(outside, 0);
  double closest = kInfinity;
  for (size_t i = 0; i < beads.size(); ++i)
    for (size_t j = i + 1; j < beads.size(); ++j) {
      if (beads[i].fibre == beads[j].fibre && beads[j].index - beads[i].index <= 2) continue;
      closest = std::min(closest, box.minimum_image(beads[j].x - beads[i].x).norm());
    }
  EXPECT_GE(closest, 20e-6 * (1 - 1e-12));
  const NetworkReport r = report_network(fibres, pulp(), box);
  std::cout << fibres.size() << " fibres, " << beads.size() << " beads, closest pair "
            << closest * 1e6 << " µm, fill " << 100 * r.basis_weight / 1500 / (spec.z1 - spec.z0)
            << " %\n";
}

// |M − M_target| ≤ half the mass of the last fibre (the rule of docs/forming.md); with two
// furnishes each one's share is within one fibre's mass of its fraction.
TEST(Placement, BasisWeightWithinOneFibre) {
  FormingSpec spec = softwood(20, 2e-3);
  Furnish hardwood = furnish(20e-6);
  hardwood.name = "hardwood";
  hardwood.length.mean = 1e-3;
  spec.furnishes[0].fraction = 0.7;
  hardwood.fraction = 0.3;
  spec.furnishes.push_back(hardwood);
  const std::vector<GeneratedFibre> fibres = generate_network(spec, pulp());
  const double area = spec.size_x * spec.size_y, target = spec.basis_weight * area;
  double mass[2] = {0, 0}, heaviest = 0;
  for (const GeneratedFibre& g : fibres) {
    const double m = 1500 * g.volume();
    mass[g.furnish] += m;
    heaviest = std::max(heaviest, m);
  }
  EXPECT_LE(std::fabs(mass[0] + mass[1] - target), heaviest / 2);
  EXPECT_LE(std::fabs(mass[0] - 0.7 * (mass[0] + mass[1])), heaviest);
  EXPECT_LE(std::fabs(mass[1] - 0.3 * (mass[0] + mass[1])), heaviest);
  const NetworkReport r = report_network(fibres, pulp(), spec.domain());
  EXPECT_NEAR(r.basis_weight, (mass[0] + mass[1]) / area, 1e-12);
  std::cout << "basis weight " << r.basis_weight * 1e3 << " g/m² for 20 g/m² (" << fibres.size()
            << " fibres; heaviest " << heaviest * 1e3 / area << " g/m²)\n";
}

TEST(Placement, SameSeedSameNetwork) {
  FormingSpec spec = softwood(20, 2e-3);
  const auto a = generate_network(spec, pulp()), b = generate_network(spec, pulp());
  ASSERT_EQ(a.size(), b.size());
  for (size_t n = 0; n < a.size(); ++n) {
    ASSERT_EQ(a[n].centres, b[n].centres);
    for (size_t k = 0; k < a[n].orientations.size(); ++k)
      ASSERT_EQ(a[n].orientations[k].coeffs(), b[n].orientations[k].coeffs());
  }
  spec.seed = 2;
  const auto c = generate_network(spec, pulp());
  EXPECT_TRUE(c.size() != a.size() || c[0].centres != a[0].centres);
}

TEST(Placement, TooDenseIsAnError) {
  FormingSpec spec;
  spec.size_x = spec.size_y = 1e-3;
  spec.z0 = 0;
  spec.z1 = 60e-6;
  spec.basis_weight = 30e-3;  // 33 % of the slab
  spec.max_tries = 200;
  spec.furnishes = {furnish()};
  spec.furnishes[0].length.mean = 0.5e-3;
  try {
    generate_network(spec, pulp());
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("too dense"), std::string::npos) << m;
    EXPECT_NE(m.find("consistency"), std::string::npos) << m;
    EXPECT_NE(m.find("200 tries"), std::string::npos) << m;
    std::cout << m << "\n";
  }
  spec.basis_weight = 100e-3;  // more fibre than slab
  EXPECT_THROW(generate_network(spec, pulp()), Error);
}

// add_to_system: the fibres load (spacing ≤ 2a), carry their orientations, and rest at their
// reference state: no force or torque before anything moves.
TEST(Placement, LoadsIntoSystem) {
  FormingSpec spec = softwood(20, 2e-3);
  spec.furnishes[0].twist = 500;
  const std::vector<GeneratedFibre> fibres = generate_network(spec, pulp());
  System s;
  s.edit().domain = spec.domain();
  s.edit().add_material(pulp()[0]);
  const std::vector<int> ids = add_to_system(s, fibres);
  ASSERT_EQ(ids.size(), fibres.size());
  size_t beads = 0;
  for (const GeneratedFibre& g : fibres) {
    for (size_t k = 0; k < g.centres.size(); ++k)
      ASSERT_EQ(s.scene().beads.q[beads + k].coeffs(), g.orientations[k].coeffs());
    beads += g.centres.size();
  }
  EXPECT_EQ(s.scene().beads.size(), beads);
  EXPECT_EQ(s.scene().bonds.size(), beads - fibres.size());
  EXPECT_EQ(s.scene().bond_types.size(), 1u);
  s.set_up();
  double fmax = 0, tmax = 0;
  for (size_t k = 0; k < s.scene().beads.size(); ++k) {
    fmax = std::max(fmax, s.scene().beads.f[k].norm());
    tmax = std::max(tmax, s.scene().beads.t[k].norm());
  }
  const BondType& bt = s.scene().bond_types[0];
  EXPECT_LT(fmax, 1e-9 * bt.kn * 30e-6);
  EXPECT_LT(tmax, 1e-9 * bt.kb);
}

// A 20 g/m², 2 mm × 2 mm softwood-like sheet (2 ± 0.5 mm, 30 µm wide, 1500 kg/m³) in a
// 2 mm slab: counts and generation time for docs/forming.md.
TEST(Placement, SoftwoodSheetTiming) {
  for (double size : {2e-3, 10e-3}) {
    const FormingSpec spec = softwood(size < 5e-3 ? 20 : 60, size);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<GeneratedFibre> fibres = generate_network(spec, pulp());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const NetworkReport r = report_network(fibres, pulp(), spec.domain());
    std::cout << spec.basis_weight * 1e3 << " g/m², " << size * 1e3 << " mm × " << size * 1e3
              << " mm: " << r.fibres << " fibres, " << r.beads << " beads, length "
              << r.length_mean * 1e3 << " ± " << r.length_sd * 1e3 << " mm, shape factor "
              << r.shape_factor_mean << ", thickness " << r.thickness * 1e3 << " mm, generated in "
              << seconds * 1e3 << " ms\n";
    EXPECT_GT(r.fibres, 0);
  }
}

// Two straight fibres by hand: counts, lengths, tensor, basis weight, thickness, density.
TEST(NetworkReport, HandMadeFibres) {
  System s;
  s.edit().domain.lo = Vec3(0, 0, 0);
  s.edit().domain.hi = Vec3(1e-3, 1e-3, 1e-3);
  s.edit().domain.periodic[0] = s.edit().domain.periodic[1] = true;
  s.edit().add_material(pulp()[0]);
  const double a = 10e-6;
  std::vector<Vec3> along_x, along_y;
  for (int k = 0; k < 11; ++k) {
    along_x.push_back(Vec3(0.95e-3 + 2 * a * k, 0.5e-3, 0.2e-3));  // crosses x = 1 mm
    along_y.push_back(Vec3(0.3e-3, 0.1e-3 + 2 * a * k, 0.3e-3));
  }
  s.edit().add_fibre(along_x, a, 0);
  s.edit().add_fibre(along_y, a, 0);
  for (Vec3& x : s.edit().beads.x) s.edit().domain.wrap(x);
  const NetworkReport r = report_network(s, 1);
  EXPECT_EQ(r.fibres, 2);
  EXPECT_EQ(r.beads, 22);
  EXPECT_NEAR(r.length_mean, 0.2e-3, 1e-15);
  EXPECT_NEAR(r.length_sd, 0, 1e-15);
  EXPECT_NEAR(r.shape_factor_mean, 1, 1e-12);
  EXPECT_NEAR(r.a_xx, 0.5, 1e-12);
  EXPECT_NEAR(r.a_yy, 0.5, 1e-12);
  EXPECT_NEAR(r.a_xy, 0, 1e-12);
  EXPECT_NEAR(r.anisotropy, 1, 1e-9);
  const double mass = 2 * 1500 * kPi * a * a * 0.2e-3;
  EXPECT_NEAR(r.basis_weight, mass / 1e-6, 1e-12);
  EXPECT_NEAR(r.thickness, 0.1e-3 + 2 * a, 1e-15);  // one column: top 0.3 mm + a, bottom 0.2 mm − a
  EXPECT_NEAR(r.density, r.basis_weight / r.thickness, 1e-9);
  EXPECT_NEAR(r.relative_density, r.density / 1500, 1e-12);
}

// Four columns, three of them holding one bead at heights a, 3a, 5a: tops 2a, 4a, 6a and the
// empty column at the bottom 0 → thickness 3a.
TEST(NetworkReport, ThicknessFromHeightProfile) {
  System s;
  s.edit().domain.hi = Vec3(1e-3, 1e-3, 1e-3);
  s.edit().add_material(pulp()[0]);
  const double a = 10e-6;
  s.edit().add_fibre({Vec3(0.2e-3, 0.2e-3, a)}, a, 0);
  s.edit().add_fibre({Vec3(0.7e-3, 0.2e-3, 3 * a)}, a, 0);
  s.edit().add_fibre({Vec3(0.2e-3, 0.7e-3, 5 * a)}, a, 0);
  EXPECT_NEAR(thickness_from_height_profile(s, 2), 3 * a, 1e-15);
  EXPECT_NEAR(thickness_from_height_profile(s, 1), 6 * a, 1e-15);
}

// The same network reported before and after loading gives the same figures (the loaded beads
// carry the mass ρπa²(n − 1)ℓ of the generated fibre).
TEST(NetworkReport, SystemMatchesGenerated) {
  const FormingSpec spec = softwood(20, 2e-3);
  const std::vector<GeneratedFibre> fibres = generate_network(spec, pulp());
  System s;
  s.edit().domain = spec.domain();
  s.edit().add_material(pulp()[0]);
  add_to_system(s, fibres);
  const NetworkReport g = report_network(fibres, pulp(), spec.domain()), r = report_network(s);
  EXPECT_EQ(r.fibres, g.fibres);
  EXPECT_EQ(r.beads, g.beads);
  EXPECT_NEAR(r.length_mean, g.length_mean, 1e-12 * g.length_mean);
  EXPECT_NEAR(r.shape_factor_mean, g.shape_factor_mean, 1e-12);
  EXPECT_NEAR(r.a_xx, g.a_xx, 1e-12);
  EXPECT_NEAR(r.basis_weight, g.basis_weight, 1e-12 * g.basis_weight);
  EXPECT_NEAR(r.thickness, g.thickness, 1e-12 * g.thickness);
}
