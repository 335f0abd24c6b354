// Multiple time stepping (integration.bond_substeps): the bonds on an inner step, everything else
// on the outer one. Checked against the single step: the step it chooses and refuses, a frictional
// quasi-static compression of a bonded fibre network, and where an undamped network goes unstable
// (its energy over 10⁶ steps: test_periodic_and_energy.cpp).
#include "fibredem/integrate/system.hpp"
#include "network_fixture.hpp"
#include "woodpile_fixture.hpp"
#include <algorithm>
#include <gtest/gtest.h>

using namespace fibredem;
using fibredem::testing::network;
using fibredem::testing::softwood;
using fibredem::testing::Woodpile;
using fibredem::testing::woodpile;

namespace {

const double a = 10e-6;

// A straight 20-bead fibre (a = 10 µm) lying on a wall; linear contacts with friction.
System fibre_on_wall(int substeps) {
  System s;
  s.edit().add_material(softwood(0.5, 0.3));
  std::vector<Vec3> c;
  for (int k = 0; k < 20; ++k) c.push_back(Vec3(2 * a * k, 0, 1.001 * a));
  s.edit().add_fibre(c, a, 0);
  PlaneWall wall;
  s.edit().walls = {wall};
  s.edit().domain.lo = Vec3::Constant(-1e-3);
  s.edit().domain.hi = Vec3::Constant(1e-3);
  s.edit_contact().normal = NormalLaw::Linear;
  s.edit_contact().friction = true;
  s.edit_integration().bond_substeps = substeps;
  return s;
}

// The platen stress at every 0.01 of strain to 0.15 at ε̇ = 1000 /s, and the steps taken.
std::pair<std::vector<double>, int64_t> compression(Woodpile w, double rate = 1000) {
  w.s.drive().walls[w.top].velocity = Vec3(0, 0, -rate * w.h0);
  std::vector<double> stress;
  const double t0 = w.s.scene().time;
  for (int k = 1; k <= 15; ++k) {
    while (w.s.scene().time - t0 < 0.01 * k / rate) w.s.step_once();
    stress.push_back(w.s.scene().walls[w.top].force.z() / w.area);
  }
  return {stress, w.s.scene().step};
}

}  // namespace

// Auto dt with n sub-steps: safety × the contacts' critical step, at most n × safety × the bonds'
// and the bonds' resonance bound (π/3 of their critical step); a dt past either is refused, and
// so are velocity Verlet and local damping with sub-steps.
TEST(BondSubsteps, StepIsTheOuterLimitAndItsBoundsAreEnforced) {
  System one = fibre_on_wall(1);
  one.set_up();
  const TimeStepEstimate bonds = one.estimate_time_step(StepForces::Bonds),
                         rest = one.estimate_time_step(StepForces::AllButBonds),
                         all = one.estimate_time_step();
  ASSERT_LT(bonds.dt_critical, rest.dt_critical);
  EXPECT_NEAR(one.dt(), 0.25 * all.dt_critical, 1e-12 * all.dt_critical);
  EXPECT_LE(all.dt_critical, bonds.dt_critical);
  for (int n : {2, 4, 8}) {
    System s = fibre_on_wall(n);
    s.set_up();
    const double expected = std::min({0.25 * rest.dt_critical, n * 0.25 * bonds.dt_critical,
                                      kResonanceStep * bonds.dt_critical});
    EXPECT_NEAR(s.dt(), expected, 1e-12 * expected) << n << " sub-steps";
    EXPECT_LE(s.dt() / n, 0.25 * bonds.dt_critical * (1 + 1e-12));
  }
  // The contacts of this fibre allow more than four times the bonds' step: with four sub-steps
  // the outer step is four times the single step.
  System four = fibre_on_wall(4);
  four.set_up();
  EXPECT_GT(four.dt(), 3.9 * one.dt());

  System past = fibre_on_wall(8);
  past.edit_integration().dt = 1.1 * kResonanceStep * bonds.dt_critical;
  past.edit_integration().auto_dt = false;
  try {
    past.set_up();
    ADD_FAILURE() << "a step past the resonance bound was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("resonate"), std::string::npos) << e.what();
  }
  System verlet = fibre_on_wall(4);
  verlet.edit_integration().scheme = Scheme::VelocityVerlet;
  EXPECT_THROW(verlet.set_up(), Error);
  System local = fibre_on_wall(4);
  local.edit_integration().local_damping = 0.1;
  EXPECT_THROW(local.set_up(), Error);
  System none = fibre_on_wall(0);
  EXPECT_THROW(none.set_up(), Error);
}

// The woodpile compressed to 15 % at 1000 /s with the bonds on four sub-steps of a four times
// longer step gives the single step's stress curve: every recorded stress within 1 % of the
// largest (measured 0.14 %; the single step at half its step: 0.01 %), with a quarter of the
// contact evaluations. The other forces read the step's mean velocity; fed the last sub-step's
// velocity instead, the contact dashpots and friction springs alias the bond vibrations and the
// curve moves by 4.7 %.
TEST(BondSubsteps, BondedNetworkCompressionGivesTheSingleStepCurve) {
  const auto [one, one_steps] = compression(woodpile(1));
  const auto [four, four_steps] = compression(woodpile(4));
  const double top = *std::max_element(one.begin(), one.end());
  ASSERT_GT(top, 0.0);
  double worst = 0;
  for (size_t k = 0; k < one.size(); ++k)
    worst = std::max(worst, std::fabs(four[k] - one[k]) / top);
  RecordProperty("max_difference", std::to_string(worst));
  EXPECT_LT(worst, 1e-2);
  EXPECT_LE(4 * four_steps, one_steps + 4);
}

// Where the undamped network of test_periodic_and_energy.cpp goes unstable (energy over 20,000 steps, dt set
// past set-up's bounds): with two sub-steps at 2.8 dt_c(bonds), where the sub-step (1.4) is past
// the bonds' own limit (a chain blows up at 1.31 dt_c: docs/stability.md); with eight sub-steps
// not at 2 dt_c(bonds), past the resonance bound (π/3) by 1.9 times: this scene's contacts are
// too weak to drive a resonance, and the bound is a margin, not the limit.
TEST(BondSubsteps, UnstableWhereTheSubstepIsPastTheBondLimit) {
  const auto energy_growth = [](int n, double ratio) {
    System s = network(4, 8, Vec3::Zero(), 7, Scheme::SymplecticEuler, n);
    s.set_check_every(0);
    s.set_up();
    s.set_dt(ratio * s.estimate_time_step(StepForces::Bonds).dt_critical);
    const double E0 = s.energies().total();
    double worst = 0;
    for (int block = 0; block < 40; ++block) {
      s.run(500);
      const double e = s.energies().total() / E0 - 1;
      if (!std::isfinite(e)) return kInfinity;
      worst = std::max(worst, std::fabs(e));
    }
    return worst;
  };
  EXPECT_GT(energy_growth(2, 2.8), 10.0);
  EXPECT_LT(energy_growth(8, 2.0), 0.1);
}
