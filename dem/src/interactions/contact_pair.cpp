#include "fibredem/interactions/contact.hpp"
#include <cmath>

namespace fibredem {

ContactPair ContactPair::of(const Material& a, const Material& b) {
  ContactPair p;
  const double Ea = a.transverse_modulus, Eb = b.transverse_modulus;
  const double na = a.poisson_ratio, nb = b.poisson_ratio;
  // Hertz–Mindlin effective moduli as in LIGGGHTS normal_model_hertz / tangential_model_history.
  p.Yeff = 1.0 / ((1 - na * na) / Ea + (1 - nb * nb) / Eb);
  p.Geff = 1.0 / (2 * (2 - na) * (1 + na) / Ea + 2 * (2 - nb) * (1 + nb) / Eb);
  const double e = std::sqrt(a.restitution * b.restitution);
  if (e <= 0) {
    p.beta = -1;  // limit e → 0 (critical damping), without evaluating log(0)
  } else {
    const double lne = std::log(e);
    p.beta = lne / std::sqrt(lne * lne + kPi * kPi);
  }
  p.Et_eff = 2.0 / (1.0 / Ea + 1.0 / Eb);
  const double nu = 0.5 * (na + nb);
  p.kt_over_kn = 2 * (1 - nu) / (2 - nu);
  p.mu = 0.5 * (a.friction + b.friction);
  // γ_n = −2 sqrt(5/6) β sqrt(S_n m*), S_n = 2 Y* sqrt(R* δ); γ_t likewise with S_t = 8 G* sqrt(R* δ).
  const double sqrt56 = std::sqrt(5.0 / 6.0);
  p.hertz_cn = -2 * sqrt56 * p.beta * std::sqrt(2 * p.Yeff);
  p.hertz_ct = -2 * sqrt56 * p.beta * std::sqrt(8 * p.Geff);
  // γ = −2 β sqrt(k m*), k_n = π E_t* R*, k_t = k_n k_t/k_n.
  p.linear_cn = -2 * p.beta * std::sqrt(kPi * p.Et_eff);
  p.linear_ct = p.linear_cn * std::sqrt(p.kt_over_kn);
  return p;
}

}  // namespace fibredem
