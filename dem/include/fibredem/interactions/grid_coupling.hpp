// The DEM side of the exchange with a CFD solver on a uniform grid (docs/coupling.md,
// "Exchange", (C1)-(C5)). At the start of each fluid step the fluid velocity is interpolated with
// the void-fraction kernel's weights at every drag site (segment midpoints, loose beads) and held
// over the DEM sub-steps, with the void fraction of the beads there; after them the void
// fraction, the drag coefficient K_sl and the drag reaction are spread back from the same sites
// with the same weights, so the momentum the fluid receives is minus the beads' drag impulse to
// round-off. A segment in a mat reads instead the superficial velocity averaged over many fibre
// spacings, and its drag reaction goes back through the transpose of that average (G12).
#pragma once
#include "fibredem/interactions/fluid_drag.hpp"
#include "fibredem/interactions/fluid_solver.hpp"
#include "fibrecfd/void_fraction.hpp"

namespace fibredem {

class GridCoupling {
 public:
  // Throws Error when the DEM domain does not fit the grid (periodic axes must match it). The
  // mat's solid fraction (drag.mat()) is measured on a grid of its own, of cells no larger than
  // mat_cell[a] [m] on axis a (mat_fraction.hpp).
  GridCoupling(const Scene& s, const FluidGrid& grid, const FluidDrag& drag,
               double kernel_width_factor, const Vec3& mat_cell);

  // Starts a fluid step: the velocity (3 per cell) the DEM sees until the next call, interpolated
  // at the drag sites of `s` as it is now.
  void set_fluid_velocity(std::vector<double> u, const Scene& s);
  // Force hook: buoyancy and drag on the beads, the drag impulse accumulated for the exchange.
  void apply(Scene& s, double dt);
  // The drag on the beads [N] summed over the sites, in the last apply.
  const Vec3& drag() const { return drag_sum_; }
  // The mat at the start of the step: the mean φ_o over the fibre segments in it (φ_o ≥ 0.01) and
  // the mean fibre spacing there, a √(π/φ_o) [m]; zeros without a mat.
  struct Mat {
    double solid_fraction = 0, spacing = 0;
  };
  Mat mat(const Scene& s) const;
  // The half-width [m] of the average (G12) the mat's segments read the flow with at the start of
  // the step: kMatAverageSpacings mean fibre spacings; 0 without a mat.
  double mat_average_half_width() const { return mat_width_; }
  static constexpr double kMatAverageSpacings = 8;
  // The fields for the fluid after `interval` [s] of sub-steps since set_fluid_velocity.
  ExchangeFields exchange(const Scene& s, double interval, const Exchange& what);

  const fibrecfd::VoidFractionGrid& grid() const { return grid_; }

 private:
  // A drag site over one fluid step: where the velocity was interpolated, that velocity, and the
  // drag impulse and ∫β dt accumulated over the sub-steps.
  struct Site {
    Vec3 point;
    FluidDrag::Local fluid;
    Vec3 impulse;
    double beta_dt;
    bool averaged;  // reads (and spreads its drag at) the mat's average (G12)
  };
  Site& site(const FluidDrag::Site& s);  // adds a site that appeared during the step
  bool in_mat(const FluidDrag::Site& x) const;
  FluidDrag::Local fluid_at(const FluidDrag::Site& x) const;
  void fill_spin();
  void set_mat_velocity(const Scene& s);
  static constexpr double kInMat = 0.01;  // φ_o from which a segment is in a mat
  fibrecfd::VoidFractionGrid grid_;
  FluidDrag drag_;
  std::vector<Vec3> u_;
  std::vector<double> eps_;  // per cell, at the start of the step; 1 unless the drag uses it
  Vec3 mat_cell_;
  std::vector<double> mat_phi_;  // by bond gid: φ_o at the start of the step (mat_fraction.hpp)
  std::vector<Vec3> mat_u_;      // per cell: the average (G12) of εu; empty without a mat
  double mat_width_ = 0;
  std::vector<Vec3> spin_;       // per cell: half the vorticity of u_ (central differences)
  std::vector<Vec3> bead_spin_;  // by bead gid, interpolated at the start of the step
  std::vector<Site> sites_;
  Vec3 drag_sum_ = Vec3::Zero();
  std::vector<int> bond_slot_, bead_slot_;  // by gid: index into sites_, or −1
};

}  // namespace fibredem
