#include "fibredem/integrate/system.hpp"
#include "../interactions/force_kernels.hpp"
#include "distributed_run.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

System::System() = default;
System::~System() = default;
System::System(System&&) noexcept = default;

// A copy is independent: the force kernels (function pointers and tables) are cloned.
System::System(const System& o)
    : scene_(o.scene_),
      contact_(o.contact_),
      integration_(o.integration_),
      neighbors_(o.neighbors_),
      force_hooks_(o.force_hooks_),
      kernels_(o.kernels_ ? std::make_unique<ForceKernels>(*o.kernels_) : nullptr),
      comm_(o.comm_),
      ghost_beads_(o.ghost_beads_),
      defer_bond_failures_(o.defer_bond_failures_),
      rank_load_(o.rank_load_),
      decomposition_(o.decomposition_),
      rcb_(o.rcb_) {}

System& System::operator=(const System& o) {
  if (this != &o) *this = System(o);
  return *this;
}
System& System::operator=(System&&) noexcept = default;

void System::distribute(parallel::Communicator comm, Decomposition d) {
  const std::string conflict = comm.distributed() ? d.conflict(comm.size()) : "";
  if (!conflict.empty()) throw Error(conflict);
  comm_ = comm;
  decomposition_ = d;
}

Scene& System::edit() {
  kernels_.reset();
  return scene_;
}

ContactSettings& System::edit_contact() {
  kernels_.reset();
  return contact_;
}

IntegrationSettings& System::edit_integration() {
  kernels_.reset();
  return integration_;
}

void System::set_dt(double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) throw Error(fmt::format("time step {} s is not > 0", dt));
  integration_.dt = dt;
}

void System::set_damping(double global, double local) {
  if (!(global >= 0) || !(local >= 0 && local < 1))
    throw Error(fmt::format("damping must be ≥ 0 (global {}, local {} < 1)", global, local));
  integration_.global_damping = global;
  integration_.local_damping = local;
}

double System::set_bond_shapes() {
  const double released = energies().bond();
  scene_.set_bond_references();
  compute_forces();
  return released;
}

void System::set_up() {
  if (scene_.beads.size() == 0) throw Error("the scene has no beads");
  for (int k = 0; k < 3; ++k)
    if (!(scene_.domain.hi[k] > scene_.domain.lo[k]))
      throw Error(fmt::format("the domain is empty in direction {} (lo {:.4g} m ≥ hi {:.4g} m)",
                              "xyz"[k], scene_.domain.lo[k], scene_.domain.hi[k]));
  if ((!scene_.walls.empty() || !scene_.meshes.empty()) && contact_.normal == NormalLaw::None)
    throw Error("walls need a contact law: set contact.model to \"hertz\" or \"linear\"");
  for (PlaneWall& w : scene_.walls) {
    if (w.normal.norm() == 0) throw Error(fmt::format("wall '{}' has a zero normal", w.name));
    w.normal.normalize();
  }
  for (const AdhesiveType& t : scene_.adhesive_types)
    if (const std::string why = t.invalid(); !why.empty()) throw Error(why);
  double amin = kInfinity, amax = 0;
  for (double a : scene_.beads.radius) {
    amin = std::min(amin, a);
    amax = std::max(amax, a);
  }
  if (contact_.skin < 0) contact_.skin = ContactSettings::kSkinPerRadius * amin;
  neighbors_.skin = contact_.skin;
  if (contact_.normal != NormalLaw::None)
    for (int k = 0; k < 3; ++k)
      if (scene_.domain.periodic[k] && scene_.domain.length()[k] < 2 * (2 * amax + contact_.skin))
        throw Error(
            fmt::format("the periodic box is {:.4g} m long in {}, less than twice the "
                        "contact cut-off {:.4g} m",
                        scene_.domain.length()[k], "xyz"[k], 2 * amax + contact_.skin));
  kernels_ = ForceKernels::choose(scene_, contact_, integration_.threads);
  for (PlaneWall& w : scene_.walls)
    if (kernels_->friction) w.shear.resize(scene_.beads.size(), Vec3::Zero());

  const std::string conflict = integration_.substep_conflict();
  if (!conflict.empty()) throw Error(conflict);
  const TimeStepEstimate est = estimate_step();
  if (integration_.dt <= 0 || integration_.auto_dt) {
    integration_.dt = est.safe_step(integration_.safety);
    integration_.auto_dt = true;
  } else if (integration_.dt > est.dt_critical) {
    throw Error(
        fmt::format("time step {:.4g} s exceeds the critical step {:.4g} s set by {}; "
                    "use dt ≤ {:.4g} s or dt = \"auto\"",
                    integration_.dt, est.dt_critical, est.limited_by,
                    est.safe_step(integration_.safety)));
  } else if (integration_.dt > est.dt_resonance) {
    throw Error(fmt::format(
        "time step {:.4g} s with {} bond sub-steps exceeds {:.4g} s, a third of the shortest "
        "bond period, where the sub-steps resonate with the outer step; use dt ≤ {:.4g} s or "
        "dt = \"auto\"",
        integration_.dt, integration_.bond_substeps, est.dt_resonance, est.dt_resonance));
  }
  if (!std::isfinite(integration_.dt) || integration_.dt <= 0)
    throw Error("no time step: the scene has no interaction and no dt was given");
  rebuild_neighbors(false);
  if (integration_.scheme == Scheme::VelocityVerlet) {
    // The first half kick needs forces; evaluating them must not advance the contact history
    // or the wall forces (as LAMMPS/LIGGGHTS set-up, shearupdate = 0).
    std::vector<Vec3> pair_shear = neighbors_.shear;
    std::vector<PlaneWall> walls = scene_.walls;
    std::vector<MeshWall> meshes = scene_.meshes;
    std::vector<double> opening = scene_.adhesives.opening;
    compute_forces({scene_.beads.f, scene_.beads.t, pair_shear, walls, meshes, opening});
  }
}

