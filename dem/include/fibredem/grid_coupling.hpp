// The DEM side of the exchange with a CFD solver on a uniform grid (docs/coupling.md,
// "Exchange", (C1)-(C5)): drag from the fluid velocity interpolated at segment midpoints and
// loose beads with the void-fraction kernel's weights, and, after the sub-steps of one fluid step,
// the void fraction, the drag coefficient K_sl and the drag reaction spread back with the same
// weights, so the momentum the fluid receives is minus the beads' drag impulse to round-off.
#pragma once
#include "fibredem/fluid_drag.hpp"
#include "fibredem/fluid_solver.hpp"
#include "fibrecfd/void_fraction.hpp"

namespace fibredem {

class GridCoupling {
 public:
  // Throws Error when the DEM domain does not fit the grid (periodic axes must match it).
  GridCoupling(const System& s, const FluidGrid& grid, const FluidDrag& drag,
               double kernel_width_factor);

  // Starts a fluid step: the velocity (3 per cell) the DEM sees until the next call.
  void set_fluid_velocity(std::vector<double> u);
  // Force hook: buoyancy and drag on the beads, the drag impulse accumulated for the exchange.
  void apply(System& s);
  // The fields for the fluid after `interval` [s] of sub-steps since set_fluid_velocity.
  ExchangeFields exchange(const System& s, double interval, const Exchange& what);

  const fibrecfd::VoidFractionGrid& grid() const { return grid_; }

 private:
  Vec3 velocity_at(const Vec3& x) const;
  ExchangeFields exchange_fields(const System& s, double interval, const Exchange& what);
  fibrecfd::VoidFractionGrid grid_;
  FluidDrag drag_;
  std::vector<Vec3> u_;
  // Drag impulses and β dt, recorded at the points the velocity was interpolated at.
  struct Record {
    Vec3 point, impulse;
    double beta_dt;
  };
  std::vector<Record> records_;
};

}  // namespace fibredem
