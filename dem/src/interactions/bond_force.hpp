// Rotational beam bond between beads i and j (Wang 2009; LAMMPS bpm/rotational), exact for large
// rotations of the pair:
//   relative rotation Δq = q_i* q_j q0* (frame of i), v = vec(Δq), |v| = sin(θ/2);
//   bending and twist  E_bt = 2 vᵀ K_r v,  K_r = k_b 1 + (k_t − k_b) n nᵀ,
//     torque on j (frame i) = −2 (w K_r v + v × K_r v)  (= −∂E_bt/∂φ_j exactly);
//   stretch and shear in the bond's mid frame q_m = q_i Δq^½ (the mean of the two beads):
//     Γ = R_mᵀ r − d_i,  E_ns = ½ Γᵀ K Γ,  K = k_s 1 + (k_n − k_s) n nᵀ,
//     force on i = R_m K Γ, torque ½ r × F on each bead (exact for small relative rotation).
// n is the reference bond axis in the frame of i. For small angles E_bt = ½ k_b θ_b² + ½ k_t θ_t²,
// the beam itself (not ESyS-Particle's half-k_b couple), and pure bending strains no shear.
// Failure (thesis §4.1): max(f_r,0)/F_r0 + |f_s|/F_s0 + |τ_b|/Γ_b0 + |τ_t|/Γ_t0 ≥ 1.
#pragma once
#include "fibredem/state/bonds.hpp"
#include "fibredem/interactions/energies.hpp"
#include <cmath>

namespace fibredem::detail {

struct BondResult {
  Vec3 force_i, torque_i, torque_j;  // force on j is −force_i
  double ratio[4];                   // failure ratios (only when failure is checked)
};

template <bool Failure, bool Damping, bool WithEnergy>
inline BondResult bond_force(const BondType& T, const Vec3& r, const Quat& qi, const Quat& qj,
                             const Vec3& d_i, const Quat& q0, double length0, const Vec3& vrel,
                             const Vec3& wrel, double meff, double ieff, Energies* E) {
  const Vec3 n = d_i * (1.0 / length0);

  // Bending and twist from the relative rotation, expressed in the frame of i.
  Quat dq = (qi.conjugate() * qj) * q0.conjugate();
  if (dq.w() < 0) dq.coeffs() = -dq.coeffs();
  const Vec3 v = dq.vec();
  const double vt = n.dot(v);
  const Vec3 Kv = T.kb * v + (T.kt - T.kb) * vt * n;
  const Vec3 tau_j_local = -2.0 * (dq.w() * Kv + v.cross(Kv));

  // Stretch and shear in the mid frame q_m = q_i Δq^½ (half-angle quaternion of Δq).
  const double wh = std::sqrt(0.5 * (1.0 + dq.w()));
  const Quat half(wh, 0.5 * v.x() / wh, 0.5 * v.y() / wh, 0.5 * v.z() / wh);
  const Quat qm = qi * half;
  const Mat3 Rm = qm.toRotationMatrix();
  const Vec3 g = Rm.transpose() * r - d_i;
  const double ga = n.dot(g);
  const Vec3 F = Rm * (T.ks * g + (T.kn - T.ks) * ga * n);

  BondResult out;
  out.force_i = F;
  const Vec3 tau_j = qi * tau_j_local;
  const Vec3 couple = 0.5 * r.cross(F);
  out.torque_i = couple - tau_j;
  out.torque_j = couple + tau_j;

  if constexpr (Damping) {
    // Viscous bond damping, ratio ζ of critical: c = 2ζ sqrt(m* k).
    const Vec3 rhat = r.normalized();
    const double vn = vrel.dot(rhat);
    const double cn = 2 * T.damping * std::sqrt(meff * T.kn);
    const double cs = 2 * T.damping * std::sqrt(meff * T.ks);
    out.force_i += cn * vn * rhat + cs * (vrel - vn * rhat);
    const double wt = wrel.dot(rhat);
    const double cb = 2 * T.damping * std::sqrt(ieff * T.kb);
    const double ct = 2 * T.damping * std::sqrt(ieff * T.kt);
    const Vec3 tw = cb * (wrel - wt * rhat) + ct * wt * rhat;
    out.torque_i += tw;
    out.torque_j -= tw;
  }

  if constexpr (WithEnergy) {
    E->bond_normal += 0.5 * T.kn * ga * ga;
    E->bond_shear += 0.5 * T.ks * (g - ga * n).squaredNorm();
    E->bond_bending += 2 * T.kb * (v - vt * n).squaredNorm();
    E->bond_twist += 2 * T.kt * vt * vt;
  }

  if constexpr (Failure) {
    const Vec3 rhat = r.normalized();
    const double fr = out.force_i.dot(rhat);  // > 0 in tension
    const double fs = (out.force_i - fr * rhat).norm();
    const double tt = tau_j_local.dot(n);
    const double tb = (tau_j_local - tt * n).norm();
    out.ratio[0] = std::max(fr, 0.0) / T.Fr0;
    out.ratio[1] = fs / T.Fs0;
    out.ratio[2] = tb / T.Gb0;
    out.ratio[3] = std::fabs(tt) / T.Gt0;
  }
  return out;
}

}  // namespace fibredem::detail