void System::resume(NeighborList saved) {
  neighbors_ = std::move(saved);
  kernels_ = ForceKernels::choose(scene_, contact_, integration_.threads);
}

std::string System::kernel_description() const {
  return kernels_ ? kernels_->description : std::string("not set up");
}

// new[k] = old[order[k]] for a per-bead array; an empty (unused) one stays empty.
static void reorder(std::vector<Vec3>& a, const std::vector<int>& order) {
  if (a.empty()) return;
  std::vector<Vec3> p(order.size());
  for (size_t k = 0; k < order.size(); ++k) p[k] = a[order[k]];
  a.swap(p);
}

void System::rebuild_neighbors(bool allow_sort) {
  for (Vec3& x : scene_.beads.x) scene_.domain.wrap(x);
  if (contact_.normal == NormalLaw::None) {  // no pairs to list
    neighbors_.i.clear();
    neighbors_.j.clear();
    neighbors_.shear.clear();
    neighbors_.x_ref = scene_.beads.x;
    scene_.book.max_drift2 = 0;
    return;
  }
  const ContactExclusion excluded{contact_.exclusion_bonds, &scene_.book.bonded_pairs};
  const bool history = kernels_->friction;
  if (allow_sort && integration_.sort_every > 0 &&
      scene_.step - scene_.book.last_sort_step >= integration_.sort_every) {
    std::vector<int> order;
    neighbors_.build(scene_.beads, scene_.domain, excluded, history, &order, kernels_->threads);
    std::vector<int> new_of_old(order.size());
    for (size_t k = 0; k < order.size(); ++k) new_of_old[order[k]] = static_cast<int>(k);
    scene_.beads.permute(order);
    for (std::vector<Vec3>* a : {&bond_f_, &bond_t_, &mean_v_, &mean_w_}) reorder(*a, order);
    scene_.bonds.remap(new_of_old);
    // The list just built (and its history) still names beads by their old index.
    for (int32_t& a : neighbors_.i) a = new_of_old[a];
    for (int32_t& a : neighbors_.j) a = new_of_old[a];
    for (PlaneWall& w : scene_.walls) reorder(w.shear, order);
    for (MeshWall& m : scene_.meshes) m.renumber(new_of_old);
    scene_.adhesives.remap(new_of_old);
    scene_.book.last_sort_step = scene_.step;
  }
  neighbors_.build(scene_.beads, scene_.domain, excluded, history, nullptr, kernels_->threads);
  scene_.book.max_drift2 = 0;
}

