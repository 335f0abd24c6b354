// Rotational beam bonds against beam theory. A 20-bond cantilever of a 10 µm
// fibre (L = 400 µm, E = 30 GPa, G = 11.5 GPa, κ = 0.9) is loaded quasi-statically with
// mass-proportional damping set near critical for its first mode.
#include "beam_fixture.hpp"
#include <gtest/gtest.h>

using namespace fibredem;
using fibredem::testing::Beam;
using fibredem::testing::make_cantilever;
using fibredem::testing::relax;

namespace {

Beam damped_cantilever(int bonds = 20) {
  Beam probe = make_cantilever(bonds);
  return make_cantilever(bonds, 1.5 * fibredem::testing::first_bending_frequency(probe));
}

void add_tip_load(Beam& b, const Vec3& force, const Vec3& torque) {
  const int tip = b.tip;
  b.s.push_force_hook({[tip, force, torque](const HookStep& h) {
    h.scene.beads.f[tip] += force;
    h.scene.beads.t[tip] += torque;
  }});
}

double tip_speed_tolerance(const Beam& b) { return 1e-9; }

}  // namespace

// Timoshenko: δ = P L³ / (3 E I) + P L / (κ G A). Tolerance 0.5 %.
TEST(Beam, CantileverTipLoadMatchesTimoshenko) {
  Beam b = damped_cantilever();
  const double P = 1e-6;  // N, small deflection (δ/L ~ 1e-3)
  add_tip_load(b, Vec3(0, 0, -P), Vec3::Zero());
  b.s.set_up();
  relax(b.s, tip_speed_tolerance(b), 400000);
  const double expected =
      P * std::pow(b.L, 3) / (3 * b.E * b.I()) + P * b.L / (b.kappa * b.G * b.A());
  const double got = -b.s.scene().beads.x[b.tip].z();
  RecordProperty("relative_error", std::to_string(got / expected - 1));
  EXPECT_NEAR(got / expected, 1.0, 5e-3) << "tip deflection " << got << " m vs " << expected;
}

// Self-weight: δ = q L⁴ / (8 E I) + q L² / (2 κ G A), q = ρ A g. Tolerance 1 % (lumped masses).
TEST(Beam, CantileverSelfWeight) {
  Beam b = damped_cantilever();
  b.s.edit().gravity =
      Vec3(0, 0, -1e4);  // a strong field so the deflection is well above round-off
  b.s.set_up();
  relax(b.s, 1e-9, 400000);
  const double q = b.rho * b.A() * 1e4;
  const double expected =
      q * std::pow(b.L, 4) / (8 * b.E * b.I()) + q * b.L * b.L / (2 * b.kappa * b.G * b.A());
  const double got = -b.s.scene().beads.x[b.tip].z();
  RecordProperty("relative_error", std::to_string(got / expected - 1));
  EXPECT_NEAR(got / expected, 1.0, 1e-2) << "tip deflection " << got << " m vs " << expected;
}

// Torsion: twist angle θ = T L / (G J). Tolerance 0.5 %.
TEST(Beam, TorsionMatchesGJ) {
  Beam b = damped_cantilever();
  const double T = 1e-10;  // N m
  add_tip_load(b, Vec3::Zero(), Vec3(T, 0, 0));
  b.s.set_up();
  relax(b.s, 1e-12, 400000);
  const Quat q = b.s.scene().beads.q[b.tip];
  const double angle = 2 * std::atan2(q.vec().x(), q.w());
  const double expected = T * b.L / (b.G * b.J());
  RecordProperty("relative_error", std::to_string(angle / expected - 1));
  EXPECT_NEAR(angle / expected, 1.0, 5e-3) << "twist " << angle << " rad vs " << expected;
}

// Axial stretch: δ = F L / (E A). Tolerance 0.1 %.
TEST(Beam, AxialStretchMatchesEA) {
  Beam b = damped_cantilever();
  const double F = 1e-4;  // N
  add_tip_load(b, Vec3(F, 0, 0), Vec3::Zero());
  b.s.set_up();
  relax(b.s, 1e-10, 400000);
  const double got = b.s.scene().beads.x[b.tip].x() - b.L;
  const double expected = F * b.L / (b.E * b.A());
  RecordProperty("relative_error", std::to_string(got / expected - 1));
  EXPECT_NEAR(got / expected, 1.0, 1e-3) << "elongation " << got << " m vs " << expected;
}

