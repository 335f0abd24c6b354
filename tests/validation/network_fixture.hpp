// A small undamped fibre network with contacts, for the periodic-boundary, energy and
// multiple-time-step tests; the fibres' material.
#pragma once
#include "fibredem/integrate/system.hpp"
#include <random>

namespace fibredem::testing {

// Softwood fibres (E 30 GPa, G 11.5 GPa, E_t 1.1 GPa) of the given restitution and friction.
inline Material softwood(double restitution, double friction) {
  Material m;
  m.youngs_modulus = 30e9;
  m.shear_modulus = 11.5e9;
  m.transverse_modulus = 1.1e9;
  m.restitution = restitution;
  m.friction = friction;
  return m;
}

// A small network: `n` straight fibres of `beads` beads at random heights and orientations in a
// periodic box, with random initial velocities; Hertz contacts, no friction, restitution 1.
inline System network(int n, int beads, const Vec3& shift, unsigned seed, Scheme scheme,
                      int bond_substeps = 1) {
  const double a = 10e-6;
  System s;
  s.edit().add_material(softwood(1.0, 0.0));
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
  s.edit_integration().bond_substeps = bond_substeps;
  return s;
}

}  // namespace fibredem::testing
