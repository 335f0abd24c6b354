// Drag and buoyancy from an embedded flow that needs no CFD (forming without OpenFOAM): a uniform
// superficial fluid velocity toward the wire. Fibres feel the anisotropic slender-segment drag of
// cfd_coupling (per bond, half to each end bead), in a mat with its dense branch (G9) at the solid
// fraction of the other fibres and the interstitial velocity U / (1 − φ_o) (docs/coupling.md,
// (G10)); loose beads a sphere law (fluid_drag.hpp).
#pragma once
#include "fibredem/interactions/fluid_drag.hpp"
#include "fibredem/interactions/force_hook.hpp"

namespace fibredem {

struct EmbeddedFlow {
  Vec3 velocity = Vec3::Zero();  // superficial fluid velocity [m/s]
  double density = 1.2;          // fluid density [kg/m³] (air)
  double viscosity = 1.8e-5;     // dynamic viscosity [Pa s] (air)
  FluidDrag::Law drag = FluidDrag::Law::Segment;
  // Loose beads (and all beads with drag = Sphere); the flow is dilute for them (ε = 1).
  fibrecfd::SphereDragLaw sphere_law = fibrecfd::SphereDragLaw::SchillerNaumann;
  bool rotation = false;  // rotational Stokes drag of each bead (fluid_drag.hpp, (R1))
  bool buoyancy = true;   // −ρ_f V g on each bead (V = bead mass / wall density)
  // The mat's branch of the segment law: φ_o on a grid of cells of edge at most `mat_cell` [m]
  // in x and y and `mat_cell_z` in z (mat_fraction.hpp), measured again every `mat_refresh`
  // [s].
  bool mat = true;
  double mat_cell = 1e-4;
  double mat_cell_z = 25e-6;
  double mat_refresh = 2e-6;
};

// Where a stage keeps values across an interruption (StageRun::saved_value, saved_array): the
// hook keeps the mat's last measurement there, so that a resumed stage goes on with the same one.
struct SavedState {
  std::function<double&(const std::string&)> value;
  std::function<std::vector<double>&(const std::string&)> array;
};

// A force hook that runs on MPI ranks (force_hook.hpp). Fibre aspect ratios are taken from the
// scene as it is now. Each call writes the fluid's drag on this process's beads [N] to *drag when
// it is given (on ranks, summed over the ranks it is the drag on all beads). φ_o is measured on
// the whole scene (HookStep::whole), so the ranks see the mat one process sees.
ForceHook embedded_flow_hook(const Scene& s, const EmbeddedFlow& flow, Vec3* drag = nullptr,
                             SavedState saved = {});

}  // namespace fibredem
