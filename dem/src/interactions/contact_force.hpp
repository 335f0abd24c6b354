// One contact (bead–bead or bead–wall), shared by both loops. Normal and tangential laws are
// policies so the compiler removes what a scene does not use (as LIGGGHTS'
// contact_models.h).
//   Hertz (LIGGGHTS normal_model_hertz): k_n = 4/3 Y* sqrt(R* δ), k_t = 8 G* sqrt(R* δ),
//     γ = −2 sqrt(5/6) β sqrt(S m*), S_n = 2 Y* sqrt(R* δ), S_t = k_t, β = ln e / sqrt(ln²e + π²).
//   Linear (ESyS-Particle, thesis §4.1): k_n = π E_t a*/2 with a* = 2R*, k_t = k_n 2(1−ν)/(2−ν),
//     γ = −2 β sqrt(k m*).
//   Tangential history ξ with a Coulomb limit: on spring and dashpot together, none under tension
//     (Luding 2008; LAMMPS pair granular), or on the spring alone (LIGGGHTS tangential_model_history).
#pragma once
#include "fibredem/contact.hpp"
#include "fibredem/energies.hpp"
#include <cmath>

namespace fibredem::detail {

struct HertzNormal {
  static constexpr NormalLaw law = NormalLaw::Hertz;
  // k_n and k_t at overlap δ, and d with γ_n = c_n d, γ_t = c_t d. Elastic energy 2/5 k_n δ².
  static void stiffness(const ContactPair& p, double reff, double delta, double meff, double& kn,
                        double& kt, double& d) {
    const double s = std::sqrt(reff * delta);
    kn = 4.0 / 3.0 * p.Yeff * s;
    kt = 8.0 * p.Geff * s;
    d = std::sqrt(s * meff);
  }
  static double cn(const ContactPair& p) { return p.hertz_cn; }
  static double ct(const ContactPair& p) { return p.hertz_ct; }
  static constexpr double energy_factor = 0.4;
};

struct LinearNormal {
  static constexpr NormalLaw law = NormalLaw::Linear;
  static void stiffness(const ContactPair& p, double reff, double, double meff, double& kn,
                        double& kt, double& d) {
    kn = kPi * p.Et_eff * reff;  // π E_t a*/2 with a* = 2 R*
    kt = kn * p.kt_over_kn;
    d = std::sqrt(reff * meff);
  }
  static double cn(const ContactPair& p) { return p.linear_cn; }
  static double ct(const ContactPair& p) { return p.linear_ct; }
  static constexpr double energy_factor = 0.5;
};

// Vectors as plain arrays: the compiler vectorizes a loop over contacts of these, not of Eigen's
// 3-vectors (whose operations are partly SSE intrinsics).
using V3 = double[3];
inline double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Tangential laws. Each takes the history s (advanced by v_t dt and projected onto the tangent
// plane), k_t, the dashpot γ_t, v_t and the damped normal force F_n (> 0 compressive), sets the
// tangential force Ft on bead i and leaves in s the history for the next step. Without branches.
struct NoFriction {
  static constexpr bool friction = false;
};

// Luding (2008), LAMMPS pair granular: the trial force −k_t ξ − γ_t v_t is capped at μ max(F_n, 0).
// When capped, the spring takes the capped force, ξ = −F_t/k_t (LAMMPS takes
// ξ = −(F_t + γ_t v_t)/k_t, which stores the dashpot in ξ: with k_t ∝ sqrt(δ) and γ_t ∝ δ^¼ that
// stored part outgrows the dashpot while δ grows, and turns the friction along the slip early in
// an impact; docs/model.md §4). Under tension (F_n ≤ 0) the force is zero and so is ξ: an unloaded
// contact stores no tangential deformation, and reloads from zero.
struct LudingTangential {
  static constexpr bool friction = true;
  static constexpr TangentialLaw law = TangentialLaw::Luding;
  static void force(double mu, double Fn, double kt, double damping, const V3& vtr, V3& s, V3& Ft) {
    const double loaded = Fn > 0 ? 1.0 : 0.0;
    const double cap = mu * Fn * loaded;
    V3 trial;
    for (int c = 0; c < 3; ++c) trial[c] = -kt * s[c] - damping * vtr[c];
    const double trial2 = dot(trial, trial);
    const bool sliding = trial2 > cap * cap;
    const double scale = sliding ? cap / std::sqrt(trial2) : 1.0;
    const double inv_kt = kt > 0 ? 1 / kt : 0.0;  // k_t = 0 only at δ = 0 (Hertz)
    for (int c = 0; c < 3; ++c) {
      Ft[c] = scale * trial[c];
      s[c] = loaded * (sliding ? -Ft[c] * inv_kt : s[c]);
    }
  }
};

// LIGGGHTS 3.8 tangential_model_history: the spring alone is cut back to k_t|ξ| = μ|F_n|, and the
// dashpot acts only while it sticks.
struct LiggghtsTangential {
  static constexpr bool friction = true;
  static constexpr TangentialLaw law = TangentialLaw::Liggghts;
  static void force(double mu, double Fn, double kt, double damping, const V3& vtr, V3& s, V3& Ft) {
    const double Ft_friction = mu * std::fabs(Fn);
    const double shear2 = kt * kt * dot(s, s);
    const bool sliding = shear2 > Ft_friction * Ft_friction;
    const double cut = sliding ? Ft_friction / std::sqrt(shear2) : 1.0;
    const double dashpot = sliding ? 0.0 : damping;
    for (int c = 0; c < 3; ++c) {
      s[c] *= cut;
      Ft[c] = -kt * s[c] - dashpot * vtr[c];
    }
  }
};

struct ContactResult {
  V3 force;         // on bead i
  V3 torque_i;      // on bead i
  V3 torque_j;      // on bead j (bead–bead only)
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
