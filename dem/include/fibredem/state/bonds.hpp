// Rotational beam bonds (Wang 2009; LAMMPS bpm/rotational): a bond keeps its reference state
// (length, bond vector in each bead's body frame, relative orientation), so curl, kinks and
// twist of the generated geometry persist.
#pragma once
#include "fibredem/types.hpp"

namespace fibredem {

// Stiffness and strength of one kind of bond: k_n = EA/ℓ, k_s = κGA/ℓ, k_b = EI/ℓ, k_t = GJ/ℓ.
struct BondType {
  std::string name;
  double kn = 0, ks = 0, kb = 0, kt = 0;  // [N/m], [N/m], [N m/rad], [N m/rad]
  double damping = 0;                     // damping ratio ζ (0 = undamped)
  double Fr0 = kInfinity, Fs0 = kInfinity, Gb0 = kInfinity, Gt0 = kInfinity;  // strengths
  bool fibre_bond = true;     // true: within a fibre; false: fibre–fibre bond
  double strength_scale = 1;  // the factor the strengths were scaled by (reported)
  bool breakable() const {
    return std::isfinite(Fr0) || std::isfinite(Fs0) || std::isfinite(Gb0) || std::isfinite(Gt0);
  }
  // Beam of circular section, radius a, length ℓ (thesis §4.1; Wang 2009 eq. 8–11).
  static BondType beam(const std::string& name, double E, double G, double kappa, double a,
                       double length);
};

struct Bonds {
  std::vector<int32_t> i, j;  // local bead indices
  std::vector<int64_t> gid;   // bond id; bonds are kept ordered by it
  std::vector<int32_t> type;
  std::vector<double> length0;  // reference length ℓ0
  std::vector<Vec3> d_i;        // reference bond vector x_j − x_i in the body frame of i
  std::vector<Quat> q0;         // reference relative orientation q_i* q_j
  size_t size() const { return i.size(); }
  void add(int a, int b, int64_t id, int bond_type, const Vec3& r0, const Quat& qa, const Quat& qb);
  // Bond k's reference state from the bond vector r = x_j − x_i and the beads' orientations.
  void set_reference(size_t k, const Vec3& r, const Quat& qa, const Quat& qb);
  // Moves bond k's reference (d_i, ℓ0) so that at its reference orientation it pulls bead i with
  // `force` (world frame; bead i's orientation qa): Γ = K⁻¹ R_iᵀ F, d_i ← R_iᵀ r − Γ, where
  // K = k_s 1 + (k_n − k_s) n nᵀ about the new axis n = d_i/ℓ0 (a fixed point, reached to
  // round-off in a few passes: |Γ| ≪ ℓ0).
  void preload(size_t k, const Quat& qa, const Vec3& force, double kn, double ks);
  void remove(size_t k);  // keeps the gid order
  void remap(const std::vector<int>& new_index_of_old);
};

// One line of the broken-bond log.
struct BrokenBond {
  int64_t bond_gid, gid_i, gid_j;
  int32_t type;
  double time;
  Vec3 midpoint;
  double ratio[4];  // f_r/F_r0, |f_s|/F_s0, |τ_b|/Γ_b0, |τ_t|/Γ_t0 at failure
};

}  // namespace fibredem
