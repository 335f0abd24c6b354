// Bead–bead and bead–wall contact laws: linear normal spring k_n = πE_t a/2 (ESyS-Particle form)
// or Hertz (LIGGGHTS `hertz`), tangential spring and dashpot with history and a Coulomb limit on
// their sum (Luding 2008, LAMMPS `pair granular`) or on the spring alone (LIGGGHTS `tangential
// history`), damping from a coefficient of restitution (docs/model.md §4).
#pragma once
#include "fibredem/material.hpp"

namespace fibredem {

enum class NormalLaw { None, Linear, Hertz };
// Luding: |F_t| = |−k_t ξ − γ_t v_t| ≤ μ max(F_n, 0). Liggghts: k_t|ξ| ≤ μ|F_n|, no dashpot while
// sliding (LIGGGHTS 3.8 tangential_model_history).
enum class TangentialLaw { Luding, Liggghts };

struct ContactSettings {
  NormalLaw normal = NormalLaw::Hertz;
  bool friction = true;          // tangential spring with Coulomb limit
  TangentialLaw tangential = TangentialLaw::Luding;
  int exclusion_bonds = 2;       // beads of one chain within this many bonds never touch
  double skin = -1;              // Verlet skin [m]; <0: kSkinPerRadius × smallest bead radius
  // The default skin in bead radii: the list is rebuilt once a bead moved half of it, 0.15 a
  // (LAMMPS' default skin is 0.3 σ in reduced units).
  static constexpr double kSkinPerRadius = 0.3;
};

// Parameters of one pair of materials, precomputed at set-up.
struct ContactPair {
  double Yeff = 0, Geff = 0;     // Hertz: 1/Y* = Σ(1−ν²)/E_t, 1/G* = Σ 2(2−ν)(1+ν)/E_t
  double beta = 0;               // ln e / sqrt(ln² e + π²)
  double Et_eff = 0;             // linear: harmonic mean of the transverse moduli
  double kt_over_kn = 0;         // linear: Mindlin ratio 2(1−ν)/(2−ν)
  double mu = 0;                 // Coulomb coefficient (mean of the two)
  // Damping coefficients: γ = c · d with d = sqrt(sqrt(R* δ) m*) (Hertz) or sqrt(R* m*) (linear).
  double hertz_cn = 0, hertz_ct = 0, linear_cn = 0, linear_ct = 0;
  static ContactPair of(const Material& a, const Material& b);
};

}  // namespace fibredem
