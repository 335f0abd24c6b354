// Material of a fibre (or of a granular sphere, or of a wall). Bergström thesis §4.1.
#pragma once
#include "fibredem/types.hpp"

namespace fibredem {

struct Material {
  std::string name;
  double density = 1500.0;           // wall density [kg/m^3]
  double youngs_modulus = 30e9;      // axial modulus E [Pa] (bond stiffness)
  double shear_modulus = 11.5e9;     // G [Pa] (bond shear and twist)
  double poisson_ratio = 0.3;        // ν (Hertz contact, Mindlin tangential stiffness)
  double transverse_modulus = 30e9;  // E_t [Pa]: contact stiffness across the fibre
  double shear_coefficient = 0.9;    // κ, Timoshenko shear coefficient of a circular section
  double restitution = 0.5;          // normal coefficient of restitution e
  double friction = 0.5;             // Coulomb coefficient μ
  double bond_damping = 0.0;         // damping ratio ζ of the fibre's own bonds
  // Fibre (bead–bead bond) strengths; infinity = unbreakable.
  double normal_strength = kInfinity;   // F_r0 [N]
  double shear_strength = kInfinity;    // F_s0 [N]
  double bending_strength = kInfinity;  // Γ_b0 [N m]
  double twist_strength = kInfinity;    // Γ_t0 [N m]
};

}  // namespace fibredem
