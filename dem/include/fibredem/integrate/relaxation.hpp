// Energy-minimising relaxation to a force balance: FIRE, the fast inertial relaxation engine
// (Bitzek, Koskinen, Gähler, Moseler, Gumbsch, PRL 97, 170201 (2006)), on the translations and
// rotations of the free beads. Kinematic beads and walls are held where they are. The equations
// and parameters are in docs/model.md §7.
#pragma once
#include "fibredem/integrate/system.hpp"

namespace fibredem {

struct RelaxSettings {
  // Converged when max_i |F_i| and max_i |T_i|/a_i over the free beads are ≤ tolerance × scale.
  double tolerance = 1e-6;
  // The force scale [N]; 0: the largest force on any bead or wall at the start (the load).
  double force_scale = 0;
  int64_t max_iterations = 1000000;  // force evaluations before an Error
  // FIRE parameters (Bitzek et al. 2006, their standard values).
  int n_min = 5;       // N_min: steps with P > 0 before dt grows and α shrinks
  double f_inc = 1.1;  // dt ← min(f_inc dt, dt_max)
  double f_dec = 0.5;  // on P ≤ 0: dt ← f_dec dt, v ← 0, α ← α_start
  double alpha_start = 0.1;
  double f_alpha = 0.99;  // α ← f_α α
  // dt_0 [s]; 0: a tenth of the estimated critical step dt_c, so that dt_max is dt_c (a larger
  // dt_max lets the stiffest modes grow between the uphill checks, and FIRE stalls).
  double dt_start = 0;
  double dt_max_factor = 10;  // dt_max = dt_max_factor × dt_0
};

struct RelaxResult {
  int64_t force_evaluations = 0;
  double residual = 0;     // the largest residual force (or torque / radius) at the end [N]
  double force_scale = 0;  // the scale the tolerance was relative to [N]
};

// Relaxes the set-up system to a force balance by FIRE in pseudo-time: time and step do not
// advance, walls do not move, kinematic beads stay put (their and the walls' velocities are
// treated as zero during the relaxation and restored after it). Global and local damping are
// off during the relaxation (FIRE is the damping); the free beads end at rest and beads.f, beads.t
// and the wall forces are those of the relaxed state. Contact histories follow the pseudo-time
// displacements. Throws Error if the residual is above the tolerance after max_iterations force
// evaluations, naming the bead with the largest residual.
RelaxResult relax(System& s, const RelaxSettings& settings = {});

}  // namespace fibredem
