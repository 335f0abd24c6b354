// A straight fibre along x clamped at bead 0 (kinematic), for the beam-theory validation tests.
#pragma once
#include "fibredem/integrate/system.hpp"

namespace fibredem::testing {

struct Beam {
  System s;
  int tip = 0;
  double a = 10e-6;  // fibre radius [m]
  double E = 30e9, G = 11.5e9, kappa = 0.9, rho = 1500;
  double L = 0;  // free length [m]
  double A() const { return kPi * a * a; }
  double I() const { return kPi * a * a * a * a / 4; }
  double J() const { return 2 * I(); }
};

// `bonds` bonds of length 2a; no contacts; clamped at x = 0.
inline Beam make_cantilever(int bonds, double damping_per_s = 0) {
  Beam b;
  Material m;
  m.name = "fibre";
  m.youngs_modulus = b.E;
  m.shear_modulus = b.G;
  m.shear_coefficient = b.kappa;
  m.density = b.rho;
  const int mat = b.s.edit().add_material(m);
  std::vector<Vec3> centres;
  const double l = 2 * b.a;
  for (int k = 0; k <= bonds; ++k) centres.emplace_back(k * l, 0, 0);
  b.s.edit().add_fibre(centres, b.a, mat);
  b.s.edit().beads.make_kinematic(0);
  b.tip = bonds;
  b.L = bonds * l;
  b.s.edit_contact().normal = NormalLaw::None;
  b.s.edit().domain.lo = Vec3(-b.L, -b.L, -b.L);
  b.s.edit().domain.hi = Vec3(2 * b.L, b.L, b.L);
  b.s.edit_integration().global_damping = damping_per_s;
  return b;
}

// First bending eigenfrequency of a clamped–free Euler–Bernoulli beam: β₁L = 1.8751.
inline double first_bending_frequency(const Beam& b) {
  const double bl = 1.87510407;
  return bl * bl * std::sqrt(b.E * b.I() / (b.rho * b.A() * std::pow(b.L, 4)));
}

// Runs until the largest bead speed falls below `speed` (static equilibrium) or max_steps.
inline void relax(System& s, double speed, int64_t max_steps) {
  for (int64_t n = 0; n < max_steps; n += 200) {
    s.run(200);
    double vmax = 0;  // largest bead speed, rotation included (ω a)
    for (size_t i = 0; i < s.scene().beads.size(); ++i)
      vmax = std::max({vmax, s.scene().beads.v[i].norm(),
                       s.scene().beads.w[i].norm() * s.scene().beads.radius[i]});
    if (vmax < speed) return;
  }
}

}  // namespace fibredem::testing
