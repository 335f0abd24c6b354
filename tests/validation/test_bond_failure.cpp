// Bond failure (thesis §4.1): max(f_r,0)/F_r0 + |f_s|/F_s0 + |τ_b|/Γ_b0 + |τ_t|/Γ_t0 ≥ 1.
// A single bond between two kinematic beads is loaded by prescribed motion in one mode at a time
// (tension, shear, bending by opposite rotations, twist); the load at failure must be within
// 0.1 % of the strength, and the break is logged with its mode ratios.
#include "fibredem/integrate/system.hpp"
#include <gtest/gtest.h>

using namespace fibredem;

namespace {

struct Mode {
  const char* name;
  Vec3 v1, w0, w1;  // prescribed velocity of bead 1, angular velocities of beads 0 and 1
  int ratio_index;
};

const double a = 10e-6, l = 20e-6;
const double strength[4] = {1e-3, 5e-4, 2e-9, 3e-9};  // F_r0 [N], F_s0 [N], Γ_b0, Γ_t0 [N m]

System single_bond(double scale = 1.0) {
  System s;
  Material m;
  m.youngs_modulus = 30e9;
  m.shear_modulus = 11.5e9;
  m.normal_strength = scale * strength[0];
  m.shear_strength = scale * strength[1];
  m.bending_strength = scale * strength[2];
  m.twist_strength = scale * strength[3];
  s.edit().add_material(m);
  s.edit().add_fibre({Vec3::Zero(), Vec3(l, 0, 0)}, a, 0);
  s.edit().beads.make_kinematic(0);
  s.edit().beads.make_kinematic(1);
  s.edit_contact().normal = NormalLaw::None;
  s.edit().domain.lo = Vec3::Constant(-1e-3);
  s.edit().domain.hi = Vec3::Constant(1e-3);
  return s;
}

// Steps until the bond breaks; returns the prescribed load just before the break (linear theory
// of the mode), or −1 if it never broke.
double load_at_failure(System& s, const Mode& mode, const BondType& T) {
  s.edit().beads.v[1] = mode.v1;
  s.edit().beads.w[0] = mode.w0;
  s.edit().beads.w[1] = mode.w1;
  s.edit_integration().dt = 1e-9;  // both beads kinematic: no critical step to derive one from
  s.set_up();
  for (int n = 0; n < 200000 && s.scene().bonds.size() == 1; ++n) s.step_once();
  if (s.scene().bonds.size() == 1) return -1;
  const double t = s.scene().broken_bonds.at(0).time;  // forces evaluated at this time broke it
  switch (mode.ratio_index) {
    case 0:
      return T.kn * mode.v1.norm() * t;
    case 1:
      return T.ks * mode.v1.norm() * t;
    case 2:
      return T.kb * std::sin((mode.w1 - mode.w0).norm() * t);
    default:
      return T.kt * std::sin((mode.w1 - mode.w0).norm() * t);
  }
}

}  // namespace

TEST(BondFailure, EachModeBreaksAtItsStrength) {
  const BondType T = BondType::beam("fibre", 30e9, 11.5e9, 0.9, a, l);
  // Rates chosen so that failure takes ~10⁴ steps of 1 ns (0.01 % load increment per step).
  const double vt = strength[0] / T.kn / 1e-5, vs = strength[1] / T.ks / 1e-5;
  const double wb = std::asin(strength[2] / T.kb) / 1e-5, wt = std::asin(strength[3] / T.kt) / 1e-5;
  const Mode modes[] = {
      {"tension", Vec3(vt, 0, 0), Vec3::Zero(), Vec3::Zero(), 0},
      {"shear", Vec3(0, 0, vs), Vec3::Zero(), Vec3::Zero(), 1},
      {"bending", Vec3::Zero(), Vec3(0, -0.5 * wb, 0), Vec3(0, 0.5 * wb, 0), 2},
      {"twist", Vec3::Zero(), Vec3::Zero(), Vec3(wt, 0, 0), 3},
  };
  for (const Mode& mode : modes) {
    System s = single_bond();
    const double load = load_at_failure(s, mode, T);
    ASSERT_GT(load, 0) << mode.name << " never broke";
    EXPECT_NEAR(load / strength[mode.ratio_index], 1.0, 1e-3) << mode.name;
    const BrokenBond& log = s.scene().broken_bonds.at(0);
    EXPECT_GE(log.ratio[0] + log.ratio[1] + log.ratio[2] + log.ratio[3], 1.0) << mode.name;
    EXPECT_GT(log.ratio[mode.ratio_index], 0.999) << mode.name;  // the loaded mode dominates
    EXPECT_EQ(log.gid_i, 0);
    EXPECT_EQ(log.gid_j, 1);
    EXPECT_NEAR(log.midpoint.y(), 0.0, 1e-12);
  }
}

// Combined loading: tension and shear at equal ratios break when each reaches one half.
TEST(BondFailure, CombinedCriterionSumsTheRatios) {
  const BondType T = BondType::beam("fibre", 30e9, 11.5e9, 0.9, a, l);
  System s = single_bond();
  const double rate = 1e5;  // ratio per second in each mode
  s.edit().beads.v[1] = Vec3(rate * strength[0] / T.kn, 0, rate * strength[1] / T.ks);
  s.edit_integration().dt = 1e-9;  // both beads kinematic: no critical step to derive one from
  s.set_up();
  for (int n = 0; n < 200000 && s.scene().bonds.size() == 1; ++n) s.step_once();
  ASSERT_EQ(s.scene().bonds.size(), 0u);
  const BrokenBond& log = s.scene().broken_bonds.at(0);
  EXPECT_NEAR(log.ratio[0] + log.ratio[1], 1.0, 1e-3);
  EXPECT_NEAR(log.ratio[0] / log.ratio[1], 1.0, 1e-2);
}

// No failure checks where nothing can break: unbreakable bonds never appear in the log.
TEST(BondFailure, UnbreakableBondsNeverBreak) {
  System s = single_bond(kInfinity);
  s.edit().beads.v[1] = Vec3(1.0, 0, 0);
  s.edit_integration().dt = 1e-9;
  s.set_up();
  s.set_check_every(0);
  s.run(1000);
  EXPECT_EQ(s.scene().bonds.size(), 1u);
  EXPECT_NE(s.kernel_description().find("no failure"), std::string::npos) << s.kernel_description();
}
