// Periodic boundaries and energy conservation of undamped scenes.
#include "network_fixture.hpp"
#include <gtest/gtest.h>

using namespace fibredem;

using fibredem::testing::network;

namespace {
const double a = 10e-6;  // fibre radius [m] of the network
}  // namespace

// A fibre across the periodic boundary behaves as one inside: the same network shifted by half
// the box gives the same motion (positions equal modulo the box to 1e-9 of a radius).
TEST(Periodic, FibreAcrossBoundaryBehavesAsInside) {
  System inside = network(6, 12, Vec3::Zero(), 42, Scheme::VelocityVerlet);
  System shifted = network(6, 12, Vec3(200e-6, 200e-6, 0), 42, Scheme::VelocityVerlet);
  inside.edit_integration().sort_every = shifted.edit_integration().sort_every = 0;
  inside.set_up();
  shifted.edit_integration().dt = inside.integration().dt;
  shifted.set_up();
  int crossing = 0;
  for (size_t k = 0; k + 1 < shifted.scene().beads.size(); ++k)
    if (shifted.scene().beads.fibre[k] == shifted.scene().beads.fibre[k + 1] &&
        (shifted.scene().beads.x[k + 1] - shifted.scene().beads.x[k]).norm() > 100e-6)
      ++crossing;
  ASSERT_GT(crossing, 0) << "no fibre crosses the boundary in the shifted scene";
  inside.run(3000);
  shifted.run(3000);
  double worst = 0;
  for (size_t k = 0; k < inside.scene().beads.size(); ++k) {
    const Vec3 d = inside.scene().domain.minimum_image(
        shifted.scene().beads.x[k] - inside.scene().beads.x[k] - Vec3(200e-6, 200e-6, 0));
    worst = std::max(worst, d.norm());
  }
  EXPECT_LT(worst, 1e-9 * a);
  const Energies ei = inside.energies(), es = shifted.energies();
  EXPECT_NEAR(es.contact_normal, ei.contact_normal, 1e-9 * ei.total());
}

// Undamped vibrating network with contacts over 10⁶ steps at the default step: symplectic
// integrators keep the energy error bounded, with no drift. Velocity Verlet: |E/E0 − 1| < 1 %.
// Symplectic Euler evaluates E with velocities half a step off the positions, an O(ω dt)
// fluctuation of the stiff modes' share: |E/E0 − 1| < 10 %. Both: drift of the mean between the
// first and last tenth of the run < 0.5 %. With 4 bond sub-steps (symplectic Euler, a 4 times
// longer step, 10⁶ steps): the same bounds.
struct Integrator {
  Scheme scheme;
  int bond_substeps;
};
class EnergyDrift : public ::testing::TestWithParam<Integrator> {};

TEST_P(EnergyDrift, BoundedOverAMillionSteps) {
  System s = network(4, 8, Vec3::Zero(), 7, GetParam().scheme, GetParam().bond_substeps);
  s.set_up();
  const double E0 = s.energies().total();
  double worst = 0, first = 0, last = 0;
  const int blocks = 100;
  for (int block = 0; block < blocks; ++block) {
    s.run(10000);
    const double e = s.energies().total() / E0 - 1;
    worst = std::max(worst, std::fabs(e));
    if (block < blocks / 10) first += e / (blocks / 10);
    if (block >= blocks - blocks / 10) last += e / (blocks / 10);
  }
  RecordProperty("max_relative_energy_error", std::to_string(worst));
  RecordProperty("relative_drift", std::to_string(last - first));
  EXPECT_LT(worst, GetParam().scheme == Scheme::VelocityVerlet ? 1e-2 : 1e-1);
  EXPECT_LT(std::fabs(last - first), 5e-3);
}

INSTANTIATE_TEST_SUITE_P(Schemes, EnergyDrift,
                         ::testing::Values(Integrator{Scheme::SymplecticEuler, 1},
                                           Integrator{Scheme::VelocityVerlet, 1},
                                           Integrator{Scheme::SymplecticEuler, 4}));