// First bending frequency: ω₁ = (β₁L)² sqrt(EI/(ρ A L⁴)), β₁L = 1.8751. Tolerance 1 %.
// The beam is released from its static tip-load shape and the period of the tip is timed
// over several oscillations (zero crossings, linearly interpolated).
TEST(Beam, FirstBendingFrequency) {
  Beam b = make_cantilever(20);
  const double P = 1e-6;
  {
    Beam pre = damped_cantilever();
    add_tip_load(pre, Vec3(0, 0, -P), Vec3::Zero());
    pre.s.set_up();
    relax(pre.s, 1e-9, 400000);
    b.s.edit().beads.x = pre.s.scene().beads.x;
    b.s.edit().beads.q = pre.s.scene().beads.q;
  }
  b.s.set_up();
  const double omega = fibredem::testing::first_bending_frequency(b);
  const double period = 2 * kPi / omega;
  std::vector<double> crossings;
  double prev = b.s.scene().beads.x[b.tip].z(), prev_t = 0;
  while (b.s.scene().time < 6.2 * period) {
    b.s.step_once();
    const double z = b.s.scene().beads.x[b.tip].z();
    if (prev < 0 && z >= 0)
      crossings.push_back(prev_t + (b.s.scene().time - prev_t) * (-prev) / (z - prev));
    prev = z;
    prev_t = b.s.scene().time;
  }
  ASSERT_GE(crossings.size(), 5u);
  const double measured = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  RecordProperty("relative_error", std::to_string(measured / period - 1));
  EXPECT_NEAR(measured / period, 1.0, 1e-2) << "period " << measured << " s vs " << period;
}

// Euler buckling of a clamped–free column, P_cr = π² E I / (4 L²). With a small lateral tip
// load Q, the exact tip deflection under axial compression P is δ = Q (tan kL − kL) / (P k),
// k = sqrt(P / EI); P_cr is recovered from the measured amplification δ(P)/δ(0). Tolerance 2 %.
TEST(Beam, EulerBucklingLoad) {
  auto deflection = [](double P, double Q) {
    Beam b = damped_cantilever();
    add_tip_load(b, Vec3(-P, 0, -Q), Vec3::Zero());
    b.s.set_up();
    relax(b.s, 1e-11, 2000000);
    return -b.s.scene().beads.x[b.tip].z();
  };
  Beam ref = make_cantilever(20);
  const double Pcr = kPi * kPi * ref.E * ref.I() / (4 * ref.L * ref.L);
  const double Q = 1e-4 * Pcr;
  const double d0 = deflection(0, Q);
  const double P = 0.8 * Pcr;
  const double ratio = deflection(P, Q) / d0;
  // Amplification of the exact solution as a function of P/P_cr: 3 (tan u − u) / u³, u = kL.
  auto amplification = [](double p_over_pcr) {
    const double u = 0.5 * kPi * std::sqrt(p_over_pcr);
    return 3 * (std::tan(u) - u) / (u * u * u);
  };
  double lo = 0.5, hi = 0.99;  // solve amplification(P / Pcr_measured) = ratio for Pcr_measured
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (amplification(mid) < ratio ? lo : hi) = mid;
  }
  const double Pcr_measured = P / (0.5 * (lo + hi));
  RecordProperty("relative_error", std::to_string(Pcr_measured / Pcr - 1));
  EXPECT_NEAR(Pcr_measured / Pcr, 1.0, 2e-2) << "P_cr " << Pcr_measured << " N vs " << Pcr;
}

// Large rotations are exact: a fibre bent into a 90° arc by a tip moment M has curvature
// M/(EI) (pure bending, the elastica is a circle); the tip rotation equals M L / (E I).
TEST(Beam, LargeRotationPureBending) {
  Beam b = damped_cantilever();
  const double theta = kPi / 2;
  const double M = theta * b.E * b.I() / b.L;
  add_tip_load(b, Vec3::Zero(), Vec3(0, -M, 0));
  b.s.set_up();
  relax(b.s, 1e-9, 1000000);
  const Quat q = b.s.scene().beads.q[b.tip];
  const double angle = 2 * std::atan2(q.vec().norm(), q.w());
  // Each bond carries moment k_b sin θ_b with θ_b = θ/20 = 4.5°: error ~ θ_b²/6 = 0.1 %.
  RecordProperty("relative_error", std::to_string(angle / theta - 1));
  EXPECT_NEAR(angle / theta, 1.0, 3e-3) << "tip rotation " << angle << " rad";
  // The arc radius L/θ: the tip sits at (R sin θ, 0, R(1 − cos θ)) = (R, 0, R).
  const double R = b.L / theta;
  EXPECT_NEAR(b.s.scene().beads.x[b.tip].x() / R, 1.0, 1e-2);
  EXPECT_NEAR(b.s.scene().beads.x[b.tip].z() / R, 1.0, 1e-2);
}
