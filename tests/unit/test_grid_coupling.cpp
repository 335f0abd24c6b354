// The DEM side of the CFD exchange (grid_coupling.hpp): what the fluid receives balances what the
// beads received, to round-off ("drag on beads equals minus the fluid source each step").
#include "fibredem/interactions/grid_coupling.hpp"
#include "fibredem/integrate/system.hpp"
#include <gtest/gtest.h>
#include <random>

using namespace fibredem;

namespace {

// Two fibres and three loose spheres in a box periodic in x, no contacts, no gravity: the beads'
// momentum changes only by drag (bond forces cancel in pairs).
System scene() {
  System s;
  Material m;
  m.density = 1500;
  const int mat = s.edit().add_material(m);
  s.edit().domain.lo = Vec3(0, 0, 0);
  s.edit().domain.hi = Vec3(2e-3, 1e-3, 1e-3);
  s.edit().domain.periodic[0] = true;
  const double a = 15e-6;
  std::vector<Vec3> f1, f2;
  for (int k = 0; k < 12; ++k) {
    f1.push_back(Vec3(1.85e-3 + 2 * a * k, 0.4e-3, 0.5e-3));  // crosses the periodic boundary
    f2.push_back(Vec3(0.3e-3, 0.2e-3 + 1.4 * a * k, 0.3e-3 + 1.4 * a * k));
  }
  s.edit().add_fibre(f1, a, mat);
  s.edit().add_fibre(f2, a, mat);
  for (int k = 0; k < 3; ++k)
    s.edit().add_fibre({Vec3(0.5e-3 + 0.4e-3 * k, 0.7e-3, 0.6e-3)}, 20e-6, mat);
  s.edit_contact().normal = NormalLaw::None;
  return s;
}

FluidGrid grid() {
  FluidGrid g;
  g.lo = {0, 0, 0};
  g.hi = {2e-3, 1e-3, 1e-3};
  g.cells = {8, 4, 4};
  g.periodic = {true, false, false};
  return g;
}

std::vector<double> random_velocity(size_t cells) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<double> v(3 * cells);
  for (double& x : v) x = u(rng);
  return v;
}

}  // namespace

TEST(GridCoupling, FluidSourceIsMinusTheBeadsDragImpulse) {
  System s = scene();
  const FluidDrag drag(s.scene(), FluidDrag::Law::Segment, 1.2, 1.8e-5, false);
  GridCoupling c(s.scene(), grid(), drag, 1.5, Vec3(1e-4, 1e-4, 25e-6));
  s.push_force_hook({[&c](const HookStep& h) { c.apply(h.scene, h.dt); }});
  s.set_up();
  for (int fluid_step = 0; fluid_step < 3; ++fluid_step) {
    c.set_fluid_velocity(random_velocity(grid().size()), s.scene());
    Vec3 p0 = Vec3::Zero(), p1 = Vec3::Zero();
    for (size_t i = 0; i < s.scene().beads.size(); ++i)
      p0 += s.scene().beads.mass[i] * s.scene().beads.v[i];
    const int substeps = 50;
    const double t0 = s.scene().time;
    s.run(substeps);
    for (size_t i = 0; i < s.scene().beads.size(); ++i)
      p1 += s.scene().beads.mass[i] * s.scene().beads.v[i];
    const double interval = s.scene().time - t0;
    const ExchangeFields f = c.exchange(s.scene(), interval, Exchange{});
    Vec3 fluid = Vec3::Zero();
    for (size_t k = 0; k < grid().size(); ++k)
      for (int a = 0; a < 3; ++a)
        fluid[a] += f.drag_source[3 * k + a] * c.grid().cell_volume() * interval;
    ASSERT_GT((p1 - p0).norm(), 0);
    EXPECT_LT((fluid + (p1 - p0)).norm(), 1e-11 * (p1 - p0).norm()) << fluid_step;
  }
}

TEST(GridCoupling, VoidFractionHoldsTheBeadVolume) {
  System s = scene();
  const FluidDrag drag(s.scene(), FluidDrag::Law::Segment, 1.2, 1.8e-5, false);
  GridCoupling c(s.scene(), grid(), drag, 1.5, Vec3(1e-4, 1e-4, 25e-6));
  s.set_up();
  const ExchangeFields f = c.exchange(s.scene(), 1e-6, Exchange{});
  double solid = 0, beads = 0;
  for (double e : f.void_fraction) solid += (1 - e) * c.grid().cell_volume();
  for (size_t i = 0; i < s.scene().beads.size(); ++i) beads += s.scene().beads.mass[i] / 1500;
  EXPECT_NEAR(solid, beads, 1e-12 * beads);
  Exchange none;
  none.voidfraction = none.momentum = false;
  const ExchangeFields g = c.exchange(s.scene(), 1e-6, none);
  for (size_t k = 0; k < grid().size(); ++k) {
    EXPECT_EQ(g.void_fraction[k], 1.0);
    EXPECT_EQ(g.drag_coefficient[k], 0.0);
  }
}

TEST(GridCoupling, RefusesADomainThatDoesNotFitTheMesh) {
  System s = scene();
  const FluidDrag drag(s.scene(), FluidDrag::Law::Segment, 1.2, 1.8e-5, false);
  FluidGrid g = grid();
  g.periodic[0] = false;
  EXPECT_THROW(GridCoupling(s.scene(), g, drag, 1.5, Vec3(1e-4, 1e-4, 25e-6)), Error);
  g = grid();
  g.hi[0] = 3e-3;
  EXPECT_THROW(GridCoupling(s.scene(), g, drag, 1.5, Vec3(1e-4, 1e-4, 25e-6)), Error);
  g = grid();
  g.hi[2] = 0.5e-3;
  EXPECT_THROW(GridCoupling(s.scene(), g, drag, 1.5, Vec3(1e-4, 1e-4, 25e-6)), Error);
}
