#include "force_kernels.hpp"
#include "bond_force.hpp"
#include "contact_force.hpp"
#include "adhesion_loop.hpp"
#include "mesh_loop.hpp"
#include <fmt/format.h>

namespace fibredem {
namespace {

using detail::bond_force;
using detail::contact_force;
using detail::V3;

// Up to kBondBatch consecutive bonds, their inputs gathered into arrays (one per component) so
// that the force evaluation is a loop without branches that the compiler vectorizes; the forces
// are then added to the beads in bond order.
constexpr int kBondBatch = 64;
struct BondBatch {
  double r[3][kBondBatch], d[3][kBondBatch], qi[4][kBondBatch], qj[4][kBondBatch];
  double q0[4][kBondBatch], length0[kBondBatch], k[4][kBondBatch];
  double zeta[kBondBatch], meff[kBondBatch], ieff[kBondBatch];
  double vrel[3][kBondBatch], wrel[3][kBondBatch], strength[4][kBondBatch];
  double force[3][kBondBatch], torque_i[3][kBondBatch], torque_j[3][kBondBatch];
  double ratio[4][kBondBatch];
};

inline void set_quat(double (&a)[4][kBondBatch], int m, const Quat& q) {
  a[0][m] = q.w();
  a[1][m] = q.x();
  a[2][m] = q.y();
  a[3][m] = q.z();
}

template <bool Failure, bool Damping, bool WithEnergy>
void bond_loop(const ForceInput& in, const ForceOutput& out, ForceKernels& k, Energies* E) {
  const Scene& s = in.scene;
  const Beads& b = s.beads;
  const Bonds& bd = s.bonds;
  k.clear_parts();
  k.scatter.run(bd.size(), k.threads, out.f, &out.t,
                [&](int t, size_t begin, size_t end, Vec3* f, Vec3* tq) FIBREDEM_LOOP_BODY {
    ForceKernels::Part& part = k.parts[t];
    BondBatch B;
    for (size_t first = begin; first < end; first += kBondBatch) {
      const int size = static_cast<int>(std::min(end - first, size_t{kBondBatch}));
      for (int m = 0; m < size; ++m) {
        const size_t n = first + m;
        const int i = bd.i[n], j = bd.j[n];
        const BondType& T = s.bond_types[bd.type[n]];
        const Vec3 r = s.domain.minimum_image(b.x[j] - b.x[i]);
        for (int c = 0; c < 3; ++c) {
          B.r[c][m] = r[c];
          B.d[c][m] = bd.d_i[n][c];
        }
        set_quat(B.qi, m, b.q[i]);
        set_quat(B.qj, m, b.q[j]);
        set_quat(B.q0, m, bd.q0[n]);
        B.length0[m] = bd.length0[n];
        B.k[0][m] = T.kn;
        B.k[1][m] = T.ks;
        B.k[2][m] = T.kb;
        B.k[3][m] = T.kt;
        if constexpr (Damping) {
          const double im = b.inv_mass[i] + b.inv_mass[j], ii = b.inv_inertia[i] + b.inv_inertia[j];
          B.zeta[m] = T.damping;
          B.meff[m] = im > 0 ? 1 / im : 0;
          B.ieff[m] = ii > 0 ? 1 / ii : 0;
          for (int c = 0; c < 3; ++c) {
            B.vrel[c][m] = b.v[j][c] - b.v[i][c];
            B.wrel[c][m] = b.w[j][c] - b.w[i][c];
          }
        }
        if constexpr (Failure) {
          B.strength[0][m] = T.Fr0;
          B.strength[1][m] = T.Fs0;
          B.strength[2][m] = T.Gb0;
          B.strength[3][m] = T.Gt0;
        }
      }
      for (int m = 0; m < size; ++m) {
        detail::BondInput x;
        for (int c = 0; c < 3; ++c) {
          x.r[c] = B.r[c][m];
          x.d[c] = B.d[c][m];
        }
        for (int c = 0; c < 4; ++c) {
          x.qi[c] = B.qi[c][m];
          x.qj[c] = B.qj[c][m];
          x.q0[c] = B.q0[c][m];
        }
        x.length0 = B.length0[m];
        x.kn = B.k[0][m];
        x.ks = B.k[1][m];
        x.kb = B.k[2][m];
        x.kt = B.k[3][m];
        if constexpr (Damping) {
          for (int c = 0; c < 3; ++c) {
            x.vrel[c] = B.vrel[c][m];
            x.wrel[c] = B.wrel[c][m];
          }
          x.zeta = B.zeta[m];
          x.meff = B.meff[m];
          x.ieff = B.ieff[m];
        }
        if constexpr (Failure)
          for (int c = 0; c < 4; ++c) x.strength[c] = B.strength[c][m];
        detail::BondResult load;
        bond_force<Failure, Damping, WithEnergy>(x, load, &part.energies);
        for (int c = 0; c < 3; ++c) {
          B.force[c][m] = load.force_i[c];
          B.torque_i[c][m] = load.torque_i[c];
          B.torque_j[c][m] = load.torque_j[c];
        }
        if constexpr (Failure)
          for (int c = 0; c < 4; ++c) B.ratio[c][m] = load.ratio[c];
      }
      for (int m = 0; m < size; ++m) {
        const size_t n = first + m;
        if constexpr (Failure) {
          const double sum = B.ratio[0][m] + B.ratio[1][m] + B.ratio[2][m] + B.ratio[3][m];
          if (sum >= 1.0) {
            part.breaking.push_back(
                {n, {B.ratio[0][m], B.ratio[1][m], B.ratio[2][m], B.ratio[3][m]}});
            continue;  // a bond that breaks this step carries no load
          }
        }
        const int i = bd.i[n], j = bd.j[n];
        for (int c = 0; c < 3; ++c) {
          f[i][c] += B.force[c][m];
          f[j][c] -= B.force[c][m];
          tq[i][c] += B.torque_i[c][m];
          tq[j][c] += B.torque_j[c][m];
        }
      }
    }
  });
  k.combine_parts(E);
}

// The touching pairs of up to kBatch consecutive listed pairs, their inputs gathered into arrays
// (one per component) so that the force evaluation is a loop without branches that the compiler
// vectorizes; the forces and the history are then added to the beads in list order.
constexpr int kBatch = 128;
struct PairBatch {
  int32_t pair[kBatch], apart[kBatch], i[kBatch], j[kBatch], materials[kBatch];
  double r2[kBatch], ri[kBatch], rj[kBatch], inv_mass[kBatch];
  double d[3][kBatch], vr[3][kBatch], wi[3][kBatch], wj[3][kBatch], shear[3][kBatch];
  double force[3][kBatch], torque_i[3][kBatch], torque_j[3][kBatch];
};

inline Vec3 lane(const double (&a)[3][kBatch], int m) { return Vec3(a[0][m], a[1][m], a[2][m]); }
inline void set_lane(double (&a)[3][kBatch], int m, const Vec3& v) {
  for (int c = 0; c < 3; ++c) a[c][m] = v[c];
}

template <class Normal, class Tangential, bool WithEnergy>
void contact_loop(const ForceInput& in, const ForceOutput& out, ForceKernels& k, Energies* E) {
  constexpr bool Friction = Tangential::friction;
  const Scene& s = in.scene;
  const Beads& b = s.beads;
  const NeighborList& nl = in.pairs;
  std::vector<Vec3>& history = out.pair_shear;
  const double dt = in.dt;
  k.clear_parts();
  k.scatter.run(nl.size(), k.threads, out.f, Friction ? &out.t : nullptr,
                [&, dt](int t, size_t begin, size_t end, Vec3* f, Vec3* tq) FIBREDEM_LOOP_BODY {
    Energies* Et = &k.parts[t].energies;
    PairBatch B;
    for (size_t first = begin; first < end; first += kBatch) {
      // The touching pairs first (with their separation), then the others, without a branch on
      // touching (a random mix of touching and apart pairs would be mispredicted).
      const size_t last = std::min(end, first + kBatch);
      int touching = 0, apart = 0;
      for (size_t n = first; n < last; ++n) {
        const int i = nl.i[n], j = nl.j[n];
        const Vec3 d = s.domain.minimum_image(b.x[i] - b.x[j]);
        const double radsum = b.radius[i] + b.radius[j];
        const double r2 = d.squaredNorm();
        const bool touch = r2 < radsum * radsum;
        B.pair[touching] = B.apart[apart] = static_cast<int32_t>(n);
        B.r2[touching] = r2;
        set_lane(B.d, touching, d);
        touching += touch;
        apart += !touch;
      }
      if constexpr (Friction)
        for (int a = 0; a < apart; ++a) history[B.apart[a]].setZero();
      for (int m = 0; m < touching; ++m) {
        const int n = B.pair[m], i = nl.i[n], j = nl.j[n];
        B.i[m] = i;
        B.j[m] = j;
        B.materials[m] = k.pair_index(b.material[i], b.material[j]);
        B.ri[m] = b.radius[i];
        B.rj[m] = b.radius[j];
        B.inv_mass[m] = b.inv_mass[i] + b.inv_mass[j];
        set_lane(B.vr, m, b.v[i] - b.v[j]);
        if constexpr (Friction) {
          set_lane(B.wi, m, b.w[i]);
          set_lane(B.wj, m, b.w[j]);
          set_lane(B.shear, m, history[n]);
        }
      }
      for (int m = 0; m < touching; ++m) {
        const double r = std::sqrt(B.r2[m]), inv_r = 1 / r;
        const double radsum = B.ri[m] + B.rj[m];
        const double delta = radsum - r;
        const double cri = B.ri[m] - 0.5 * delta, crj = B.rj[m] - 0.5 * delta;
        const double reff = B.ri[m] * B.rj[m] / radsum;
        // 1 / (1/m_i + 1/m_j), 0 for two kinematic beads (without a branch).
        const double moving = B.inv_mass[m] > 0 ? 1.0 : 0.0;
        const double meff = moving / (B.inv_mass[m] + (1 - moving));
        V3 en, vr, wsum = {0, 0, 0}, shear = {0, 0, 0};
        for (int c = 0; c < 3; ++c) {
          en[c] = B.d[c][m] * inv_r;
          vr[c] = B.vr[c][m];
          if constexpr (Friction) {
            wsum[c] = cri * B.wi[c][m] + crj * B.wj[c][m];
            shear[c] = B.shear[c][m];
          }
        }
        const auto load =
            contact_force<Normal, Tangential, WithEnergy>(k.pairs[B.materials[m]], en, delta, reff,
                                                          meff, cri, crj, vr, wsum, shear, dt, Et);
        for (int c = 0; c < 3; ++c) {
          B.force[c][m] = load.force[c];
          if constexpr (Friction) {
            B.torque_i[c][m] = load.torque_i[c];
            B.torque_j[c][m] = load.torque_j[c];
            B.shear[c][m] = shear[c];
          }
        }
      }
      for (int m = 0; m < touching; ++m) {
        const Vec3 F = lane(B.force, m);
        f[B.i[m]] += F;
        f[B.j[m]] -= F;
        if constexpr (Friction) {
          tq[B.i[m]] += lane(B.torque_i, m);
          tq[B.j[m]] += lane(B.torque_j, m);
          history[B.pair[m]] = lane(B.shear, m);
        }
      }
    }
  });
  k.combine_parts(E);
}

// Each bead touches a wall on its own: the threads write to their chunk of beads directly.
template <class Normal, class Tangential, bool WithEnergy>
void wall_loop(const ForceInput& in, const ForceOutput& out, ForceKernels& k, Energies* E) {
  constexpr bool Friction = Tangential::friction;
  const Beads& b = in.scene.beads;
  std::vector<Vec3>& f = out.f;
  std::vector<Vec3>& tq = out.t;
  const double dt = in.dt;
  k.clear_parts();
  for (size_t w = 0; w < in.scene.walls.size(); ++w) {
    const PlaneWall& wall = in.scene.walls[w];
    std::vector<Vec3>& history = out.walls[w].shear;
    parallel::for_chunks(in.owned, k.threads,
                         [&, dt](int t, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
      ForceKernels::Part& part = k.parts[t];
      Vec3 total = Vec3::Zero();
      // Contact of bead i with the plane through p of inward unit normal n.
      auto touch = [&](size_t i, const Vec3& p, const Vec3& n) {
        const double delta = b.radius[i] - (b.x[i] - p).dot(n);
        if (delta <= 0) {
          if constexpr (Friction) history[i].setZero();
          return;
        }
        const double cr = b.radius[i] - 0.5 * delta;
        const double meff = b.inv_mass[i] > 0 ? 1 / b.inv_mass[i] : 0;
        V3 en, vr, wsum = {0, 0, 0}, shear = {0, 0, 0};
        for (int c = 0; c < 3; ++c) {
          en[c] = n[c];
          vr[c] = b.v[i][c] - wall.velocity[c];
          if constexpr (Friction) {
            wsum[c] = cr * b.w[i][c];
            shear[c] = history[i][c];
          }
        }
        Energies* Ew = nullptr;
        Energies local;
        if constexpr (WithEnergy) Ew = &local;
        const auto load =
            contact_force<Normal, Tangential, WithEnergy>(k.pair(b.material[i], wall.material), en,
                                                          delta, b.radius[i], meff, cr, 0, vr, wsum,
                                                          shear, dt, Ew);
        if constexpr (WithEnergy)
          part.energies.wall += local.contact_normal + local.contact_tangential;
        const Vec3 F(load.force[0], load.force[1], load.force[2]);
        f[i] += F;
        if constexpr (Friction) {
          tq[i] += Vec3(load.torque_i[0], load.torque_i[1], load.torque_i[2]);
          history[i] = Vec3(shear[0], shear[1], shear[2]);
        }
        total -= F;
      };
      if (wall.pattern.kind == WallPattern::Kind::None) {
        for (size_t i = begin; i < end; ++i) touch(i, wall.point, wall.normal);
      } else {
        // Patterned (embossing) wall, normal ±z: the tangent plane of z = z_w + σ h(x, y) under
        // each bead, σ = n_z, approximates the surface locally (bead ≪ pattern radius).
        const double sz = wall.normal.z();
        for (size_t i = begin; i < end; ++i) {
          double hx, hy;
          const double h = wall.pattern.protrusion(b.x[i].x() - wall.point.x(),
                                                   b.x[i].y() - wall.point.y(), hx, hy);
          const Vec3 p(b.x[i].x(), b.x[i].y(), wall.point.z() + sz * h);
          touch(i, p, Vec3(-sz * hx, -sz * hy, sz).normalized());
        }
      }
      part.wall_force = total;
    });
    Vec3& total = out.walls[w].force;
    total.setZero();
    for (int t = 0; t < k.threads; ++t) total += k.parts[t].wall_force;
  }
  k.combine_parts(E);
}

template <class Normal, class Tangential>
void choose_contacts(ForceKernels& k, bool walls, bool meshes) {
  k.contacts[0] = contact_loop<Normal, Tangential, false>;
  k.contacts[1] = contact_loop<Normal, Tangential, true>;
  if (walls) {
    k.walls[0] = wall_loop<Normal, Tangential, false>;
    k.walls[1] = wall_loop<Normal, Tangential, true>;
  }
  if (meshes) {
    k.meshes[0] = detail::mesh_loop<Normal, Tangential, false>;
    k.meshes[1] = detail::mesh_loop<Normal, Tangential, true>;
  }
}

// The loops of every registered pair of laws are instantiated (NormalLaws × TangentialLaws of
// fibredem/interactions/contact.hpp, and each normal law without friction); the scene's pair is taken.
template <class Normal>
void choose_tangential(ForceKernels& k, TangentialLaw law, bool walls, bool meshes) {
  if (!k.friction)
    choose_contacts<Normal, detail::NoFriction>(k, walls, meshes);
  else
    detail::visit_law(TangentialLaws{}, law, [&](auto tangential) {
      choose_contacts<Normal, decltype(tangential)>(k, walls, meshes);
    });
}

template <bool Failure, bool Damping>
void choose_bonds(ForceKernels& k) {
  k.bonds[0] = bond_loop<Failure, Damping, false>;
  k.bonds[1] = bond_loop<false, Damping, true>;  // energy evaluation never breaks bonds
}

void add(Energies& E, const Energies& p) {
  E.kinetic += p.kinetic;
  E.rotational += p.rotational;
  E.bond_normal += p.bond_normal;
  E.bond_shear += p.bond_shear;
  E.bond_bending += p.bond_bending;
  E.bond_twist += p.bond_twist;
  E.contact_normal += p.contact_normal;
  E.contact_tangential += p.contact_tangential;
  E.wall += p.wall;
  E.potential += p.potential;
}

}  // namespace

void ForceKernels::clear_parts() {
  for (Part& p : parts) {
    p.energies = Energies{};
    p.wall_force.setZero();
    p.wall_torque.setZero();
    p.mesh_contacts.clear();
    p.breaking.clear();
  }
}

// A loop's energy fields start at zero in System::energies(), so with one thread the sum is the
// serial one bit for bit.
void ForceKernels::combine_parts(Energies* E) {
  for (const Part& p : parts) {
    if (E) add(*E, p.energies);
    breaking.insert(breaking.end(), p.breaking.begin(), p.breaking.end());
  }
}

std::unique_ptr<ForceKernels> ForceKernels::choose(const Scene& sc, const ContactSettings& contact,
                                                   int threads) {
  auto k = std::make_unique<ForceKernels>();
  k->threads = parallel::thread_count(threads);
  k->parts.resize(k->threads);
  k->materials = static_cast<int>(sc.materials.size());
  for (const Material& a : sc.materials)
    for (const Material& b : sc.materials) k->pairs.push_back(ContactPair::of(a, b));

  std::vector<char> used(sc.bond_types.size(), 0);
  for (int t : sc.bonds.type) used[t] = 1;
  bool damping = false;
  for (size_t t = 0; t < used.size(); ++t)
    if (used[t]) {
      k->bond_failure |= sc.bond_types[t].breakable();
      damping |= sc.bond_types[t].damping > 0;
    }
  if (sc.bonds.size() > 0) {
    if (k->bond_failure && damping)
      choose_bonds<true, true>(*k);
    else if (k->bond_failure)
      choose_bonds<true, false>(*k);
    else if (damping)
      choose_bonds<false, true>(*k);
    else
      choose_bonds<false, false>(*k);
    k->description = fmt::format("bonds({}{})", k->bond_failure ? "failure" : "no failure",
                                 damping ? ", damped" : "");
  }

  bool any_mu = false;
  for (const ContactPair& p : k->pairs) any_mu |= p.mu > 0;
  k->friction = contact.normal != NormalLaw::None && contact.friction && any_mu;
  const bool walls = !sc.walls.empty(), meshes = !sc.meshes.empty();
  if (meshes) {
    double reach = 0;
    for (double a : sc.beads.radius) reach = std::max(reach, a);
    for (const MeshWall& m : sc.meshes) k->mesh_bins.emplace_back(m, reach);
  }
  if (sc.adhesives.size() > 0) {
    k->adhesion[0] = detail::adhesion_loop<false>;
    k->adhesion[1] = detail::adhesion_loop<true>;
  }
  std::string law = "no contacts";
  detail::visit_law(NormalLaws{}, contact.normal, [&](auto normal) {
    using Normal = decltype(normal);
    if constexpr (Normal::contacts) {
      law = Normal::name;
      choose_tangential<Normal>(*k, contact.tangential, walls, meshes);
    }
  });
  if (k->friction)
    detail::visit_law(TangentialLaws{}, contact.tangential,
                      [&](auto tangential) { law += std::string("/") + tangential.tag; });
  k->description += fmt::format("{}{}{}{}", k->description.empty() ? "" : " + ", law,
                                walls ? " + walls" : "", meshes ? " + meshes" : "");
  if (k->adhesion[0]) k->description += " + adhesion";
  return k;
}

double bond_failure_ratio(const Scene& s, size_t n) {
  const Bonds& bd = s.bonds;
  const int i = bd.i[n], j = bd.j[n];
  const BondType& T = s.bond_types[bd.type[n]];
  detail::BondInput x;
  const Vec3 r = s.domain.minimum_image(s.beads.x[j] - s.beads.x[i]);
  const Quat unit = Quat::Identity();
  const Quat &qi = s.beads.has_orientation() ? s.beads.q[i] : unit,
             &qj = s.beads.has_orientation() ? s.beads.q[j] : unit;
  for (int c = 0; c < 3; ++c) {
    x.r[c] = r[c];
    x.d[c] = bd.d_i[n][c];
  }
  const Quat* q[3] = {&qi, &qj, &bd.q0[n]};
  double* out[3] = {x.qi, x.qj, x.q0};
  for (int k = 0; k < 3; ++k) {
    out[k][0] = q[k]->w();
    out[k][1] = q[k]->x();
    out[k][2] = q[k]->y();
    out[k][3] = q[k]->z();
  }
  x.length0 = bd.length0[n];
  x.kn = T.kn;
  x.ks = T.ks;
  x.kb = T.kb;
  x.kt = T.kt;
  const double strength[4] = {T.Fr0, T.Fs0, T.Gb0, T.Gt0};
  for (int c = 0; c < 4; ++c) x.strength[c] = strength[c];
  detail::BondResult load;
  detail::bond_force<true, false, false>(x, load, nullptr);
  return load.ratio[0] + load.ratio[1] + load.ratio[2] + load.ratio[3];
}

}  // namespace fibredem
