// Time stepping settings: symplectic Euler (as ESyS-Particle) or velocity Verlet; damping; the
// critical time step and the stability monitor.
#pragma once
#include "fibredem/types.hpp"
#include <algorithm>

namespace fibredem {

enum class Scheme { SymplecticEuler, VelocityVerlet };
// The schemes as the case key integration.scheme names them.
inline const std::vector<Option<Scheme>>& schemes() {
  static const std::vector<Option<Scheme>> all = {{"symplectic_euler", "as ESyS",
                                                   Scheme::SymplecticEuler},
                                                  {"velocity_verlet", "", Scheme::VelocityVerlet}};
  return all;
}

struct IntegrationSettings {
  Scheme scheme = Scheme::SymplecticEuler;
  double dt = 0;              // [s]; 0: safety × critical step (then auto_dt is set)
  bool auto_dt = false;       // dt follows the critical step at every set-up
  double safety = 0.25;       // fraction of the critical step used when dt is automatic
  double global_damping = 0;  // α [1/s]: F −= α m v, T −= α I ω (mass-proportional, as ESyS)
  double local_damping = 0;   // α_l: F_k −= α_l |F_k| sign(v_k) (Cundall non-viscous)
  int check_every = 100;      // steps between stability checks
  double max_step_fraction =
      0.2;                // a bead moving more than this × its radius in one step is unstable
  int sort_every = 1000;  // steps between spatial sorts (0: never)
  int threads = 0;        // OpenMP threads; 0: OMP_NUM_THREADS if set, else 1
  // Multiple time stepping (the impulse method, r-RESPA: Tuckerman, Berne & Martyna 1992): the
  // bond forces are integrated on dt / bond_substeps, everything else (contacts, walls, gravity,
  // damping, drag and the other force hooks, the neighbour list) on dt. 1: one step for all.
  int bond_substeps = 1;

  // Why these settings cannot step with bond sub-steps, or "" when they can: a count below 1,
  // or sub-steps with velocity Verlet or local damping.
  std::string substep_conflict() const {
    if (bond_substeps < 1) return "integration.bond_substeps must be ≥ 1";
    if (bond_substeps == 1) return "";
    if (scheme != Scheme::SymplecticEuler)
      return "integration.bond_substeps > 1 steps the impulse method in its kick–drift form: use "
             "scheme = \"symplectic_euler\" (velocity Verlet with sub-steps is the same "
             "trajectory, its velocities offset by half a kick)";
    if (local_damping > 0)
      return "integration.local_damping needs the whole force of a step, which bond sub-steps "
             "split: use global_damping, or bond_substeps = 1";
    return "";
  }
};

// Multiple time stepping is stable and free of the impulse method's resonances while the outer
// step stays below a third of the shortest bond period T = 2π/ω_max: dt ω_max < 2π/3 (the
// nonlinear resonance of order 3; linear resonance comes at dt ω = π; Ma, Izaguirre & Skeel,
// SIAM J. Sci. Comput. 24 (2003) 1951). With the Gershgorin bound ω_G ≥ ω_max behind the critical
// step dt_c = 2/ω_G, that is dt ≤ (π/3) dt_c of the bonds.
inline constexpr double kResonanceStep = 1.0471975511965976;  // π/3

// The critical step and the interaction that sets it.
struct TimeStepEstimate {
  double dt_critical = kInfinity;
  std::string limited_by;  // e.g. "bond 12 (beads 3–4), bending mode"
  int64_t bead_gid = -1;
  // With bond sub-steps: the bound on the outer step from the bonds' resonance (kResonanceStep ×
  // their critical step), which no safety factor scales. Infinite with one step for all forces.
  double dt_resonance = kInfinity;
  double safe_step(double safety) const { return std::min(safety * dt_critical, dt_resonance); }
};

// The forces an estimate of the critical step covers.
enum class StepForces { All, Bonds, AllButBonds };

}  // namespace fibredem
