#include "fibredem/state/scene.hpp"
#include "fibredem/state/bead_spacing.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

static std::pair<int64_t, int64_t> ordered_pair(int64_t a, int64_t b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

void Scene::remove_wall(size_t k) {
  for (size_t m = adhesives.size(); m-- > 0;)
    if (adhesives.wall[m] == static_cast<int32_t>(k)) adhesives.remove(m);
  for (int32_t& w : adhesives.wall)
    if (w > static_cast<int32_t>(k)) --w;
  walls.erase(walls.begin() + static_cast<std::ptrdiff_t>(k));
}

void Scene::remove_walls() {
  walls.clear();
  meshes.clear();
  while (adhesives.size() > 0) adhesives.remove(adhesives.size() - 1);
}

int Scene::add_material(const Material& m) {
  materials.push_back(m);
  return static_cast<int>(materials.size()) - 1;
}

int Scene::add_bond_type(const BondType& t) {
  bond_types.push_back(t);
  return static_cast<int>(bond_types.size()) - 1;
}

int Scene::add_fibre(const std::vector<Vec3>& centres, double radius, int material,
                     bool mass_correction) {
  if (centres.empty()) throw Error("a fibre needs at least one bead");
  if (material < 0 || material >= static_cast<int>(materials.size()))
    throw Error(fmt::format("fibre material {} does not exist", material));
  const Material& m = materials[material];
  const size_t n = centres.size();
  std::vector<double> seg(n > 1 ? n - 1 : 0);
  double mean = 0;
  for (size_t k = 0; k + 1 < n; ++k) {
    seg[k] = (centres[k + 1] - centres[k]).norm();
    if (!within_bead_spacing(seg[k], radius))
      throw Error(
          fmt::format("bead spacing {:.4g} m between beads {} and {} of a fibre must be in "
                      "(0, 2a = {:.4g} m]",
                      seg[k], k, k + 1, 2 * radius));
    mean += seg[k] / static_cast<double>(n - 1);
  }
  const int fibre = book.next_fibre++;
  const int chain = book.next_chain++;
  if (n > 1) beads.enable_orientation();
  int first = -1;
  for (size_t k = 0; k < n; ++k) {
    double mass, inertia;
    if (n == 1 || !mass_correction) {
      // A sphere: m = 4/3 π a³ ρ, I = 2/5 m a².
      mass = 4.0 / 3.0 * kPi * radius * radius * radius * m.density;
      inertia = 0.4 * mass * radius * radius;
    } else {
      // The bead carries the cylinder between the midpoints of its bonds: m = ρ π a² ℓ_b,
      // I = m (a²/4 + ℓ_b²/12) (transverse axis of that cylinder).
      const double share = 0.5 * ((k > 0 ? seg[k - 1] : 0) + (k + 1 < n ? seg[k] : 0));
      mass = m.density * kPi * radius * radius * share;
      inertia = mass * (radius * radius / 4 + share * share / 12);
    }
    const int idx = beads.add(centres[k], radius, mass, inertia, book.next_bead_gid++, fibre,
                              static_cast<int>(k), material);
    beads.chain[idx] = chain;
    if (k == 0) first = idx;
  }
  if (n > 1) {
    // One bond type per (material, radius, mean spacing).
    int type = -1;
    for (size_t t = 0; t < bond_types.size(); ++t) {
      const BondType& bt = bond_types[t];
      if (bt.fibre_bond && bt.name == m.name &&
          std::fabs(bt.kn - m.youngs_modulus * kPi * radius * radius / mean) <= 1e-9 * bt.kn &&
          std::fabs(bt.kb - m.youngs_modulus * kPi * std::pow(radius, 4) / 4 / mean) <=
              1e-9 * bt.kb)
        type = static_cast<int>(t);
    }
    if (type < 0) {
      BondType bt = BondType::beam(m.name, m.youngs_modulus, m.shear_modulus, m.shear_coefficient,
                                   radius, mean);
      bt.damping = m.bond_damping;
      bt.Fr0 = m.normal_strength;
      bt.Fs0 = m.shear_strength;
      bt.Gb0 = m.bending_strength;
      bt.Gt0 = m.twist_strength;
      type = add_bond_type(bt);
    }
    for (size_t k = 0; k + 1 < n; ++k)
      add_bond(first + static_cast<int>(k), first + static_cast<int>(k) + 1, type);
  }
  return fibre;
}

void Scene::add_bond(int i, int j, int type, const Vec3& carried) {
  beads.enable_orientation();
  const Vec3 r0 = domain.minimum_image(beads.x[j] - beads.x[i]);
  bonds.add(i, j, book.next_bond_gid++, type, r0, beads.q[i], beads.q[j]);
  if (carried != Vec3::Zero())
    bonds.preload(bonds.size() - 1, beads.q[i], carried, bond_types[type].kn, bond_types[type].ks);
  if (!bond_types[type].fibre_bond) {
    auto key = ordered_pair(beads.gid[i], beads.gid[j]);
    book.bonded_pairs.insert(std::lower_bound(book.bonded_pairs.begin(), book.bonded_pairs.end(),
                                              key),
                             key);
  }
}

void Scene::set_bond_references() {
  for (size_t k = 0; k < bonds.size(); ++k) {
    const int i = bonds.i[k], j = bonds.j[k];
    bonds.set_reference(k, domain.minimum_image(beads.x[j] - beads.x[i]), beads.q[i], beads.q[j]);
  }
}

void Scene::scale_mass(double factor) {
  for (size_t i = 0; i < beads.size(); ++i) {
    beads.mass[i] *= factor;
    beads.inertia[i] *= factor;
    beads.inv_mass[i] /= factor;
    beads.inv_inertia[i] /= factor;
  }
}

double Scene::mass_total() const {
  double m = 0;
  for (double mi : beads.mass) m += mi;
  return m;
}

void Scene::remove_bond(size_t n) {
  const int i = bonds.i[n], j = bonds.j[n];
  const bool fibre_bond = bond_types[bonds.type[n]].fibre_bond;
  bonds.remove(n);
  if (fibre_bond) {
    // The fibre splits: the beads after the cut form a new chain, free to touch the others.
    const int chain = beads.chain[i],
              split = std::max(beads.position_in_fibre[i], beads.position_in_fibre[j]);
    const int fresh = book.next_chain++;
    for (size_t k = 0; k < beads.size(); ++k)
      if (beads.chain[k] == chain && beads.position_in_fibre[k] >= split) beads.chain[k] = fresh;
  } else {
    // The pair is no longer bonded: it may touch again.
    const auto key = ordered_pair(beads.gid[i], beads.gid[j]);
    auto it = std::lower_bound(book.bonded_pairs.begin(), book.bonded_pairs.end(), key);
    if (it != book.bonded_pairs.end() && *it == key) book.bonded_pairs.erase(it);
  }
}

}  // namespace fibredem
