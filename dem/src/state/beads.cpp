#include "fibredem/state/beads.hpp"

namespace fibredem {

int Beads::add(const Vec3& position, double bead_radius, double bead_mass, double bead_inertia,
               int64_t global_id, int fibre_id, int index_in_fibre, int material_id) {
  x.push_back(position);
  v.push_back(Vec3::Zero());
  f.push_back(Vec3::Zero());
  w.push_back(Vec3::Zero());
  t.push_back(Vec3::Zero());
  if (has_orientation()) q.push_back(Quat::Identity());
  radius.push_back(bead_radius);
  mass.push_back(bead_mass);
  inertia.push_back(bead_inertia);
  inv_mass.push_back(1.0 / bead_mass);
  inv_inertia.push_back(1.0 / bead_inertia);
  gid.push_back(global_id);
  fibre.push_back(fibre_id);
  position_in_fibre.push_back(index_in_fibre);
  chain.push_back(fibre_id);
  material.push_back(material_id);
  return static_cast<int>(x.size()) - 1;
}

void Beads::enable_orientation() {
  if (q.size() != x.size()) q.assign(x.size(), Quat::Identity());
}

void Beads::make_kinematic(int i) {
  inv_mass[i] = 0;
  inv_inertia[i] = 0;
}

template <class T>
static void reorder(std::vector<T>& a, const std::vector<int>& order) {
  if (a.empty()) return;
  std::vector<T> b(order.size());
  for (size_t k = 0; k < order.size(); ++k) b[k] = a[order[k]];
  a.swap(b);
}

void Beads::permute(const std::vector<int>& order) {
  reorder(x, order);
  reorder(v, order);
  reorder(f, order);
  reorder(w, order);
  reorder(t, order);
  reorder(q, order);
  reorder(radius, order);
  reorder(mass, order);
  reorder(inertia, order);
  reorder(inv_mass, order);
  reorder(inv_inertia, order);
  reorder(gid, order);
  reorder(fibre, order);
  reorder(position_in_fibre, order);
  reorder(chain, order);
  reorder(material, order);
}

}  // namespace fibredem
