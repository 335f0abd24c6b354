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
#include "fibredem/interactions/contact.hpp"
#include "fibredem/interactions/energies.hpp"
#include <cmath>

namespace fibredem::detail {

// Quaternions as plain arrays (w, x, y, z), like V3: a loop over bonds of these vectorizes.
using Q4 = double[4];

inline void multiply(const Q4& a, const Q4& b, Q4& out) {
  out[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  out[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  out[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  out[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}
inline void conjugate(const Q4& a, Q4& out) {
  out[0] = a[0];
  for (int c = 1; c < 4; ++c) out[c] = -a[c];
}
inline void cross(const V3& a, const V3& b, V3& out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
// The rotation matrix of a unit quaternion, row-major.
inline void rotation_matrix(const Q4& q, double (&R)[3][3]) {
  const double tx = 2 * q[1], ty = 2 * q[2], tz = 2 * q[3];
  const double twx = tx * q[0], twy = ty * q[0], twz = tz * q[0];
  const double txx = tx * q[1], txy = ty * q[1], txz = tz * q[1];
  const double tyy = ty * q[2], tyz = tz * q[2], tzz = tz * q[3];
  R[0][0] = 1 - (tyy + tzz), R[0][1] = txy - twz, R[0][2] = txz + twy;
  R[1][0] = txy + twz, R[1][1] = 1 - (txx + tzz), R[1][2] = tyz - twx;
  R[2][0] = txz - twy, R[2][1] = tyz + twx, R[2][2] = 1 - (txx + tyy);
}
// v rotated by the unit quaternion q: v + w (2 u×v) + u × (2 u×v), u = vec(q).
inline void rotate(const Q4& q, const V3& v, V3& out) {
  const V3 u = {q[1], q[2], q[3]};
  V3 uv;
  cross(u, v, uv);
  for (int c = 0; c < 3; ++c) uv[c] *= 2;
  V3 uuv;
  cross(u, uv, uuv);
  for (int c = 0; c < 3; ++c) out[c] = v[c] + q[0] * uv[c] + uuv[c];
}

// One bond's inputs: r = x_j − x_i (minimum image), the orientations, the reference (d_i, q0,
// ℓ0) and the type's stiffnesses; with damping the relative velocities and the effective mass
// and inertia; with failure the strengths.
struct BondInput {
  V3 r, d;
  Q4 qi, qj, q0;
  double length0, kn, ks, kb, kt;
  double zeta, meff, ieff;  // damping
  V3 vrel, wrel;            // damping: v_j − v_i, ω_j − ω_i
  double strength[4];       // failure: F_r0, F_s0, Γ_b0, Γ_t0
};

struct BondResult {
  V3 force_i, torque_i, torque_j;  // force on j is −force_i
  double ratio[4];                 // failure ratios (only when failure is checked)
};

// Without branches, so that a loop over bonds vectorizes.
template <bool Failure, bool Damping, bool WithEnergy>
inline void bond_force(const BondInput& in, BondResult& out, Energies* E) {
  V3 n;
  for (int c = 0; c < 3; ++c) n[c] = in.d[c] * (1.0 / in.length0);

  // Bending and twist from the relative rotation, expressed in the frame of i.
  Q4 qic, p, q0c, dq;
  conjugate(in.qi, qic);
  multiply(qic, in.qj, p);
  conjugate(in.q0, q0c);
  multiply(p, q0c, dq);
  const double sign = dq[0] < 0 ? -1.0 : 1.0;
  for (int c = 0; c < 4; ++c) dq[c] *= sign;
  const V3 v = {dq[1], dq[2], dq[3]};
  const double vt = dot(n, v);
  V3 Kv;
  for (int c = 0; c < 3; ++c) Kv[c] = in.kb * v[c] + (in.kt - in.kb) * vt * n[c];
  V3 vKv, tau_local;
  cross(v, Kv, vKv);
  for (int c = 0; c < 3; ++c) tau_local[c] = -2.0 * (dq[0] * Kv[c] + vKv[c]);

  // Stretch and shear in the mid frame q_m = q_i Δq^½ (half-angle quaternion of Δq).
  const double wh = std::sqrt(0.5 * (1.0 + dq[0]));
  const double inv = 0.5 / wh;
  const Q4 half = {wh, v[0] * inv, v[1] * inv, v[2] * inv};
  Q4 qm;
  multiply(in.qi, half, qm);
  double R[3][3];
  rotation_matrix(qm, R);
  V3 g;
  for (int c = 0; c < 3; ++c)
    g[c] = R[0][c] * in.r[0] + R[1][c] * in.r[1] + R[2][c] * in.r[2] - in.d[c];
  const double ga = dot(n, g);
  V3 Kg;
  for (int c = 0; c < 3; ++c) Kg[c] = in.ks * g[c] + (in.kn - in.ks) * ga * n[c];
  for (int c = 0; c < 3; ++c) out.force_i[c] = dot(R[c], Kg);

  V3 tau_j, couple;
  rotate(in.qi, tau_local, tau_j);
  cross(in.r, out.force_i, couple);
  for (int c = 0; c < 3; ++c) {
    out.torque_i[c] = 0.5 * couple[c] - tau_j[c];
    out.torque_j[c] = 0.5 * couple[c] + tau_j[c];
  }

  if constexpr (Damping || Failure) {
    const double inv_r = 1.0 / std::sqrt(dot(in.r, in.r));
    V3 rhat;
    for (int c = 0; c < 3; ++c) rhat[c] = in.r[c] * inv_r;
    if constexpr (Damping) {
      // Viscous bond damping, ratio ζ of critical: c = 2ζ sqrt(m* k).
      const double vn = dot(in.vrel, rhat);
      const double cn = 2 * in.zeta * std::sqrt(in.meff * in.kn);
      const double cs = 2 * in.zeta * std::sqrt(in.meff * in.ks);
      const double wt = dot(in.wrel, rhat);
      const double cb = 2 * in.zeta * std::sqrt(in.ieff * in.kb);
      const double ct = 2 * in.zeta * std::sqrt(in.ieff * in.kt);
      for (int c = 0; c < 3; ++c) {
        out.force_i[c] += cn * vn * rhat[c] + cs * (in.vrel[c] - vn * rhat[c]);
        const double tw = cb * (in.wrel[c] - wt * rhat[c]) + ct * wt * rhat[c];
        out.torque_i[c] += tw;
        out.torque_j[c] -= tw;
      }
    }
    if constexpr (Failure) {
      const double fr = dot(out.force_i, rhat);  // > 0 in tension
      const double tt = dot(tau_local, n);
      V3 fs, tb;
      for (int c = 0; c < 3; ++c) {
        fs[c] = out.force_i[c] - fr * rhat[c];
        tb[c] = tau_local[c] - tt * n[c];
      }
      out.ratio[0] = std::max(fr, 0.0) / in.strength[0];
      out.ratio[1] = std::sqrt(dot(fs, fs)) / in.strength[1];
      out.ratio[2] = std::sqrt(dot(tb, tb)) / in.strength[2];
      out.ratio[3] = std::fabs(tt) / in.strength[3];
    }
  }

  if constexpr (WithEnergy) {
    V3 gs, vb;
    for (int c = 0; c < 3; ++c) {
      gs[c] = g[c] - ga * n[c];
      vb[c] = v[c] - vt * n[c];
    }
    E->bond_normal += 0.5 * in.kn * ga * ga;
    E->bond_shear += 0.5 * in.ks * dot(gs, gs);
    E->bond_bending += 2 * in.kb * dot(vb, vb);
    E->bond_twist += 2 * in.kt * vt * vt;
  }
}

}  // namespace fibredem::detail
