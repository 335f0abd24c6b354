// B1's glass beads and contact settings (docs/benchmarks.md, B1), for the benchmarks that use
// them: radius 1 mm, 2500 kg/m³, E = 5 MPa, ν = 0.45, restitution 0.3, friction 0.5; Hertz with
// tangential history, skin 0.3 mm, velocity Verlet, dt = 2e-5 s.
#pragma once
#include "fibredem/integrate/system.hpp"

namespace bench {

constexpr double kB1Radius = 1e-3, kB1Density = 2500;

// Adds the material to `s`, sets its contact and integration settings; returns the material.
inline int add_b1_glass(fibredem::System& s) {
  fibredem::Material m;
  m.name = "glass beads (B1)";
  m.density = kB1Density;
  m.transverse_modulus = 5e6;  // the contact modulus
  m.youngs_modulus = 5e6;
  m.poisson_ratio = 0.45;
  m.shear_modulus = 5e6 / (2 * 1.45);
  m.restitution = 0.3;
  m.friction = 0.5;
  const int mat = s.edit().add_material(m);
  s.edit_contact().normal = fibredem::NormalLaw::Hertz;
  s.edit_contact().friction = true;
  s.edit_contact().skin = 0.3e-3;  // as LIGGGHTS `neighbor 0.0003 bin` in in.b1
  s.edit_integration().scheme = fibredem::Scheme::VelocityVerlet;
  s.edit_integration().dt = 2e-5;
  return mat;
}

}  // namespace bench