void System::compute_forces() {
  if (!kernels_) throw Error("System::set_up() must be called before computing forces");
  compute_forces({scene_.beads.f, scene_.beads.t, neighbors_.shear, scene_.walls, scene_.meshes,
                  scene_.adhesives.opening});
}

void System::compute_forces(const ForceOutput& out, bool bonds) {
  // Gravity and the global damping −α m v, −α I ω (of moving beads: beads with prescribed motion
  // are not damped) start the sums; the local damping, which needs the whole force, ends them.
  Beads& b = scene_.beads;
  const double a = integration_.global_damping;
  parallel::for_chunks(b.size(), kernels_->threads,
                       [&](int, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
    for (size_t i = begin; i < end; ++i) {
      const double damped = b.inv_mass[i] > 0 && a > 0 ? a : 0.0;
      b.f[i] = b.mass[i] * (scene_.gravity - damped * b.v[i]);
      b.t[i] = -damped * b.inertia[i] * b.w[i];
    }
  });
  kernels_->breaking.clear();
  const ForceInput in{scene_, neighbors_, integration_.dt, scene_.beads.size() - ghost_beads_};
  if (bonds && kernels_->bonds[0]) kernels_->bonds[0](in, out, *kernels_, nullptr);
  if (kernels_->contacts[0]) kernels_->contacts[0](in, out, *kernels_, nullptr);
  if (kernels_->walls[0]) kernels_->walls[0](in, out, *kernels_, nullptr);
  if (kernels_->meshes[0]) kernels_->meshes[0](in, out, *kernels_, nullptr);
  kernels_->adhesive_breaking.clear();
  if (kernels_->adhesion[0]) kernels_->adhesion[0](in, out, *kernels_, nullptr);
  if (!force_hooks_.empty()) {
    const std::function<const Scene&()> alone = [this]() -> const Scene& { return scene_; };
    const HookStep step{scene_, integration_.dt, scene_.beads.size() - ghost_beads_,
                        whole_scene_ ? whole_scene_ : alone};
    for (auto& hook : force_hooks_) hook.apply(step);
  }
  apply_local_damping();
  if (!kernels_->breaking.empty() && !defer_bond_failures_) break_bonds();
  if (!kernels_->adhesive_breaking.empty()) break_adhesives();
}

void System::compute_bond_forces() {
  const size_t N = scene_.beads.size();
  bond_f_.assign(N, Vec3::Zero());
  bond_t_.assign(N, Vec3::Zero());
  if (!kernels_->bonds[0]) return;
  kernels_->breaking.clear();
  const ForceInput in{scene_, neighbors_, integration_.dt / integration_.bond_substeps,
                      scene_.beads.size() - ghost_beads_};
  kernels_->bonds[0](in,
                     {bond_f_, bond_t_, neighbors_.shear, scene_.walls, scene_.meshes,
                      scene_.adhesives.opening},
                     *kernels_, nullptr);
  if (!kernels_->breaking.empty() && !defer_bond_failures_) break_bonds();
}

void System::apply_local_damping() {
  // Kinematic beads (prescribed motion) are not damped.
  Beads& b = scene_.beads;
  const double al = integration_.local_damping;
  if (al <= 0) return;
  parallel::for_chunks(b.size(), kernels_->threads,
                       [&](int, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
    for (size_t i = begin; i < end; ++i)
      if (b.inv_mass[i] > 0)
        for (int k = 0; k < 3; ++k) {
          b.f[i][k] -= al * std::fabs(b.f[i][k]) * (b.v[i][k] > 0 ? 1 : b.v[i][k] < 0 ? -1 : 0);
          b.t[i][k] -= al * std::fabs(b.t[i][k]) * (b.w[i][k] > 0 ? 1 : b.w[i][k] < 0 ? -1 : 0);
        }
  });
}

