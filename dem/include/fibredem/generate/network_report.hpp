// Structure figures of a fibre network: counts, length, curl, orientation, basis weight,
// thickness from the height profile, density, contacts and bonds per fibre. Definitions in
// docs/forming.md.
#pragma once
#include "fibredem/generate/furnish.hpp"

namespace fibredem {

struct NetworkReport {
  int fibres = 0;  // unbroken chains of beads
  int64_t beads = 0;
  double length_mean = 0;        // contour length Σ|x_{k+1} − x_k| [m]
  double length_sd = 0;          // [m]
  double shape_factor_mean = 0;  // ⟨end-to-end / contour length⟩
  // 2D orientation tensor of the segments' projections on the xy plane, weighted by projected
  // length: a_xx = ⟨cos²φ⟩, a_xy = ⟨sin φ cos φ⟩, a_yy = ⟨sin²φ⟩ (φ from x = MD).
  double a_xx = 0, a_xy = 0, a_yy = 0;
  double anisotropy = 1;        // major / minor eigenvalue of the tensor (1 = isotropic)
  double principal_angle = 0;   // direction of the major eigenvector from x [rad]
  double basis_weight = 0;      // fibre mass / (L_x L_y) [kg/m²]
  double thickness = 0;         // from the height profile [m]
  double density = 0;           // basis_weight / thickness [kg/m³]
  double relative_density = 0;  // density / wall density
  // 2 × (touching pairs of beads of different fibres) / fibres, and the same of fibre–fibre
  // bonds (a scene's report only; 0 for generated fibres).
  double contacts_per_fibre = 0, bonds_per_fibre = 0;
};

// Mean over a cells × cells grid of xy columns of the highest bead top (z + a) in the column,
// minus the lowest bead bottom (z − a) of the network; an empty column counts as height 0.
// Fibre beads only. cells = 0 chooses columns of about ten mean fibre widths.
double thickness_from_height_profile(const System& system, int cells = 0);
// The same over the columns of `box` (the sheet's own periodic box, where the system's box was
// changed, e.g. lengthened for a tensile test).
double thickness_from_height_profile(const System& system, const Domain& box, int cells = 0);

// From a scene (after any stage; a fibre broken in two counts as two).
NetworkReport report_network(const System& system, int height_cells = 0);
// From generated fibres, before they are loaded (materials give the wall densities).
NetworkReport report_network(const std::vector<GeneratedFibre>& fibres,
                             const std::vector<Material>& materials, const Domain& domain,
                             int height_cells = 0);

}  // namespace fibredem
