#include "distributed_run.hpp"
#include "../interactions/force_kernels.hpp"
#include "parallel/brick_grid.hpp"
#include "parallel/rcb.hpp"
#include <algorithm>
#include <numeric>
#include <fmt/format.h>

namespace fibredem {

using parallel::pack;
using parallel::unpack;

namespace {

// A bond with its beads named by gid (while beads move between ranks).
struct BondRecord {
  int64_t gid, bead_i, bead_j;
  int32_t type;
  double length0;
  Vec3 d_i;
  Quat q0;
};

// A pair's tangential history, oriented from bead a to bead b (gids).
struct History {
  int64_t a, b;
  Vec3 shear;
};

struct MeshContact {
  int32_t mesh;
  int64_t bead;
  Vec3 normal, shear;
};

struct Adhesive {
  int64_t gid, bead;
  int32_t wall, type;
  Vec3 anchor;
  double area, opening;
};

// The fields of what travels between ranks, in one order for writing and reading.
template <class Io>
void fields(Io& io, Vec3& v) {
  io(v[0]), io(v[1]), io(v[2]);
}
template <class Io>
void fields(Io& io, Quat& q) {
  io(q.w()), io(q.x()), io(q.y()), io(q.z());
}
template <class Io>
void fields(Io& io, BrokenBond& e) {
  io(e.bond_gid), io(e.gid_i), io(e.gid_j), io(e.type), io(e.time), io(e.midpoint);
  for (double& r : e.ratio) io(r);
}
template <class Io>
void fields(Io& io, BondRecord& r) {
  io(r.gid), io(r.bead_i), io(r.bead_j), io(r.type), io(r.length0), io(r.d_i), io(r.q0);
}
template <class Io>
void fields(Io& io, History& h) {
  io(h.a), io(h.b), io(h.shear);
}
template <class Io>
void fields(Io& io, MeshContact& c) {
  io(c.mesh), io(c.bead), io(c.normal), io(c.shear);
}
template <class Io>
void fields(Io& io, Adhesive& a) {
  io(a.gid), io(a.bead), io(a.wall), io(a.type), io(a.anchor), io(a.area), io(a.opening);
}
// Bead l's every field.
template <class Io>
void fields(Io& io, Beads& s, size_t l, bool orientation) {
  for (auto* a : {&s.x, &s.v, &s.f, &s.w, &s.t}) io((*a)[l]);
  if (orientation) io(s.q[l]);
  for (auto* a : {&s.radius, &s.mass, &s.inertia, &s.inv_mass, &s.inv_inertia}) io((*a)[l]);
  io(s.gid[l]);
  for (auto* a : {&s.fibre, &s.position_in_fibre, &s.chain, &s.material}) io((*a)[l]);
}

// Appends values to a message, or takes them from one, field by field.
struct Out {
  std::vector<char>& bytes;
  template <class T>
  void operator()(const T& v) {
    if constexpr (std::is_trivially_copyable_v<T>)
      pack(bytes, v);
    else
      fields(*this, const_cast<T&>(v));  // only read
  }
};
struct In {
  const char*& at;
  template <class T>
  void operator()(T& v) {
    if constexpr (std::is_trivially_copyable_v<T>)
      v = unpack<T>(at);
    else
      fields(*this, v);
  }
};
template <class T>
T take(const char*& at) {
  T v;
  In{at}(v);
  return v;
}

void pack_bead(std::vector<char>& b, const Beads& s, size_t l, bool orientation) {
  if (b.capacity() < b.size() + 256) b.reserve(2 * b.size() + 256);
  Out out{b};
  fields(out, const_cast<Beads&>(s), l, orientation);  // only read
}
// Appends the bead to s.
void unpack_bead(const char*& at, Beads& s, bool orientation) {
  const size_t l = s.size();
  s.add(Vec3::Zero(), 1, 1, 1, 0, 0, 0, 0);
  if (orientation) s.q.resize(s.size());
  In in{at};
  fields(in, s, l, orientation);
}

}  // namespace

DistributedRun::DistributedRun(System& global) : global_(global), comm_(global.comm_) {
  for (const ForceHook& h : global_.force_hooks_)
    if (!h.on_ranks)
      throw Error(
          "this stage adds forces of its own that do not run on more than one rank yet (a fluid "
          "coupled through fibreFoam, a test load on given beads): run it on one");
  const Scene& G = global_.scene_;
  rot_ = G.beads.has_orientation();
  friction_ = global_.kernels_->friction;
  timed_ = global_.decomposition_.balance == Decomposition::Balance::Rcb &&
           global_.decomposition_.weights == Decomposition::Weights::Time;
  if (friction_)
    for (PlaneWall& w : global_.scene_.walls) w.shear.resize(G.beads.size(), Vec3::Zero());
  regions_ =
      parallel::BrickGrid::of(G.domain.lo, G.domain.hi, comm_.size(),
                              global_.decomposition_.bricks_x, global_.decomposition_.bricks_y)
          .regions(G.domain.periodic);
  System::RcbState& rcb = global_.rcb_;
  const bool rcb_kept = rcb.boxes.size() == static_cast<size_t>(comm_.size()) &&
                        rcb.lo == G.domain.lo && rcb.hi == G.domain.hi;
  if (global_.decomposition_.balance == Decomposition::Balance::Rcb && rcb_kept) {
    regions_.box = rcb.boxes;  // the last run's cuts, in the same box
    regions_.index();
  } else if (global_.decomposition_.balance == Decomposition::Balance::Rcb) {
    // Zoltan's cuts of the whole scene (each rank offers every P-th bead).
    rcb = System::RcbState{};
    std::vector<Vec3> points;
    for (size_t b = comm_.rank(); b < G.beads.size(); b += comm_.size()) {
      Vec3 x = G.beads.x[b];
      G.domain.wrap(x);
      points.push_back(x);
    }
    regions_ = parallel::rcb(comm_, points, regions_);
    rcb.boxes = regions_.box;
    rcb.lo = G.domain.lo;
    rcb.hi = G.domain.hi;
  }
  int64_t gids = 0;
  for (int64_t g : G.beads.gid) gids = std::max(gids, g + 1);
  global_of_gid_.assign(gids, -1);
  local_of_gid_.assign(gids, -1);
  for (size_t b = 0; b < G.beads.size(); ++b) global_of_gid_[G.beads.gid[b]] = static_cast<int>(b);
}

void DistributedRun::choose_kernels() {
  part_.kernels_ = ForceKernels::choose(part_.scene_, part_.contact_, global_.kernels_->threads);
}

void DistributedRun::start() {
  const Scene& G = global_.scene_;
  const NeighborList& L = global_.neighbors_;
  const size_t N = G.beads.size();
  const int rank = comm_.rank(), ranks = comm_.size();
  std::vector<int> owner(N);
  for (size_t b = 0; b < N; ++b) {
    Vec3 x = G.beads.x[b];
    G.domain.wrap(x);
    owner[b] = regions_.owner(x);
  }
  // Ghosts: the beads of other ranks that an owned bead's bonds and listed pairs reach.
  std::vector<char> ghost(N, 0);
  auto reach = [&](int a, int b) {
    if (owner[a] == rank && owner[b] != rank) ghost[b] = 1;
    if (owner[b] == rank && owner[a] != rank) ghost[a] = 1;
  };
  for (size_t k = 0; k < L.size(); ++k) reach(L.i[k], L.j[k]);
  for (size_t k = 0; k < G.bonds.size(); ++k) reach(G.bonds.i[k], G.bonds.j[k]);
  std::vector<int> global_of;
  for (size_t b = 0; b < N; ++b)
    if (owner[b] == rank) global_of.push_back(static_cast<int>(b));
  owned_ = global_of.size();
  std::vector<int> ghosts;
  for (size_t b = 0; b < N; ++b)
    if (ghost[b]) ghosts.push_back(static_cast<int>(b));
  std::stable_sort(ghosts.begin(), ghosts.end(), [&](int a, int b) { return owner[a] < owner[b]; });
  global_of.insert(global_of.end(), ghosts.begin(), ghosts.end());
  std::vector<int> local(N, -1);
  for (size_t l = 0; l < global_of.size(); ++l) local[global_of[l]] = static_cast<int>(l);
  auto owned = [&](int g) { return owner[g] == rank; };

  Scene S;
  S.domain = G.domain;
  S.beads = G.beads;
  S.beads.permute(global_of);
  S.bond_types = G.bond_types;
  S.materials = G.materials;
  S.adhesive_types = G.adhesive_types;
  S.gravity = G.gravity;
  S.time = G.time;
  S.step = G.step;
  S.book = G.book;
  for (size_t k = 0; k < G.bonds.size(); ++k) {
    const int i = G.bonds.i[k], j = G.bonds.j[k];
    if (!owned(i) && !owned(j)) continue;
    S.bonds.i.push_back(local[i]);
    S.bonds.j.push_back(local[j]);
    S.bonds.gid.push_back(G.bonds.gid[k]);
    S.bonds.type.push_back(G.bonds.type[k]);
    S.bonds.length0.push_back(G.bonds.length0[k]);
    S.bonds.d_i.push_back(G.bonds.d_i[k]);
    S.bonds.q0.push_back(G.bonds.q0[k]);
  }
  // The parts' wall loads sum to the global ones (gather): the global ones on rank 0.
  S.walls = G.walls;
  S.meshes = G.meshes;
  if (rank > 0) {
    for (PlaneWall& w : S.walls) w.force.setZero();
    for (MeshWall& m : S.meshes) m.force.setZero(), m.torque.setZero();
  }
  for (PlaneWall& w : S.walls)
    if (friction_) {
      std::vector<Vec3> mine(global_of.size());
      for (size_t l = 0; l < mine.size(); ++l) mine[l] = w.shear[global_of[l]];
      w.shear.swap(mine);
    }
  for (MeshWall& m : S.meshes) {
    MeshWall::Contacts mine;
    for (size_t c = 0; c < m.contacts.size(); ++c)
      if (owned(m.contacts.bead[c]))
        mine.push_back(local[m.contacts.bead[c]], m.contacts.normal[c], m.contacts.shear[c]);
    m.contacts = std::move(mine);
  }
  const AdhesiveBonds& ad = G.adhesives;
  S.adhesives.next_gid = ad.next_gid;
  for (size_t k = 0; k < ad.size(); ++k) {
    if (!owned(ad.bead[k])) continue;
    S.adhesives.bead.push_back(local[ad.bead[k]]);
    S.adhesives.wall.push_back(ad.wall[k]);
    S.adhesives.type.push_back(ad.type[k]);
    S.adhesives.gid.push_back(ad.gid[k]);
    S.adhesives.anchor.push_back(ad.anchor[k]);
    S.adhesives.area.push_back(ad.area[k]);
    S.adhesives.opening.push_back(ad.opening[k]);
  }

  // The pairs with an owned bead, named by local index (lower first; the history turns with
  // the pair).
  NeighborList list;
  list.skin = L.skin;
  list.builds = L.builds;
  const bool history = friction_;
  for (size_t k = 0; k < L.size(); ++k) {
    if (!owned(L.i[k]) && !owned(L.j[k])) continue;
    const int a = local[L.i[k]], b = local[L.j[k]];
    list.i.push_back(std::min(a, b));
    list.j.push_back(std::max(a, b));
    if (history) list.shear.push_back(a < b ? L.shear[k] : Vec3(-L.shear[k]));
  }
  list.x_ref.resize(global_of.size());
  for (size_t l = 0; l < global_of.size(); ++l) list.x_ref[l] = L.x_ref[global_of[l]];

  part_ = System();
  part_.scene_ = std::move(S);
  part_.contact_ = global_.contact_;
  part_.integration_ = global_.integration_;
  part_.neighbors_ = std::move(list);
  part_.ghost_beads_ = ghosts.size();
  part_.defer_bond_failures_ = true;
  part_.force_hooks_ = global_.force_hooks_;
  part_.whole_scene_ = [this]() -> const Scene& { return whole_scene(); };
  choose_kernels();

  // The exchange: each rank asks the owners of its ghosts for them, in its ghost order.
  std::vector<std::vector<char>> ask(ranks);
  recv_from_.clear();
  recv_first_.clear();
  for (size_t l = owned_; l < global_of.size(); ++l) {
    const int o = owner[global_of[l]];
    if (recv_from_.empty() || recv_from_.back() != o) {
      recv_from_.push_back(o);
      recv_first_.push_back(l);
    }
    pack(ask[o], static_cast<int32_t>(global_of[l]));
  }
  recv_first_.push_back(global_of.size());
  const std::vector<std::vector<char>> asked = comm_.all_to_all(ask);
  send_to_.clear();
  send_beads_.clear();
  for (int r = 0; r < ranks; ++r) {
    if (asked[r].empty()) continue;
    send_to_.push_back(r);
    std::vector<int> beads;
    for (const char* at = asked[r].data(); at < asked[r].data() + asked[r].size();)
      beads.push_back(local[unpack<int32_t>(at)]);
    send_beads_.push_back(std::move(beads));
  }
  record_load();
}

void DistributedRun::rebuild() {
  Scene& P = part_.scene_;
  Beads& B = P.beads;
  const NeighborList& L = part_.neighbors_;
  const int rank = comm_.rank(), ranks = comm_.size();
  const bool friction = friction_;

  // The ghost cut-off: the contact cut-off, or the longest bond with the skin if longer (a bond's
  // partner must be at hand until the next build, in which no bead moves more than half the skin).
  double reach[2] = {0, 0};
  for (size_t l = 0; l < owned_; ++l) reach[0] = std::max(reach[0], B.radius[l]);
  for (size_t k = 0; k < P.bonds.size(); ++k)
    reach[1] =
        std::max(reach[1], P.domain.minimum_image(B.x[P.bonds.j[k]] - B.x[P.bonds.i[k]]).norm());
  comm_.max(reach, 2);
  const double skin = L.skin, cutoff = std::max(2 * reach[0] + skin, reach[1] + skin);

  // What this rank holds, named by gid: bonds, pair histories of its owned beads, mesh contacts,
  // adhesive bonds.
  std::vector<BondRecord> bonds;
  for (size_t k = 0; k < P.bonds.size(); ++k)
    bonds.push_back({P.bonds.gid[k], B.gid[P.bonds.i[k]], B.gid[P.bonds.j[k]], P.bonds.type[k],
                     P.bonds.length0[k], P.bonds.d_i[k], P.bonds.q0[k]});
  std::vector<History> held;
  if (friction)
    for (size_t k = 0; k < L.size(); ++k) {
      const size_t i = L.i[k], j = L.j[k];
      if ((i >= owned_ && j >= owned_) || L.shear[k].squaredNorm() == 0) continue;
      held.push_back({B.gid[i], B.gid[j], L.shear[k]});
    }

  // Migration: an owned bead whose centre left the brick goes to its new owner with its bonds,
  // wall and mesh histories, pair histories and adhesive bonds.
  std::vector<int> dest(owned_);
  for (size_t l = 0; l < owned_; ++l) {
    P.domain.wrap(B.x[l]);
    dest[l] = regions_.owner(B.x[l]);
  }
  // Rebalancing: new cuts from Zoltan when the largest part would exceed the mean by the bound.
  // Time weights are known after enough timed steps (the same count on every rank).
  System::RcbState& rcb = global_.rcb_;
  const bool known = !timed_ || rcb.steps_timed >= kTimedSteps;
  const double weight = timed_ ? rcb.busy / static_cast<double>(std::max<size_t>(1, owned_)) : 1;
  if (global_.decomposition_.balance == Decomposition::Balance::Rcb && known) {
    std::vector<double> parts(ranks, 0);
    for (int d : dest) parts[d] += weight;
    comm_.sum(parts.data(), ranks);
    const double mean = std::accumulate(parts.begin(), parts.end(), 0.0) / ranks;
    const double imbalance = mean > 0 ? *std::max_element(parts.begin(), parts.end()) / mean : 1;
    // Not again while the parts are as even as the last cut could make them (beads sharing a
    // coordinate go to one side of a cut).
    if (imbalance > global_.decomposition_.imbalance * std::max(1.0, rcb.cut_imbalance)) {
      const std::vector<Vec3> points(B.x.begin(),
                                     B.x.begin() + static_cast<std::ptrdiff_t>(owned_));
      const std::vector<double> weights(timed_ ? owned_ : 0, weight);
      regions_ = parallel::rcb(comm_, points, regions_, timed_ ? &weights : nullptr);
      std::fill(parts.begin(), parts.end(), 0.0);
      for (size_t l = 0; l < owned_; ++l) parts[dest[l] = regions_.owner(B.x[l])] += weight;
      comm_.sum(parts.data(), ranks);
      rcb.cut_imbalance = *std::max_element(parts.begin(), parts.end()) / mean;
      rcb.boxes = regions_.box;
      ++rebalances_;
    }
    rcb.busy = 0;
    rcb.steps_timed = 0;
  }
  std::vector<std::vector<char>> beads_to(ranks), bonds_to(ranks), history_to(ranks),
      mesh_to(ranks), glue_to(ranks);
  std::vector<uint64_t> n_beads(ranks, 0), n_bonds(ranks, 0), n_history(ranks, 0), n_mesh(ranks, 0),
      n_glue(ranks, 0);
  const std::vector<std::vector<Vec3>*> carried = travelling();
  for (size_t l = 0; l < owned_; ++l) {
    if (dest[l] == rank) continue;
    pack_bead(beads_to[dest[l]], B, l, rot_);
    for (const std::vector<Vec3>* a : carried) Out{beads_to[dest[l]]}((*a)[l]);
    ++n_beads[dest[l]];
  }
  auto leaving = [&](size_t l) { return l < owned_ && dest[l] != rank; };
  for (size_t k = 0; k < P.bonds.size(); ++k)
    for (size_t end : {static_cast<size_t>(P.bonds.i[k]), static_cast<size_t>(P.bonds.j[k])})
      if (leaving(end)) {
        Out{bonds_to[dest[end]]}(bonds[k]);
        ++n_bonds[dest[end]];
      }
  if (friction)
    for (size_t k = 0; k < L.size(); ++k)
      for (size_t end : {static_cast<size_t>(L.i[k]), static_cast<size_t>(L.j[k])})
        if (leaving(end) && L.shear[k].squaredNorm() > 0) {
          Out{history_to[dest[end]]}(History{B.gid[L.i[k]], B.gid[L.j[k]], L.shear[k]});
          ++n_history[dest[end]];
        }
  std::vector<MeshContact> contacts;
  for (size_t m = 0; m < P.meshes.size(); ++m) {
    const MeshWall::Contacts& c = P.meshes[m].contacts;
    for (size_t k = 0; k < c.size(); ++k) {
      const MeshContact mc{static_cast<int32_t>(m), B.gid[c.bead[k]], c.normal[k], c.shear[k]};
      if (!leaving(c.bead[k])) {
        contacts.push_back(mc);
        continue;
      }
      Out{mesh_to[dest[c.bead[k]]]}(mc);
      ++n_mesh[dest[c.bead[k]]];
    }
  }
  std::vector<Adhesive> glue;
  const AdhesiveBonds& ad = P.adhesives;
  for (size_t k = 0; k < ad.size(); ++k) {
    const Adhesive a{ad.gid[k],    B.gid[ad.bead[k]], ad.wall[k],   ad.type[k],
                     ad.anchor[k], ad.area[k],        ad.opening[k]};
    if (!leaving(ad.bead[k])) {
      glue.push_back(a);
      continue;
    }
    Out{glue_to[dest[ad.bead[k]]]}(a);
    ++n_glue[dest[ad.bead[k]]];
  }
  std::vector<std::vector<char>> out(ranks);
  for (int s = 0; s < ranks; ++s) {
    if (s == rank) continue;
    const std::vector<char>* part[5] = {&beads_to[s], &bonds_to[s], &history_to[s], &mesh_to[s],
                                        &glue_to[s]};
    const uint64_t count[5] = {n_beads[s], n_bonds[s], n_history[s], n_mesh[s], n_glue[s]};
    if (count[0] == 0) continue;
    for (int k = 0; k < 5; ++k) {
      pack(out[s], count[k]);
      out[s].insert(out[s].end(), part[k]->begin(), part[k]->end());
    }
  }
  const std::vector<std::vector<char>> got = comm_.all_to_all(out);

  // The owned beads: those that stayed, then the arrivals in rank order.
  std::vector<int> stay;
  for (size_t l = 0; l < owned_; ++l)
    if (dest[l] == rank) stay.push_back(static_cast<int>(l));
  Beads next = B;
  next.permute(stay);
  std::vector<std::vector<Vec3>> kept_values(carried.size());
  for (size_t c = 0; c < carried.size(); ++c)
    for (int l : stay) kept_values[c].push_back((*carried[c])[l]);
  for (int s = 0; s < ranks; ++s) {
    const char* at = got[s].data();
    if (got[s].empty()) continue;
    const auto nb = unpack<uint64_t>(at);
    for (uint64_t k = 0; k < nb; ++k) {
      unpack_bead(at, next, rot_);
      for (std::vector<Vec3>& values : kept_values) values.push_back(take<Vec3>(at));
    }
    const auto nbonds = unpack<uint64_t>(at);
    for (uint64_t k = 0; k < nbonds; ++k) bonds.push_back(take<BondRecord>(at));
    const auto nh = unpack<uint64_t>(at);
    for (uint64_t k = 0; k < nh; ++k) held.push_back(take<History>(at));
    const auto nm = unpack<uint64_t>(at);
    for (uint64_t k = 0; k < nm; ++k) contacts.push_back(take<MeshContact>(at));
    const auto ng = unpack<uint64_t>(at);
    for (uint64_t k = 0; k < ng; ++k) glue.push_back(take<Adhesive>(at));
  }
  B = std::move(next);
  owned_ = B.size();
  for (size_t c = 0; c < carried.size(); ++c) *carried[c] = std::move(kept_values[c]);

  exchange_ghosts(cutoff);
  for (std::vector<Vec3>* a : carried) a->resize(B.size(), Vec3::Zero());
  for (size_t l = 0; l < mapped_.size(); ++l) local_of_gid_[mapped_[l]] = -1;
  mapped_ = B.gid;
  for (size_t l = 0; l < B.size(); ++l) local_of_gid_[B.gid[l]] = static_cast<int>(l);
  auto local = [&](int64_t gid) { return local_of_gid_[gid]; };

  // The bonds of the owned beads, in gid order.
  std::sort(bonds.begin(), bonds.end(),
            [](const BondRecord& a, const BondRecord& b) { return a.gid < b.gid; });
  bonds.erase(std::unique(bonds.begin(), bonds.end(),
                          [](const BondRecord& a, const BondRecord& b) { return a.gid == b.gid; }),
              bonds.end());
  Bonds kept;
  for (const BondRecord& r : bonds) {
    const int i = local(r.bead_i), j = local(r.bead_j);
    const bool has_i = i >= 0 && static_cast<size_t>(i) < owned_,
               has_j = j >= 0 && static_cast<size_t>(j) < owned_;
    if (!has_i && !has_j) continue;
    if (i < 0 || j < 0)
      throw Error(fmt::format("bond {} reaches beyond the ghost cut-off {:.4g} m", r.gid, cutoff));
    kept.i.push_back(i);
    kept.j.push_back(j);
    kept.gid.push_back(r.gid);
    kept.type.push_back(r.type);
    kept.length0.push_back(r.length0);
    kept.d_i.push_back(r.d_i);
    kept.q0.push_back(r.q0);
  }
  P.bonds = std::move(kept);
  std::stable_sort(contacts.begin(), contacts.end(),
                   [&](const MeshContact& a, const MeshContact& b) {
    return local(a.bead) < local(b.bead);
  });
  for (MeshWall& m : P.meshes) m.contacts.clear();
  for (const MeshContact& c : contacts)
    P.meshes[c.mesh].contacts.push_back(local(c.bead), c.normal, c.shear);
  std::sort(glue.begin(), glue.end(),
            [](const Adhesive& a, const Adhesive& b) { return a.gid < b.gid; });
  AdhesiveBonds glued;
  glued.next_gid = P.adhesives.next_gid;
  for (const Adhesive& a : glue) {
    glued.bead.push_back(local(a.bead));
    glued.wall.push_back(a.wall);
    glued.type.push_back(a.type);
    glued.gid.push_back(a.gid);
    glued.anchor.push_back(a.anchor);
    glued.area.push_back(a.area);
    glued.opening.push_back(a.opening);
  }
  P.adhesives = std::move(glued);

  // The list: the pairs with an owned bead, each with the history it had.
  NeighborList& list = part_.neighbors_;
  const ContactExclusion excluded{part_.contact_.exclusion_bonds, &P.book.bonded_pairs};
  const Vec3 box = P.domain.length();
  const auto& mine = regions_.box[rank];
  auto extent = [&](int k) {
    const double l = std::max(mine[2 * k], P.domain.lo[k]),
                 h = std::min(mine[2 * k + 1], P.domain.hi[k]);
    return std::min(1.0, (h - l + 2 * cutoff) / box[k]);
  };
  const double occupied = extent(0) * extent(1);
  // The histories held, named by the new local indices, are what the build carries over.
  list.i.clear();
  list.j.clear();
  list.shear.clear();
  for (const History& h : held) {
    const int a = local(h.a), b = local(h.b);
    if (a < 0 || b < 0) continue;
    list.i.push_back(a);
    list.j.push_back(b);
    list.shear.push_back(h.shear);
  }
  list.build(B, P.domain, excluded, friction, nullptr, global_.kernels_->threads, occupied);
  size_t n = 0;
  for (size_t k = 0; k < list.size(); ++k)
    if (static_cast<size_t>(list.i[k]) < owned_ || static_cast<size_t>(list.j[k]) < owned_) {
      list.i[n] = list.i[k];
      list.j[n] = list.j[k];
      if (friction) list.shear[n] = list.shear[k];
      ++n;
    }
  list.i.resize(n);
  list.j.resize(n);
  if (friction) list.shear.resize(n);
  P.book.max_drift2 = 0;
  choose_kernels();
  record_load();
}

void DistributedRun::exchange_ghosts(double cutoff) {
  Beads& B = part_.scene_.beads;
  const int rank = comm_.rank(), ranks = comm_.size();
  std::vector<std::vector<char>> out(ranks);
  std::vector<std::vector<int>> beads(ranks);
  std::vector<int> near;
  for (size_t l = 0; l < owned_; ++l) {
    regions_.near(B.x[l], cutoff, rank, near);
    for (int s : near) {
      pack_bead(out[s], B, l, rot_);
      beads[s].push_back(static_cast<int>(l));
    }
  }
  const std::vector<std::vector<char>> got = comm_.all_to_all(out);
  send_to_.clear();
  send_beads_.clear();
  for (int s = 0; s < ranks; ++s)
    if (!beads[s].empty()) {
      send_to_.push_back(s);
      send_beads_.push_back(std::move(beads[s]));
    }
  recv_from_.clear();
  recv_first_.clear();
  for (int s = 0; s < ranks; ++s) {
    if (got[s].empty()) continue;
    recv_from_.push_back(s);
    recv_first_.push_back(B.size());
    for (const char* at = got[s].data(); at < got[s].data() + got[s].size();)
      unpack_bead(at, B, rot_);
  }
  recv_first_.push_back(B.size());
  part_.ghost_beads_ = B.size() - owned_;
}

void DistributedRun::record_load() {
  System::RankLoad& l = global_.rank_load_;
  l.owned = static_cast<int64_t>(owned_);
  l.ghosts = static_cast<int64_t>(part_.ghost_beads_);
  l.pairs = static_cast<int64_t>(part_.neighbors_.size());
  l.bonds = static_cast<int64_t>(part_.scene_.bonds.size());
  l.neighbours = static_cast<int64_t>(send_to_.size());
  l.rebalances = rebalances_;
  l.doubles_sent = 0;
  for (const std::vector<int>& b : send_beads_)
    l.doubles_sent += static_cast<int64_t>(b.size()) * (rot_ ? 13 : 9);
}

void DistributedRun::forward() {
  Beads& b = part_.scene_.beads;
  const bool rot = rot_;
  const size_t per = rot ? 13 : 9;
  send_buf_.resize(send_to_.size());
  recv_buf_.resize(recv_from_.size());
  for (size_t k = 0; k < send_to_.size(); ++k) {
    send_buf_[k].resize(per * send_beads_[k].size());
    double* p = send_buf_[k].data();
    for (int l : send_beads_[k]) {
      for (const Vec3* v : {&b.x[l], &b.v[l], &b.w[l]})
        for (int c = 0; c < 3; ++c) *p++ = (*v)[c];
      if (rot)
        for (double c : {b.q[l].w(), b.q[l].x(), b.q[l].y(), b.q[l].z()}) *p++ = c;
    }
  }
  for (size_t k = 0; k < recv_from_.size(); ++k)
    recv_buf_[k].resize(per * (recv_first_[k + 1] - recv_first_[k]));
  comm_.exchange(send_to_, send_buf_, recv_from_, recv_buf_);
  for (size_t k = 0; k < recv_from_.size(); ++k) {
    const double* p = recv_buf_[k].data();
    for (size_t l = recv_first_[k]; l < recv_first_[k + 1]; ++l) {
      for (Vec3* v : {&b.x[l], &b.v[l], &b.w[l]})
        for (int c = 0; c < 3; ++c) (*v)[c] = *p++;
      if (rot) {
        b.q[l] = Quat(p[0], p[1], p[2], p[3]);
        p += 4;
      }
    }
  }
}

double DistributedRun::owned_drift2() const {
  const Beads& b = part_.scene_.beads;
  const std::vector<Vec3>& ref = part_.neighbors_.x_ref;
  double d = 0;
  for (size_t l = 0; l < owned_; ++l) d = std::max(d, (b.x[l] - ref[l]).squaredNorm());
  return d;
}

const Scene& DistributedRun::whole_scene() {
  const Beads& B = part_.scene_.beads;
  std::vector<char> mine;
  for (size_t l = 0; l < owned_; ++l) {
    pack(mine, static_cast<int32_t>(global_of_gid_[B.gid[l]]));
    Out{mine}(B.x[l]);
  }
  const std::vector<char> all = comm_.all_gather(mine);
  Scene& G = global_.scene_;
  for (const char* at = all.data(); at < all.data() + all.size();) {
    const auto g = unpack<int32_t>(at);
    G.beads.x[g] = take<Vec3>(at);
  }
  return G;
}

void DistributedRun::gather() {
  const Scene& P = part_.scene_;
  const NeighborList& PL = part_.neighbors_;
  const Beads& B = P.beads;
  const bool rot = rot_, history = friction_;
  auto global = [&](size_t l) { return global_of_gid_[B.gid[l]]; };
  std::vector<char> mine;
  pack(mine, static_cast<uint64_t>(owned_));
  for (size_t l = 0; l < owned_; ++l) {
    pack(mine, static_cast<int32_t>(global(l)));
    for (const auto* a : {&B.x, &B.v, &B.w, &B.f, &B.t, &PL.x_ref}) Out{mine}((*a)[l]);
    if (rot) Out{mine}(B.q[l]);
    if (friction_)
      for (const PlaneWall& w : P.walls) Out{mine}(w.shear[l]);
  }
  // Each pair once: from the owner of its bead of lower global index.
  std::vector<char> pairs;
  uint64_t npairs = 0;
  for (size_t k = 0; k < PL.size(); ++k) {
    const int gi = global(PL.i[k]), gj = global(PL.j[k]);
    const bool lower_is_i = gi < gj;
    if (static_cast<size_t>(lower_is_i ? PL.i[k] : PL.j[k]) >= owned_) continue;
    ++npairs;
    pack(pairs, static_cast<int32_t>(std::min(gi, gj)));
    pack(pairs, static_cast<int32_t>(std::max(gi, gj)));
    if (history) Out{pairs}(lower_is_i ? PL.shear[k] : Vec3(-PL.shear[k]));
  }
  pack(mine, npairs);
  mine.insert(mine.end(), pairs.begin(), pairs.end());
  uint64_t ncontacts = 0;
  for (const MeshWall& m : P.meshes) ncontacts += m.contacts.size();
  pack(mine, ncontacts);
  for (size_t m = 0; m < P.meshes.size(); ++m) {
    const MeshWall::Contacts& c = P.meshes[m].contacts;
    for (size_t k = 0; k < c.size(); ++k)
      Out{mine}(MeshContact{static_cast<int32_t>(m), global(c.bead[k]), c.normal[k], c.shear[k]});
  }
  pack(mine, static_cast<uint64_t>(P.adhesives.size()));
  for (size_t k = 0; k < P.adhesives.size(); ++k) {
    pack(mine, P.adhesives.gid[k]);
    pack(mine, P.adhesives.opening[k]);
  }
  pack(mine, static_cast<uint64_t>(P.broken_adhesives.size()));
  for (const BrokenBond& e : P.broken_adhesives) Out{mine}(e);

  // The walls' forces: sums of the owned beads' parts.
  std::vector<double> loads;
  for (const PlaneWall& w : P.walls) loads.insert(loads.end(), w.force.data(), w.force.data() + 3);
  for (const MeshWall& m : P.meshes) {
    loads.insert(loads.end(), m.force.data(), m.force.data() + 3);
    loads.insert(loads.end(), m.torque.data(), m.torque.data() + 3);
  }
  comm_.sum(loads.data(), static_cast<int>(loads.size()));
  double drift = owned_drift2();
  comm_.max(&drift, 1);

  const std::vector<char> all = comm_.all_gather(mine);
  Scene& G = global_.scene_;
  NeighborList& GL = global_.neighbors_;
  struct Pair {
    int32_t i, j;
    Vec3 shear;
  };
  std::vector<Pair> list;
  std::vector<MeshContact> contacts;
  std::vector<BrokenBond> unglued;
  for (const char* at = all.data(); at < all.data() + all.size();) {
    const auto n = unpack<uint64_t>(at);
    for (uint64_t k = 0; k < n; ++k) {
      const auto g = unpack<int32_t>(at);
      for (auto* a : {&G.beads.x, &G.beads.v, &G.beads.w, &G.beads.f, &G.beads.t, &GL.x_ref})
        (*a)[g] = take<Vec3>(at);
      if (rot) G.beads.q[g] = take<Quat>(at);
      if (friction_)
        for (PlaneWall& w : G.walls) w.shear[g] = take<Vec3>(at);
    }
    const auto np = unpack<uint64_t>(at);
    for (uint64_t k = 0; k < np; ++k) {
      Pair p;
      p.i = unpack<int32_t>(at);
      p.j = unpack<int32_t>(at);
      p.shear = history ? take<Vec3>(at) : Vec3::Zero();
      list.push_back(p);
    }
    const auto nc = unpack<uint64_t>(at);
    for (uint64_t k = 0; k < nc; ++k) contacts.push_back(take<MeshContact>(at));
    const auto na = unpack<uint64_t>(at);
    for (uint64_t k = 0; k < na; ++k) {
      const auto gid = unpack<int64_t>(at);
      const double opening = unpack<double>(at);
      const auto it = std::lower_bound(G.adhesives.gid.begin(), G.adhesives.gid.end(), gid);
      G.adhesives.opening[it - G.adhesives.gid.begin()] = opening;
    }
    const auto nu = unpack<uint64_t>(at);
    for (uint64_t k = 0; k < nu; ++k) unglued.push_back(take<BrokenBond>(at));
  }
  std::sort(list.begin(), list.end(),
            [](const Pair& a, const Pair& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  GL.i.resize(list.size());
  GL.j.resize(list.size());
  GL.shear.resize(history ? list.size() : 0);
  for (size_t k = 0; k < list.size(); ++k) {
    GL.i[k] = list[k].i;
    GL.j[k] = list[k].j;
    if (history) GL.shear[k] = list[k].shear;
  }
  GL.builds = PL.builds;
  // Each mesh's contacts sorted by bead (a bead's in the order its owner held them).
  std::stable_sort(contacts.begin(), contacts.end(),
                   [](const MeshContact& a, const MeshContact& b) { return a.bead < b.bead; });
  for (size_t m = 0; m < G.meshes.size(); ++m) {
    MeshWall& gm = G.meshes[m];
    const MeshWall& pm = P.meshes[m];
    gm.centre = pm.centre;
    gm.orientation = pm.orientation;
    gm.velocity = pm.velocity;
    gm.angular_velocity = pm.angular_velocity;
    gm.contacts.clear();
  }
  for (const MeshContact& c : contacts)
    G.meshes[c.mesh].contacts.push_back(static_cast<int32_t>(c.bead), c.normal, c.shear);
  size_t at = 0;
  for (size_t w = 0; w < G.walls.size(); ++w, at += 3) {
    G.walls[w].point = P.walls[w].point;
    G.walls[w].velocity = P.walls[w].velocity;
    G.walls[w].force = Vec3(loads[at], loads[at + 1], loads[at + 2]);
  }
  for (MeshWall& m : G.meshes) {
    m.force = Vec3(loads[at], loads[at + 1], loads[at + 2]);
    m.torque = Vec3(loads[at + 3], loads[at + 4], loads[at + 5]);
    at += 6;
  }
  G.time = P.time;
  G.step = P.step;
  G.book.max_drift2 = drift;

  // The failures in the order they happened (every rank holds the whole bond log; the
  // adhesive bonds' are their owners').
  for (const BrokenBond& e : P.broken_bonds) {
    const auto it = std::lower_bound(G.bonds.gid.begin(), G.bonds.gid.end(), e.bond_gid);
    G.broken_bonds.push_back(e);
    G.remove_bond(static_cast<size_t>(it - G.bonds.gid.begin()));
  }
  std::sort(unglued.begin(), unglued.end(), [](const BrokenBond& a, const BrokenBond& b) {
    return a.time != b.time ? a.time < b.time : a.bond_gid < b.bond_gid;
  });
  for (const BrokenBond& e : unglued) {
    const auto it = std::lower_bound(G.adhesives.gid.begin(), G.adhesives.gid.end(), e.bond_gid);
    G.adhesives.remove(static_cast<size_t>(it - G.adhesives.gid.begin()));
  }
  G.broken_adhesives.insert(G.broken_adhesives.end(), unglued.begin(), unglued.end());
}

void DistributedRun::raise_if_failed(double failed) {
  if (failed == 0) return;
  const std::string message = comm_.first_message(error_);
  throw Error(message);
}

void DistributedRun::after_drift() {
  forward();
  // A list build when any bead has moved half the skin, as one process decides.
  double flags[2] = {owned_drift2(), error_.empty() ? 0.0 : 1.0};
  comm_.max(flags, 2);
  raise_if_failed(flags[1]);
  const double half = 0.5 * part_.neighbors_.skin;
  if (flags[0] > half * half) rebuild();
}

void DistributedRun::after_forces() {
  // Each failure is told by the owner of the bond's first bead, with what every rank needs to
  // apply it as one process does (System::break_bonds, Scene::remove_bond).
  Scene& P = part_.scene_;
  auto& breaking = part_.kernels_->breaking;
  struct Failure {
    BrokenBond log;
    int32_t chain_i, position_i, split;
  };
  std::vector<char> mine;
  for (const auto& e : breaking) {
    const int i = P.bonds.i[e.bond], j = P.bonds.j[e.bond];
    if (static_cast<size_t>(i) >= owned_) continue;
    const BrokenBond log{P.bonds.gid[e.bond],
                         P.beads.gid[i],
                         P.beads.gid[j],
                         P.bonds.type[e.bond],
                         P.time,
                         P.beads.x[i] + 0.5 * P.domain.minimum_image(P.beads.x[j] - P.beads.x[i]),
                         {e.ratio[0], e.ratio[1], e.ratio[2], e.ratio[3]}};
    Out{mine}(log);
    pack(mine, P.beads.chain[i]);
    pack(mine, P.beads.position_in_fibre[i]);
    pack(mine, std::max(P.beads.position_in_fibre[i], P.beads.position_in_fibre[j]));
  }
  breaking.clear();
  double flags[2] = {mine.empty() ? 0.0 : 1.0, error_.empty() ? 0.0 : 1.0};
  comm_.max(flags, 2);
  raise_if_failed(flags[1]);
  if (flags[0] == 0) return;
  const std::vector<char> all = comm_.all_gather(mine);
  std::vector<Failure> failures;
  for (const char* at = all.data(); at < all.data() + all.size();) {
    Failure f;
    f.log = take<BrokenBond>(at);
    f.chain_i = unpack<int32_t>(at);
    f.position_i = unpack<int32_t>(at);
    f.split = unpack<int32_t>(at);
    failures.push_back(f);
  }
  std::sort(failures.begin(), failures.end(),
            [](const Failure& a, const Failure& b) { return a.log.bond_gid > b.log.bond_gid; });
  // In decreasing bond order; a fibre cut twice in a step: the second cut finds bead i in the
  // chain the first one gave it.
  struct Relabel {
    int32_t from, split, to;
  };
  std::vector<Relabel> done;
  for (const Failure& f : failures) {
    const auto it = std::lower_bound(P.bonds.gid.begin(), P.bonds.gid.end(), f.log.bond_gid);
    if (it != P.bonds.gid.end() && *it == f.log.bond_gid)
      P.bonds.remove(static_cast<size_t>(it - P.bonds.gid.begin()));
    if (P.bond_types[f.log.type].fibre_bond) {
      int32_t chain = f.chain_i;
      for (const Relabel& r : done)
        if (chain == r.from && f.position_i >= r.split) chain = r.to;
      const int32_t fresh = P.book.next_chain++;
      for (size_t k = 0; k < P.beads.size(); ++k)
        if (P.beads.chain[k] == chain && P.beads.position_in_fibre[k] >= f.split)
          P.beads.chain[k] = fresh;
      done.push_back({chain, f.split, fresh});
    } else {
      const auto key = std::minmax(f.log.gid_i, f.log.gid_j);
      auto& bonded = P.book.bonded_pairs;
      const auto at =
          std::lower_bound(bonded.begin(), bonded.end(), std::make_pair(key.first, key.second));
      if (at != bonded.end() && *at == std::make_pair(key.first, key.second)) bonded.erase(at);
    }
    P.broken_bonds.push_back(f.log);
  }
  rebuild();  // the freed pairs may touch from now on
}

std::vector<std::vector<Vec3>*> DistributedRun::travelling() {
  std::vector<std::vector<Vec3>*> carried;
  if (friction_)
    for (PlaneWall& w : part_.scene_.walls) carried.push_back(&w.shear);
  if (part_.integration_.bond_substeps > 1)
    for (auto* a : {&part_.bond_f_, &part_.bond_t_, &part_.mean_v_, &part_.mean_w_})
      carried.push_back(a);
  return carried;
}

void DistributedRun::step_substepped() {
  // System::step_bonds_substepped, with the ghosts forwarded after each sub-step's drift and the
  // failures of each sub-step applied on every rank (after_forces).
  part_.begin_substeps();
  for (int k = 0; k < part_.integration_.bond_substeps; ++k) {
    attempt([this] { part_.compute_bond_forces(); });
    after_forces();
    attempt([this] { part_.bond_substep_drift(); });
    forward();
  }
  attempt([this] {
    part_.move_walls();
    part_.scene_.time += part_.integration_.dt;
    ++part_.scene_.step;
  });
  part_.swap_mean_velocities();
  after_drift();  // the ghosts' mean velocities; a list build when due
  attempt([this] { part_.compute_other_forces(); });
  after_forces();
  part_.swap_mean_velocities();
  part_.end_substeps();
}

void DistributedRun::step() {
  const double dt = part_.integration_.dt;
  const bool verlet = part_.integration_.scheme == Scheme::VelocityVerlet;
  auto drift = [&](double kick) {
    attempt([&] {
      part_.kick_and_drift(kick, dt);
      part_.move_walls();
      part_.scene_.time += dt;
      ++part_.scene_.step;
    });
    after_drift();
  };
  if (verlet) drift(0.5 * dt);
  attempt([this] { part_.compute_forces(); });
  after_forces();
  if (verlet)
    part_.integrate_second_half();
  else
    drift(dt);
}

void DistributedRun::run(int64_t steps) {
  start();
  const int every = part_.integration_.check_every;
  for (int64_t n = 0; n < steps; ++n) {
    if (part_.integration_.bond_substeps > 1)
      step_substepped();
    else
      step();
    if (every > 0 && part_.scene_.step % every == 0) attempt([this] { part_.check_stability(); });
    ++global_.rcb_.steps_timed;
  }
  double failed = error_.empty() ? 0.0 : 1.0;
  comm_.max(&failed, 1);
  raise_if_failed(failed);
  gather();
}

}  // namespace fibredem