void System::break_bonds() {
  auto& brk = kernels_->breaking;
  std::sort(brk.begin(), brk.end(), [](auto& p, auto& q) { return p.bond > q.bond; });
  for (const auto& e : brk) {
    const size_t n = e.bond;
    const int i = scene_.bonds.i[n], j = scene_.bonds.j[n];
    BrokenBond log{scene_.bonds.gid[n],
                   scene_.beads.gid[i],
                   scene_.beads.gid[j],
                   scene_.bonds.type[n],
                   scene_.time,
                   scene_.beads.x[i] +
                       0.5 * scene_.domain.minimum_image(scene_.beads.x[j] - scene_.beads.x[i]),
                   {e.ratio[0], e.ratio[1], e.ratio[2], e.ratio[3]}};
    scene_.broken_bonds.push_back(log);
    scene_.remove_bond(n);
  }
  brk.clear();
  rebuild_neighbors(false);  // the freed pairs may touch from now on
}

void System::break_adhesives() {
  auto& brk = kernels_->adhesive_breaking;
  AdhesiveBonds& ad = scene_.adhesives;
  for (const auto& e : brk) {  // in bond order
    const size_t n = e.bond;
    const int w = ad.wall[n];
    scene_.broken_adhesives.push_back({ad.gid[n],
                                       scene_.beads.gid[ad.bead[n]],
                                       -1 - w,
                                       ad.type[n],
                                       scene_.time,
                                       scene_.walls[w].point + ad.anchor[n],
                                       {1 - e.mode_mix, e.mode_mix, 0, 0}});
  }
  for (auto e = brk.rbegin(); e != brk.rend(); ++e) ad.remove(e->bond);
  brk.clear();
}

// Exact rotation by the angle θ = |ω| dt about ω (world frame): q ← (cos(θ/2), sin(θ/2) ω/|ω|) q.
// For θ/2 < 0.1 cos and sin(x)/x come from their Taylor series to x⁸, whose remainder (below
// x¹⁰/10! < 3e-17) is under half an ulp of 1: the same rotation to round-off, without a sincos.
// The product is renormalised to first order, q (3 − |q|²)/2, exact to O((|q|² − 1)²).
static inline void rotate(Quat& q, const Vec3& w, double dt) {
  const double h2 = 0.25 * dt * dt * w.squaredNorm();  // (θ/2)²
  if (h2 == 0) return;
  double c, sinc;  // cos(θ/2) and sin(θ/2) / (θ/2)
  if (h2 < 0.01) {
    c = 1 - h2 * 0.5 * (1 - h2 * (1.0 / 12) * (1 - h2 * (1.0 / 30) * (1 - h2 * (1.0 / 56))));
    sinc =
        1 - h2 * (1.0 / 6) * (1 - h2 * (1.0 / 20) * (1 - h2 * (1.0 / 42) * (1 - h2 * (1.0 / 72))));
  } else {
    const double h = std::sqrt(h2);
    c = std::cos(h);
    sinc = std::sin(h) / h;
  }
  const double s = 0.5 * dt * sinc, x = s * w.x(), y = s * w.y(), z = s * w.z();
  // (c, x, y, z) q, in scalars: one store of the result.
  const double qw = q.w(), qx = q.x(), qy = q.y(), qz = q.z();
  const double rw = c * qw - x * qx - y * qy - z * qz;
  const double rx = c * qx + x * qw + y * qz - z * qy;
  const double ry = c * qy - x * qz + y * qw + z * qx;
  const double rz = c * qz + x * qy - y * qx + z * qw;
  const double norm = 0.5 * (3 - (rw * rw + rx * rx + ry * ry + rz * rz));
  q = Quat(norm * rw, norm * rx, norm * ry, norm * rz);
}

