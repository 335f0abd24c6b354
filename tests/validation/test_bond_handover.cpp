// Bonding under load: bonds formed at the contacts of a network held under a platen take over
// the contacts' elastic forces (FibreBondSpec::handover), so the platen force does not jump and
// the bonding itself breaks no bond; without the handover the bonded contacts' forces vanish at
// once and the shock breaks weak bonds.
#include "woodpile_fixture.hpp"
#include <algorithm>
#include <gtest/gtest.h>

using namespace fibredem;
using fibredem::testing::Woodpile;
using fibredem::testing::woodpile;

namespace {

struct Bonded {
  size_t created = 0;
  size_t overloaded = 0;  // contacts not bonded: the bond could not carry their force
  size_t first = 0;       // bonds broken at the first force evaluation
  size_t broken = 0;      // by the end of the hold
  double jump = 0;  // the largest change of the platen force over the hold, / its value before
};

// The unbonded woodpile compressed by 25 % at 1000 /s and held for 50 µs (it rings down); its
// touching pairs bonded (E_b = 10 GPa as cases/demo, normal and shear strength `strength`; none
// with strength 0) and held for 50 µs more.
Bonded bond_under_platen(bool handover, double strength) {
  Woodpile w = woodpile(1, false);
  System& s = w.s;
  const double rate = 1000, hold = 0.05 / rate;
  s.drive().walls[w.top].velocity = Vec3(0, 0, -rate * w.h0);
  while (s.scene().time < 0.25 / rate) s.step_once();
  s.drive().walls[w.top].velocity = Vec3::Zero();
  const double t1 = s.scene().time;
  while (s.scene().time < t1 + hold) s.step_once();
  const double before = s.scene().walls[w.top].force.z();
  FibreBondSpec spec;
  spec.youngs_modulus = 10e9;
  spec.shear_modulus = 3.8e9;
  spec.Fr0 = spec.Fs0 = strength;
  spec.handover = handover;
  Bonded out;
  if (strength > 0) {
    const BondingResult r = create_fibre_bonds(s, {}, spec);
    out.created = r.created;
    out.overloaded = r.overloaded;
  }
  s.compute_forces();
  out.first = s.scene().broken_bonds.size();
  const double t2 = s.scene().time;
  while (s.scene().time < t2 + hold) {
    s.step_once();
    out.jump = std::max(out.jump, std::fabs(s.scene().walls[w.top].force.z() / before - 1));
  }
  out.broken = s.scene().broken_bonds.size();
  return out;
}

}  // namespace

// Unbreakable bonds: with the handover the platen force moves by 0.59 % over the hold (0.48 %
// without bonding: the pile still rings), without it by 38.8 % as the bonded contacts let go.
// Bonds of 3 mN: with the handover 4 of the 46 contacts carry more friction than a bond could and
// stay contacts, and none of the 42 bonds breaks; without it 12 of 46 break in the shock.
TEST(BondHandover, BondingUnderThePlatenIsNoShock) {
  const Bonded alone = bond_under_platen(true, 0);
  const Bonded kept = bond_under_platen(true, 1), dropped = bond_under_platen(false, 1);
  RecordProperty("jump_without_bonding", std::to_string(alone.jump));
  RecordProperty("jump_with_handover", std::to_string(kept.jump));
  RecordProperty("jump_without_handover", std::to_string(dropped.jump));
  ASSERT_GT(kept.created, 20u);
  EXPECT_EQ(kept.broken, 0u);
  EXPECT_LT(alone.jump, 0.01);
  EXPECT_LT(kept.jump, 2 * alone.jump);
  EXPECT_GT(dropped.jump, 0.2);

  const Bonded weak = bond_under_platen(true, 3e-3), shocked = bond_under_platen(false, 3e-3);
  RecordProperty("broken_with_handover", std::to_string(weak.broken));
  RecordProperty("broken_without_handover", std::to_string(shocked.broken));
  EXPECT_GT(weak.overloaded, 0u);
  EXPECT_EQ(weak.created + weak.overloaded, kept.created);
  EXPECT_EQ(weak.first, 0u);
  EXPECT_EQ(shocked.overloaded, 0u);
  EXPECT_LT(weak.broken, shocked.broken);
}
