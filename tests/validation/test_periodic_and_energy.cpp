// Periodic boundaries and energy conservation of undamped scenes.
#include "fibredem/integrate/system.hpp"
#include <gtest/gtest.h>
#include <random>

using namespace fibredem;

namespace {

const double a = 10e-6;

// A small network: `n` straight fibres of `beads` beads at random heights and orientations in a
// periodic box, with random initial velocities; Hertz contacts, no friction, restitution 1.
System network(int n, int beads, const Vec3& shift, unsigned seed, Scheme scheme) {
  System s;
  Material m;
  m.youngs_modulus = 30e9;
  m.shear_modulus = 11.5e9;
  m.transverse_modulus = 1.1e9;
  m.restitution = 1.0;
  m.friction = 0.0;
  s.edit().add_material(m);
  s.edit().domain.lo = Vec3(0, 0, 0);
  s.edit().domain.hi = Vec3(400e-6, 400e-6, 200e-6);
  s.edit().domain.periodic[0] = s.edit().domain.periodic[1] = true;
  s.edit().domain.periodic[2] = true;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int f = 0; f < n; ++f) {
    const Vec3 start(400e-6 * u(rng), 400e-6 * u(rng), 30e-6 + 140e-6 * f / std::max(1, n - 1));
    const double phi = 2 * kPi * u(rng);
    std::vector<Vec3> centres;
    for (int k = 0; k < beads; ++k)
      centres.push_back(start + shift + 2 * a * k * Vec3(std::cos(phi), std::sin(phi), 0));
    const int first = static_cast<int>(s.scene().beads.size());
    s.edit().add_fibre(centres, a, 0);
    for (int k = 0; k < beads; ++k)
      s.edit().beads.v[first + k] = Vec3(u(rng) - 0.5, u(rng) - 0.5, 2 * (u(rng) - 0.5)) * 0.05;
  }
  s.edit_contact().normal = NormalLaw::Hertz;
  s.edit_contact().friction = false;
  s.edit_integration().scheme = scheme;
  return s;
}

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
// first and last tenth of the run < 0.5 %.
class EnergyDrift : public ::testing::TestWithParam<Scheme> {};

TEST_P(EnergyDrift, BoundedOverAMillionSteps) {
  System s = network(4, 8, Vec3::Zero(), 7, GetParam());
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
  EXPECT_LT(worst, GetParam() == Scheme::VelocityVerlet ? 1e-2 : 1e-1);
  EXPECT_LT(std::fabs(last - first), 5e-3);
}

INSTANTIATE_TEST_SUITE_P(Schemes, EnergyDrift,
                         ::testing::Values(Scheme::SymplecticEuler, Scheme::VelocityVerlet));
