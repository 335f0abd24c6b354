// Bonding criteria on a hand-made contact set ("the bonding criterion creates exactly
// the bonds it should on a hand-made contact set").
#include "fibredem/generate/fibre_bonding.hpp"
#include <gtest/gtest.h>

using namespace fibredem;

namespace {

const double a = 10e-6;

// Pairs of single-bead "fibres" along x, each pair at its own overlap: δ = 0.05a, 0.02a, 0.01a,
// then a gap of 0.01a and one of 0.5a (pairs far apart from each other).
System hand_made() {
  System s;
  Material m;
  m.transverse_modulus = 1e9;
  s.edit().add_material(m);
  const double separations[] = {1.95, 1.98, 1.99, 2.01, 2.5};
  for (int p = 0; p < 5; ++p) {
    const Vec3 base(p * 10 * a, 0, 0);
    s.edit().add_fibre({base}, a, 0);
    s.edit().add_fibre({base + Vec3(separations[p] * a, 0, 0)}, a, 0);
  }
  s.edit_contact().normal = NormalLaw::Linear;
  s.edit_contact().skin = 0.6 * a;
  s.edit().domain.lo = Vec3::Constant(-1e-3);
  s.edit().domain.hi = Vec3::Constant(1e-3);
  return s;
}

FibreBondSpec spec() {
  FibreBondSpec b;
  b.youngs_modulus = 30e9;
  b.shear_modulus = 11.5e9;
  b.Fr0 = 1e-3;
  b.strength_scale = 2.0;
  return b;
}

}  // namespace

TEST(FibreBonding, AllContactsBondsTheTouchingPairs) {
  System s = hand_made();
  const BondingResult r = create_fibre_bonds(s, {}, spec());
  EXPECT_EQ(r.created, 3u);
  ASSERT_EQ(s.scene().bonds.size(), 3u);
  EXPECT_EQ(s.scene().bonds.i[0], 0);
  EXPECT_EQ(s.scene().bonds.j[0], 1);
  const BondType& t = s.scene().bond_types.at(s.scene().bonds.type[0]);
  EXPECT_FALSE(t.fibre_bond);
  EXPECT_DOUBLE_EQ(t.Fr0, 2e-3);  // strength × scale factor
}

TEST(FibreBonding, WithinGapIncludesNearPairs) {
  System s = hand_made();
  BondingCriterion c;
  c.kind = BondingCriterion::Kind::WithinGap;
  c.gap = 0.02 * a;
  EXPECT_EQ(create_fibre_bonds(s, c, spec()).created, 4u);
}

TEST(FibreBonding, MinimumForceSelectsTheLoadedPairs) {
  System s = hand_made();
  BondingCriterion c;
  c.kind = BondingCriterion::Kind::MinimumForce;
  const double kn = kPi * 1e9 * a / 2;
  c.min_force = kn * 0.015 * a;  // between the 0.01a and 0.02a overlaps
  EXPECT_EQ(create_fibre_bonds(s, c, spec()).created, 2u);
}

TEST(FibreBonding, RandomFractionIsReproducibleAndIndependentOfBeadOrder) {
  BondingCriterion c;
  c.kind = BondingCriterion::Kind::RandomFraction;
  c.fraction = 0.5;
  c.seed = 99;
  System s1 = hand_made(), s2 = hand_made();
  create_fibre_bonds(s1, c, spec());
  // Reverse the bead order of the second scene: the same pairs (by global id) must be bonded.
  std::vector<int> order(s2.scene().beads.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(order.size() - 1 - k);
  s2.edit().beads.permute(order);
  create_fibre_bonds(s2, c, spec());
  auto bonded = [](const System& s) {
    std::set<std::pair<int64_t, int64_t>> p;
    for (size_t k = 0; k < s.scene().bonds.size(); ++k)
      p.insert(std::minmax(s.scene().beads.gid[s.scene().bonds.i[k]],
                           s.scene().beads.gid[s.scene().bonds.j[k]]));
    return p;
  };
  EXPECT_EQ(bonded(s1), bonded(s2));
  // Bonded pairs no longer interact by contact.
  for (size_t n = 0; n < s1.neighbors().size(); ++n)
    EXPECT_FALSE(bonded(s1).count(std::minmax(s1.scene().beads.gid[s1.neighbors().i[n]],
                                              s1.scene().beads.gid[s1.neighbors().j[n]])));
}

// A bond formed at a loaded contact takes over the contact's elastic force, its normal part and
// its friction spring (FibreBondSpec::handover): the force and torque on every bead are the same
// just before and after bonding, to round-off. Without the handover the bonded pairs' force
// vanishes.
TEST(FibreBonding, HandoverKeepsEveryBeadsForceAndTorque) {
  const auto loaded = []() {
    System s = hand_made();
    s.edit().materials[0].friction = 0.5;
    s.edit().materials[0].restitution = 1;  // no dashpot: the contact force is its elastic part
    s.edit_contact().friction = true;
    s.set_up();
    // Slide the second bead of each pair across the first (and turn it) for two steps, a sixth
    // of the contact's half period, to load the friction springs; then stop every bead.
    for (size_t k = 1; k < s.scene().beads.size(); k += 2) {
      s.drive().beads.v[k] = Vec3(0, 3, -2);
      s.drive().beads.w[k] = Vec3(0, 0, 5e4);
    }
    s.run(2);
    for (size_t k = 0; k < s.scene().beads.size(); ++k)
      s.drive().beads.v[k] = s.drive().beads.w[k] = Vec3::Zero();
    s.compute_forces();
    return s;
  };
  const System before = loaded();
  double largest = 0, tangential = 0;
  for (size_t k = 0; k < before.scene().beads.size(); ++k) {
    largest = std::max(largest, before.scene().beads.f[k].norm());
    tangential = std::max(tangential, std::fabs(before.scene().beads.f[k].y()));
  }
  ASSERT_GT(largest, 0.0);
  ASSERT_GT(tangential, 1e-3 * largest);  // the friction springs carry load
  for (const bool handover : {true, false}) {
    System s = loaded();
    FibreBondSpec b = spec();
    b.handover = handover;
    const BondingResult r = create_fibre_bonds(s, {}, b);
    ASSERT_EQ(r.created, 3u);
    s.compute_forces();
    double df = 0, dt = 0;
    for (size_t k = 0; k < s.scene().beads.size(); ++k) {
      df = std::max(df, (s.scene().beads.f[k] - before.scene().beads.f[k]).norm());
      dt = std::max(dt, (s.scene().beads.t[k] - before.scene().beads.t[k]).norm());
    }
    if (handover) {
      EXPECT_LT(df, 1e-9 * largest);
      EXPECT_LT(dt, 1e-9 * largest * a);
      EXPECT_GT(r.carried, largest);
    } else {
      EXPECT_GT(df, 0.5 * largest);
      EXPECT_EQ(r.carried, 0.0);
    }
  }
}
