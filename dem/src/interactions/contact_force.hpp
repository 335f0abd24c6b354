// One contact (bead–bead or bead–wall), shared by both loops, for a normal and a tangential law
// of fibredem/interactions/contact.hpp (policies, so the compiler removes what a scene does not use, as
// LIGGGHTS' contact_models.h):
//   Hertz: γ = −2 sqrt(5/6) β sqrt(S m*), S_n = 2 Y* sqrt(R* δ), S_t = k_t, β = ln e / sqrt(ln²e + π²).
//   Linear: γ = −2 β sqrt(k m*).
#pragma once
#include "fibredem/interactions/contact.hpp"
#include "fibredem/interactions/energies.hpp"
#include <cmath>

namespace fibredem::detail {

struct ContactResult {
  V3 force;     // on bead i
  V3 torque_i;  // on bead i
  V3 torque_j;  // on bead j (bead–bead only)
};

// en: unit normal from j (or the wall) to i; vr: v_i − v_j; wsum: cri ω_i + crj ω_j; s: the
// tangential history (friction only). Without branches, so that a loop over contacts vectorizes.
template <class Normal, class Tangential, bool WithEnergy>
inline ContactResult contact_force(const ContactPair& p, const V3& en, double delta, double reff,
                                   double meff, double cri, double crj, const V3& vr,
                                   const V3& wsum, V3& s, double dt, Energies* E) {
  double kn, kt, d;
  Normal::stiffness(p, reff, delta, meff, kn, kt, d);
  const double vn = dot(vr, en);
  const double Fn = kn * delta - Normal::cn(p) * d * vn;
  ContactResult out;
  for (int c = 0; c < 3; ++c) out.force[c] = Fn * en[c];
  if constexpr (WithEnergy) E->contact_normal += Normal::energy_factor * kn * delta * delta;
  if constexpr (Tangential::friction) {
    // vtr = vr − vn en − wsum × en; the spring s grows by vtr dt, rotated into the tangent plane.
    const V3 vtr = {vr[0] - vn * en[0] - (wsum[1] * en[2] - wsum[2] * en[1]),
                    vr[1] - vn * en[1] - (wsum[2] * en[0] - wsum[0] * en[2]),
                    vr[2] - vn * en[2] - (wsum[0] * en[1] - wsum[1] * en[0])};
    for (int c = 0; c < 3; ++c) s[c] += vtr[c] * dt;
    const double sn = dot(s, en);
    for (int c = 0; c < 3; ++c) s[c] -= sn * en[c];
    V3 Ft;
    Tangential::force(p.mu, Fn, kt, Normal::ct(p) * d, vtr, s, Ft);
    for (int c = 0; c < 3; ++c) out.force[c] += Ft[c];
    if constexpr (WithEnergy) E->contact_tangential += 0.5 * kt * dot(s, s);
    const V3 tor = {en[1] * Ft[2] - en[2] * Ft[1], en[2] * Ft[0] - en[0] * Ft[2],
                    en[0] * Ft[1] - en[1] * Ft[0]};
    for (int c = 0; c < 3; ++c) {
      out.torque_i[c] = -cri * tor[c];
      out.torque_j[c] = -crj * tor[c];
    }
  } else {
    for (int c = 0; c < 3; ++c) out.torque_i[c] = out.torque_j[c] = 0;
  }
  return out;
}

}  // namespace fibredem::detail