// Kick by `kick` (dt, or dt/2 in velocity Verlet) with the forces f and torques t, then drift by
// dt; returns the largest squared displacement from x_ref. With `mean`, adds share × the new
// velocities to mean->first, mean->second (a step's mean velocity over its bond sub-steps).
static double kick_drift(Beads& b, const std::vector<Vec3>& f, const std::vector<Vec3>& t,
                         const std::vector<Vec3>& x_ref, double kick, double dt, int threads,
                         std::pair<std::vector<Vec3>*, std::vector<Vec3>*> mean = {},
                         double share = 0) {
  const bool rot = b.has_orientation();
  Vec3* mv = mean.first ? mean.first->data() : nullptr;
  Vec3* mw = mean.second ? mean.second->data() : nullptr;
  return parallel::max_over_chunks(b.size(), threads,
                                   [&](size_t begin, size_t end) FIBREDEM_LOOP_BODY {
    const double k = kick, d = dt, c = share;  // locals: a store to b.v cannot change them
    double drift = 0;
    for (size_t i = begin; i < end; ++i) {
      b.v[i] += k * b.inv_mass[i] * f[i];
      b.x[i] += d * b.v[i];
      b.w[i] += k * b.inv_inertia[i] * t[i];
      if (rot) rotate(b.q[i], b.w[i], d);
      if (mv) {
        mv[i] += c * b.v[i];
        mw[i] += c * b.w[i];
      }
      drift = std::max(drift, (b.x[i] - x_ref[i]).squaredNorm());
    }
    return drift;
  });
}

// Kicks by `kick` with the scene's forces and torques (velocity Verlet's second half, the outer
// kick of the impulse method), and adds `extra` to them after.
static void kick(Beads& b, double kick, int threads, const std::vector<Vec3>* extra_f = nullptr,
                 const std::vector<Vec3>* extra_t = nullptr) {
  parallel::for_chunks(b.size(), threads, [&](int, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
    const double k = kick;  // a local: a store to b.v cannot change it
    for (size_t i = begin; i < end; ++i) {
      b.v[i] += k * b.inv_mass[i] * b.f[i];
      b.w[i] += k * b.inv_inertia[i] * b.t[i];
      if (extra_f) {
        b.f[i] += (*extra_f)[i];
        b.t[i] += (*extra_t)[i];
      }
    }
  });
}

void System::kick_and_drift(double kick, double dt) {
  Beads& b = scene_.beads;
  scene_.book.max_drift2 =
      std::max(scene_.book.max_drift2,
               kick_drift(b, b.f, b.t, neighbors_.x_ref, kick, dt, kernels_->threads));
}

void System::integrate_first_half() {
  // Velocity Verlet: half kick, then drift.
  kick_and_drift(0.5 * integration_.dt, integration_.dt);
}

void System::integrate_second_half() {
  kick(scene_.beads, 0.5 * integration_.dt, kernels_->threads);
}

void System::maybe_rebuild(bool allow_sort) {
  const double half = 0.5 * neighbors_.skin;
  if (scene_.book.max_drift2 > half * half) rebuild_neighbors(allow_sort);
}

void System::advance_beads(double dt) {
  if (!kernels_) throw Error("System::set_up() must be called before relaxing");
  kick_and_drift(dt, dt);
  maybe_rebuild(false);
}

void System::move_walls() {
  for (PlaneWall& w : scene_.walls) w.point += integration_.dt * w.velocity;
  for (MeshWall& m : scene_.meshes) m.move(integration_.dt);
}

void System::step_bonds_substepped() {
  // The impulse method (r-RESPA: Tuckerman, Berne & Martyna, J. Chem. Phys. 97 (1992) 1990) in
  // the kick–drift form of symplectic Euler: the bond forces kick and drift n times by h = dt/n,
  // then the other forces at x_{n+1} kick once by dt. Those forces read the step's mean velocity
  // (x_{n+1} − x_n)/dt, not the velocity of its last sub-step: the outer step cannot sample the
  // bond vibrations, and a contact dashpot, a tangential spring (advanced by v_t dt) or a drag law
  // fed with them would alias them (the velocity analogue of the mollified impulse method of
  // Izaguirre, Reich & Skeel, J. Chem. Phys. 110 (1999) 9853). Contacts, walls, hooks and the
  // neighbour list see the outer step only; beads.f, beads.t end as the other forces at x_{n+1}
  // plus the bond forces of the last sub-step.
  const int n = integration_.bond_substeps;
  begin_substeps();
  for (int k = 0; k < n; ++k) {
    compute_bond_forces();
    bond_substep_drift();
  }
  move_walls();
  scene_.time += integration_.dt;
  ++scene_.step;
  maybe_rebuild(true);
  swap_mean_velocities();
  compute_other_forces();
  swap_mean_velocities();
  end_substeps();
}

