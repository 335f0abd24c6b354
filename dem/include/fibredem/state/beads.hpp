// Structure-of-arrays bead storage. Orientation fields exist only when the scene has bonds
// (spheres without bonds need no quaternion).
#pragma once
#include "fibredem/types.hpp"

namespace fibredem {

struct Beads {
  std::vector<Vec3> x, v, f;                  // position [m], velocity [m/s], force [N]
  std::vector<Vec3> w, t;                     // angular velocity [rad/s], torque [N m]
  std::vector<Quat> q;                        // orientation (body → world); empty when not needed
  std::vector<double> radius;                 // a [m]
  std::vector<double> mass, inertia;          // m [kg], scalar moment of inertia [kg m^2]
  std::vector<double> inv_mass, inv_inertia;  // 0 for a kinematic (prescribed-motion) bead
  std::vector<int64_t> gid;                   // global id, stable across sorting and ranks
  std::vector<int32_t> fibre;                 // fibre id (a loose sphere is a fibre of one bead)
  std::vector<int32_t> position_in_fibre;     // bead index along its fibre
  std::vector<int32_t> chain;  // id of the unbroken chain the bead belongs to (contact exclusion)
  std::vector<int32_t> material;

  size_t size() const { return x.size(); }
  bool has_orientation() const { return !q.empty(); }

  // Appends a bead at rest; returns its local index.
  int add(const Vec3& position, double bead_radius, double bead_mass, double bead_inertia,
          int64_t global_id, int fibre_id, int index_in_fibre, int material_id);
  void enable_orientation();
  // Makes bead i kinematic: it moves with its current velocity whatever the forces.
  void make_kinematic(int i);
  // Reorders all arrays, new[k] = old[order[k]]; an order shorter than the beads selects them.
  void permute(const std::vector<int>& order);
};

}  // namespace fibredem
