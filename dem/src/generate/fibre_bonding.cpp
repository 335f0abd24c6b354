#include "fibredem/generate/fibre_bonding.hpp"
#include "../interactions/contact_force.hpp"
#include "../interactions/force_kernels.hpp"
#include <algorithm>
#include <random>

namespace fibredem {

ContactElastic contact_elastic(const System& s, int i, int j, double delta) {
  if (delta <= 0 || s.contact().normal == NormalLaw::None) return {};
  const ContactPair p = ContactPair::of(s.scene().materials[s.scene().beads.material[i]],
                                        s.scene().materials[s.scene().beads.material[j]]);
  const double reff = s.scene().beads.radius[i] * s.scene().beads.radius[j] /
                      (s.scene().beads.radius[i] + s.scene().beads.radius[j]);
  ContactElastic out;
  detail::visit_law(NormalLaws{}, s.contact().normal, [&](auto law) {
    using Law = decltype(law);
    if constexpr (Law::contacts) {
      double kn, kt, d;
      Law::stiffness(p, reff, delta, 0, kn, kt, d);
      out = {kn * delta, Law::energy_factor * kn * delta * delta, kt};
    }
  });
  return out;
}

Vec3 contact_elastic_force(const System& s, size_t n) {
  const int i = s.neighbors().i[n], j = s.neighbors().j[n];
  const double delta = s.scene().overlap(i, j);
  const ContactElastic e = contact_elastic(s, i, j, delta);
  if (e.force == 0) return Vec3::Zero();
  const Vec3 en =
      -s.scene().domain.minimum_image(s.scene().beads.x[j] - s.scene().beads.x[i]).normalized();
  const Vec3 spring = n < s.neighbors().shear.size() ? s.neighbors().shear[n] : Vec3::Zero();
  return e.force * en - e.tangential_stiffness * spring;
}

BondingResult create_fibre_bonds(System& s, const BondingCriterion& c, const FibreBondSpec& spec) {
  if (!s.set_up_done()) s.set_up();
  const Beads& b = s.scene().beads;
  struct Candidate {
    int64_t gi, gj;
    int i, j;
    size_t pair;  // in the neighbour list
  };
  std::vector<Candidate> cand;
  for (size_t n = 0; n < s.neighbors().size(); ++n) {
    const int i = s.neighbors().i[n], j = s.neighbors().j[n];
    if (b.fibre[i] == b.fibre[j]) continue;
    const double delta = s.scene().overlap(i, j);
    const bool near = c.kind == BondingCriterion::Kind::WithinGap ? -delta <= c.gap : delta > 0;
    if (!near) continue;
    if (c.kind == BondingCriterion::Kind::MinimumForce &&
        contact_elastic(s, i, j, delta).force < c.min_force)
      continue;
    cand.push_back({std::min(b.gid[i], b.gid[j]), std::max(b.gid[i], b.gid[j]), i, j, n});
  }
  std::sort(cand.begin(), cand.end(), [](const Candidate& p, const Candidate& q) {
    return std::tie(p.gi, p.gj) < std::tie(q.gi, q.gj);
  });
  BondingResult result;
  result.candidates = cand.size();
  std::mt19937_64 rng(c.seed);
  struct Chosen {
    int i, j;
    Vec3 carried;  // the force the bond takes over on bead i
  };
  std::vector<Chosen> chosen;
  for (const Candidate& k : cand) {
    // A uniform draw in [0, 1) from the top 53 bits: the same on every platform.
    const double draw = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    if (c.kind == BondingCriterion::Kind::RandomFraction && draw >= c.fraction) continue;
    chosen.push_back({k.i, k.j, spec.handover ? contact_elastic_force(s, k.pair) : Vec3::Zero()});
  }
  // One bond type per distinct rounded length would be overkill: the stiffness uses the mean
  // centre distance of the chosen pairs; each bond keeps its own reference length.
  double mean = 0;
  for (const Chosen& k : chosen)
    mean += s.scene().domain.minimum_image(b.x[k.j] - b.x[k.i]).norm() / chosen.size();
  if (chosen.empty()) return result;
  BondType t;
  if (spec.kn > 0) {
    t.kn = spec.kn;
    t.ks = spec.ks;
    t.kb = spec.kb;
    t.kt = spec.kt;
  } else {
    double rb = spec.radius;
    if (rb <= 0) {
      rb = kInfinity;
      for (const Chosen& k : chosen) rb = std::min({rb, b.radius[k.i], b.radius[k.j]});
    }
    t = BondType::beam("fibre-fibre", spec.youngs_modulus, spec.shear_modulus,
                       spec.shear_coefficient, rb, mean);
  }
  t.name = "fibre-fibre";
  t.fibre_bond = false;
  t.damping = spec.damping;
  t.strength_scale = spec.strength_scale;
  t.Fr0 = spec.strength_scale * spec.Fr0;
  t.Fs0 = spec.strength_scale * spec.Fs0;
  t.Gb0 = spec.strength_scale * spec.Gb0;
  t.Gt0 = spec.strength_scale * spec.Gt0;
  const int type = s.edit().add_bond_type(t);
  for (const Chosen& k : chosen) {
    Scene& scene = s.edit();
    scene.add_bond(k.i, k.j, type, k.carried);
    // A bond that could not carry the load it takes over would fail at once, and its pair touch
    // again without the friction history the contact had: the contact stays instead.
    if (bond_failure_ratio(scene, scene.bonds.size() - 1) >= 1) {
      scene.remove_bond(scene.bonds.size() - 1);
      ++result.overloaded;
      continue;
    }
    result.carried += k.carried.norm();
    ++result.created;
  }
  s.set_up();
  return result;
}

}  // namespace fibredem