void System::compute_other_forces() {
  compute_forces({scene_.beads.f, scene_.beads.t, neighbors_.shear, scene_.walls, scene_.meshes,
                  scene_.adhesives.opening},
                 false);
}

void System::begin_substeps() {
  mean_v_.assign(scene_.beads.size(), Vec3::Zero());
  mean_w_.assign(scene_.beads.size(), Vec3::Zero());
}

void System::bond_substep_drift() {
  const int n = integration_.bond_substeps;
  const double h = integration_.dt / n;
  scene_.book.max_drift2 =
      std::max(scene_.book.max_drift2,
               kick_drift(scene_.beads, bond_f_, bond_t_, neighbors_.x_ref, h, h, kernels_->threads,
                          {&mean_v_, &mean_w_}, 1.0 / n));
}

void System::swap_mean_velocities() {
  scene_.beads.v.swap(mean_v_);
  scene_.beads.w.swap(mean_w_);
}

void System::end_substeps() {
  kick(scene_.beads, integration_.dt, kernels_->threads, &bond_f_, &bond_t_);
}

void System::step_once() {
  if (!kernels_) throw Error("System::set_up() must be called before stepping");
  if (comm_.distributed()) return DistributedRun(*this).run(1);
  const double dt = integration_.dt;
  if (integration_.bond_substeps > 1) {
    step_bonds_substepped();
  } else if (integration_.scheme == Scheme::SymplecticEuler) {
    // ESyS-Particle: forces at x_n, v_{n+1} = v_n + dt a_n, x_{n+1} = x_n + dt v_{n+1}.
    compute_forces();
    kick_and_drift(dt, dt);
    move_walls();
    scene_.time += dt;
    ++scene_.step;
    maybe_rebuild(true);
  } else {
    integrate_first_half();
    move_walls();
    scene_.time += dt;
    ++scene_.step;
    maybe_rebuild(true);
    compute_forces();
    integrate_second_half();
  }
  if (integration_.check_every > 0 && scene_.step % integration_.check_every == 0)
    check_stability();
}

void System::run(int64_t steps) {
  if (!kernels_) throw Error("System::set_up() must be called before stepping");
  if (comm_.distributed()) return DistributedRun(*this).run(steps);
  for (int64_t n = 0; n < steps; ++n) step_once();
}

Energies System::energies() const {
  if (!kernels_) throw Error("System::set_up() must be called before evaluating energies");
  Energies E;
  // The loops with energy tallies, on scratch copies of what a force pass writes.
  std::vector<Vec3> f(scene_.beads.size(), Vec3::Zero()), t(scene_.beads.size(), Vec3::Zero());
  std::vector<Vec3> pair_shear = neighbors_.shear;
  std::vector<PlaneWall> walls = scene_.walls;
  std::vector<MeshWall> meshes = scene_.meshes;
  std::vector<double> opening = scene_.adhesives.opening;
  const ForceInput in{scene_, neighbors_, integration_.dt, scene_.beads.size() - ghost_beads_};
  const ForceOutput out{f, t, pair_shear, walls, meshes, opening};
  if (kernels_->bonds[1]) kernels_->bonds[1](in, out, *kernels_, &E);
  if (kernels_->contacts[1]) kernels_->contacts[1](in, out, *kernels_, &E);
  if (kernels_->walls[1]) kernels_->walls[1](in, out, *kernels_, &E);
  if (kernels_->meshes[1]) kernels_->meshes[1](in, out, *kernels_, &E);
  if (kernels_->adhesion[1]) kernels_->adhesion[1](in, out, *kernels_, &E);
  const Beads& b = scene_.beads;
  for (size_t i = 0; i < b.size(); ++i) {
    if (b.inv_mass[i] > 0) E.kinetic += 0.5 * b.mass[i] * b.v[i].squaredNorm();
    if (b.inv_inertia[i] > 0) E.rotational += 0.5 * b.inertia[i] * b.w[i].squaredNorm();
    E.potential -= b.mass[i] * scene_.gravity.dot(b.x[i]);
  }
  return E;
}

}  // namespace fibredem
