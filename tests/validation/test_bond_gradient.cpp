// Finite-difference check that the bond forces and torques are −∇E: random
// two-bead configurations with random orientations, central differences of System::energies().
#include "fibredem/integrate/system.hpp"
#include <gtest/gtest.h>
#include <random>

using namespace fibredem;

namespace {

System random_bond(std::mt19937& rng, double relative_angle) {
  std::uniform_real_distribution<double> u(-1, 1);
  System s;
  Material m;
  m.youngs_modulus = 30e9;
  m.shear_modulus = 11.5e9;
  const int mat = s.edit().add_material(m);
  const double a = 10e-6;
  const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
  s.edit().add_fibre({Vec3::Zero(), 1.8 * a * axis}, a, mat);
  s.edit_contact().normal = NormalLaw::None;
  s.edit().domain.lo = Vec3::Constant(-1e-3);
  s.edit().domain.hi = Vec3::Constant(1e-3);
  s.set_up();
  // Deform: move bead 1 a little, rotate both beads (a common rotation plus a relative one).
  s.drive().beads.x[1] += 0.05 * a * Vec3(u(rng), u(rng), u(rng));
  const Quat common(Eigen::AngleAxisd(kPi * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
  for (int b = 0; b < 2; ++b)
    s.drive().beads.q[b] = Quat(Eigen::AngleAxisd(relative_angle * u(rng),
                                                  Vec3(u(rng), u(rng), u(rng)).normalized())) *
                           common;
  return s;
}

double strain_energy(System& s) { return s.energies().strain(); }

}  // namespace

// The stretch/shear couple is split equally between the beads, which is exact to first order in
// the relative rotation θ of the pair: the torque tolerance is 0.6 θ of the largest torque, checked
// at θ ≤ 0.05 and θ ≤ 0.005 rad (so first-order convergence is tested too). Forces: 1e-6.
class BondGradient : public ::testing::TestWithParam<double> {};

TEST_P(BondGradient, ForcesAndTorquesAreMinusEnergyGradient) {
  const double angle = GetParam();
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 20; ++trial) {
    System s = random_bond(rng, angle);
    s.compute_forces();
    const std::vector<Vec3> f = s.scene().beads.f, t = s.scene().beads.t;
    const double hx = 1e-10, hphi = 1e-7;
    double fscale = 0, tscale = 0;
    for (int b = 0; b < 2; ++b) {
      fscale = std::max(fscale, f[b].norm());
      tscale = std::max(tscale, t[b].norm());
    }
    for (int b = 0; b < 2; ++b)
      for (int k = 0; k < 3; ++k) {
        const Vec3 x0 = s.scene().beads.x[b];
        s.drive().beads.x[b][k] = x0[k] + hx;
        const double ep = strain_energy(s);
        s.drive().beads.x[b][k] = x0[k] - hx;
        const double em = strain_energy(s);
        s.drive().beads.x[b] = x0;
        EXPECT_NEAR(-(ep - em) / (2 * hx), f[b][k], 1e-6 * fscale)
            << "force, bead " << b << " axis " << k;

        const Quat q0 = s.scene().beads.q[b];
        s.drive().beads.q[b] = Quat(Eigen::AngleAxisd(hphi, Vec3::Unit(k))) * q0;
        const double rp = strain_energy(s);
        s.drive().beads.q[b] = Quat(Eigen::AngleAxisd(-hphi, Vec3::Unit(k))) * q0;
        const double rm = strain_energy(s);
        s.drive().beads.q[b] = q0;
        EXPECT_NEAR(-(rp - rm) / (2 * hphi), t[b][k], 0.6 * angle * tscale)
            << "torque, bead " << b << " axis " << k;
      }
  }
}

INSTANTIATE_TEST_SUITE_P(RelativeRotation, BondGradient, ::testing::Values(0.05, 0.005));

// Bending and twist alone are exact for any rotation: with the chord along the mid frame (no
// stretch or shear) the torque equals −∂E/∂φ to 1e-6 for relative rotations up to 1 rad.
TEST(BondGradientExact, BendingAndTwistForLargeRotations) {
  std::mt19937 rng(777);
  for (int trial = 0; trial < 20; ++trial) {
    System s = random_bond(rng, 1.0);
    Quat dq =
        s.scene().beads.q[0].conjugate() * s.scene().beads.q[1] * s.scene().bonds.q0[0].conjugate();
    const Quat half = Quat::Identity().slerp(0.5, dq);
    s.drive().beads.x[1] =
        s.scene().beads.x[0] +
        (s.scene().beads.q[0] * half) * s.scene().bonds.d_i[0];  // no stretch or shear
    s.compute_forces();
    const Vec3 t1 = s.scene().beads.t[1];
    const double h = 1e-7;
    for (int k = 0; k < 3; ++k) {
      const Quat q0 = s.scene().beads.q[1];
      s.drive().beads.q[1] = Quat(Eigen::AngleAxisd(h, Vec3::Unit(k))) * q0;
      const double rp = strain_energy(s);
      s.drive().beads.q[1] = Quat(Eigen::AngleAxisd(-h, Vec3::Unit(k))) * q0;
      const double rm = strain_energy(s);
      s.drive().beads.q[1] = q0;
      EXPECT_NEAR(-(rp - rm) / (2 * h), t1[k], 1e-6 * t1.norm()) << "axis " << k;
    }
  }
}

// The plastic set (System::set_bond_shapes) releases the bond energy it reports and leaves the
// deformed pair stress-free: no bond energy, force or torque, for any deformation.
TEST(BondSet, SetShapeMakesTheDeformedPairStressFree) {
  std::mt19937 rng(777);
  for (int trial = 0; trial < 10; ++trial) {
    System s = random_bond(rng, 0.5);
    const double before = s.energies().bond();
    ASSERT_GT(before, 0.0);
    EXPECT_DOUBLE_EQ(s.set_bond_shapes(), before);
    EXPECT_LT(s.energies().bond(), 1e-12 * before);
    for (int b = 0; b < 2; ++b) {
      EXPECT_LT(s.scene().beads.f[b].norm(), 1e-12) << "force, bead " << b;
      EXPECT_LT(s.scene().beads.t[b].norm(), 1e-18) << "torque, bead " << b;
    }
  }
}
