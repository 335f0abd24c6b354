#include "fibredem/state/bonds.hpp"

namespace fibredem {

BondType BondType::beam(const std::string& name, double E, double G, double kappa, double a,
                        double length) {
  const double A = kPi * a * a, I = kPi * a * a * a * a / 4, J = 2 * I;
  BondType t;
  t.name = name;
  t.kn = E * A / length;
  t.ks = kappa * G * A / length;
  t.kb = E * I / length;
  t.kt = G * J / length;
  return t;
}

void Bonds::add(int a, int b, int64_t id, int bond_type, const Vec3& r0, const Quat& qa,
                const Quat& qb) {
  i.push_back(a);
  j.push_back(b);
  gid.push_back(id);
  type.push_back(bond_type);
  length0.emplace_back();
  d_i.emplace_back();
  q0.emplace_back();
  set_reference(size() - 1, r0, qa, qb);
}

void Bonds::set_reference(size_t k, const Vec3& r, const Quat& qa, const Quat& qb) {
  length0[k] = r.norm();
  d_i[k] = qa.conjugate() * r;
  q0[k] = qa.conjugate() * qb;
}

void Bonds::preload(size_t k, const Quat& qa, const Vec3& force, double kn, double ks) {
  const Vec3 f = qa.conjugate() * force, unloaded = d_i[k];
  Vec3 d = unloaded;
  for (int pass = 0; pass < 4; ++pass) {
    const Vec3 n = d.normalized();
    d = unloaded - (f / ks + (1 / kn - 1 / ks) * n.dot(f) * n);
  }
  d_i[k] = d;
  length0[k] = d.norm();
}

template <class T>
static void erase_at(std::vector<T>& a, size_t k) {
  a.erase(a.begin() + static_cast<std::ptrdiff_t>(k));
}

void Bonds::remove(size_t k) {
  erase_at(i, k);
  erase_at(j, k);
  erase_at(gid, k);
  erase_at(type, k);
  erase_at(length0, k);
  erase_at(d_i, k);
  erase_at(q0, k);
}

void Bonds::remap(const std::vector<int>& new_index_of_old) {
  for (size_t k = 0; k < i.size(); ++k) {
    i[k] = new_index_of_old[i[k]];
    j[k] = new_index_of_old[j[k]];
  }
}

}  // namespace fibredem
