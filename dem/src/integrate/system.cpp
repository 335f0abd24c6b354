#include "fibredem/integrate/system.hpp"
#include "../interactions/force_kernels.hpp"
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
      kernels_(o.kernels_ ? std::make_unique<ForceKernels>(*o.kernels_) : nullptr) {}

System& System::operator=(const System& o) {
  if (this != &o) *this = System(o);
  return *this;
}
System& System::operator=(System&&) noexcept = default;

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
  if (!scene_.walls.empty() && contact_.normal == NormalLaw::None)
    throw Error("walls need a contact law: set contact.model to \"hertz\" or \"linear\"");
  for (PlaneWall& w : scene_.walls) {
    if (w.normal.norm() == 0) throw Error(fmt::format("wall '{}' has a zero normal", w.name));
    w.normal.normalize();
  }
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

  const TimeStepEstimate est = estimate_time_step();
  if (integration_.dt <= 0 || integration_.auto_dt) {
    integration_.dt = integration_.safety * est.dt_critical;
    integration_.auto_dt = true;
  } else if (integration_.dt > est.dt_critical) {
    throw Error(
        fmt::format("time step {:.4g} s exceeds the critical step {:.4g} s set by {}; "
                    "use dt ≤ {:.4g} s or dt = \"auto\"",
                    integration_.dt, est.dt_critical, est.limited_by,
                    integration_.safety * est.dt_critical));
  }
  if (!std::isfinite(integration_.dt) || integration_.dt <= 0)
    throw Error("no time step: the scene has no interaction and no dt was given");
  rebuild_neighbors(false);
  if (integration_.scheme == Scheme::VelocityVerlet) {
    // The first half kick needs forces; evaluating them must not advance the contact history
    // or the wall forces (as LAMMPS/LIGGGHTS set-up, shearupdate = 0).
    std::vector<Vec3> pair_shear = neighbors_.shear;
    std::vector<PlaneWall> walls = scene_.walls;
    compute_forces({scene_.beads.f, scene_.beads.t, pair_shear, walls});
  }
}

void System::resume(NeighborList saved) {
  neighbors_ = std::move(saved);
  kernels_ = ForceKernels::choose(scene_, contact_, integration_.threads);
}

std::string System::kernel_description() const {
  return kernels_ ? kernels_->description : std::string("not set up");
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
    scene_.bonds.remap(new_of_old);
    // The list just built (and its history) still names beads by their old index.
    for (int32_t& a : neighbors_.i) a = new_of_old[a];
    for (int32_t& a : neighbors_.j) a = new_of_old[a];
    for (PlaneWall& w : scene_.walls)
      if (!w.shear.empty()) {
        std::vector<Vec3> s(w.shear.size());
        for (size_t k = 0; k < order.size(); ++k) s[k] = w.shear[order[k]];
        w.shear.swap(s);
      }
    scene_.book.last_sort_step = scene_.step;
  }
  neighbors_.build(scene_.beads, scene_.domain, excluded, history, nullptr, kernels_->threads);
  scene_.book.max_drift2 = 0;
}

void System::compute_forces() {
  if (!kernels_) throw Error("System::set_up() must be called before computing forces");
  compute_forces({scene_.beads.f, scene_.beads.t, neighbors_.shear, scene_.walls});
}

void System::compute_forces(const ForceOutput& out) {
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
  const ForceInput in{scene_, neighbors_, integration_.dt};
  if (kernels_->bonds[0]) kernels_->bonds[0](in, out, *kernels_, nullptr);
  if (kernels_->contacts[0]) kernels_->contacts[0](in, out, *kernels_, nullptr);
  if (kernels_->walls[0]) kernels_->walls[0](in, out, *kernels_, nullptr);
  for (auto& hook : force_hooks_) hook(scene_, integration_.dt);
  apply_local_damping();
  if (!kernels_->breaking.empty()) break_bonds();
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

// Kick by `kick` (dt, or dt/2 in velocity Verlet), then drift by dt; returns the largest squared
// displacement from x_ref.
static double kick_drift(Beads& b, const std::vector<Vec3>& x_ref, double kick, double dt,
                         int threads) {
  const bool rot = b.has_orientation();
  return parallel::max_over_chunks(b.size(), threads,
                                   [&](size_t begin, size_t end) FIBREDEM_LOOP_BODY {
    const double k = kick, d = dt;  // locals: a store to b.v cannot change them
    double drift = 0;
    for (size_t i = begin; i < end; ++i) {
      b.v[i] += k * b.inv_mass[i] * b.f[i];
      b.x[i] += d * b.v[i];
      b.w[i] += k * b.inv_inertia[i] * b.t[i];
      if (rot) rotate(b.q[i], b.w[i], d);
      drift = std::max(drift, (b.x[i] - x_ref[i]).squaredNorm());
    }
    return drift;
  });
}

void System::integrate_first_half() {
  // Velocity Verlet: half kick, then drift.
  const double dt = integration_.dt;
  scene_.book.max_drift2 =
      std::max(scene_.book.max_drift2,
               kick_drift(scene_.beads, neighbors_.x_ref, 0.5 * dt, dt, kernels_->threads));
}

void System::integrate_second_half() {
  Beads& b = scene_.beads;
  const double h = 0.5 * integration_.dt;
  parallel::for_chunks(b.size(), kernels_->threads,
                       [&](int, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
    const double hk = h;  // a local: a store to b.v cannot change it
    for (size_t i = begin; i < end; ++i) {
      b.v[i] += hk * b.inv_mass[i] * b.f[i];
      b.w[i] += hk * b.inv_inertia[i] * b.t[i];
    }
  });
}

void System::maybe_rebuild(bool allow_sort) {
  const double half = 0.5 * neighbors_.skin;
  if (scene_.book.max_drift2 > half * half) rebuild_neighbors(allow_sort);
}

void System::advance_beads(double dt) {
  if (!kernels_) throw Error("System::set_up() must be called before relaxing");
  scene_.book.max_drift2 =
      std::max(scene_.book.max_drift2,
               kick_drift(scene_.beads, neighbors_.x_ref, dt, dt, kernels_->threads));
  maybe_rebuild(false);
}

void System::move_walls() {
  for (PlaneWall& w : scene_.walls) w.point += integration_.dt * w.velocity;
}

void System::step_once() {
  if (!kernels_) throw Error("System::set_up() must be called before stepping");
  const double dt = integration_.dt;
  if (integration_.scheme == Scheme::SymplecticEuler) {
    // ESyS-Particle: forces at x_n, v_{n+1} = v_n + dt a_n, x_{n+1} = x_n + dt v_{n+1}.
    compute_forces();
    scene_.book.max_drift2 =
        std::max(scene_.book.max_drift2,
                 kick_drift(scene_.beads, neighbors_.x_ref, dt, dt, kernels_->threads));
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
  for (int64_t n = 0; n < steps; ++n) step_once();
}

Energies System::energies() const {
  if (!kernels_) throw Error("System::set_up() must be called before evaluating energies");
  Energies E;
  // The loops with energy tallies, on scratch copies of what a force pass writes.
  std::vector<Vec3> f(scene_.beads.size(), Vec3::Zero()), t(scene_.beads.size(), Vec3::Zero());
  std::vector<Vec3> pair_shear = neighbors_.shear;
  std::vector<PlaneWall> walls = scene_.walls;
  const ForceInput in{scene_, neighbors_, integration_.dt};
  const ForceOutput out{f, t, pair_shear, walls};
  if (kernels_->bonds[1]) kernels_->bonds[1](in, out, *kernels_, &E);
  if (kernels_->contacts[1]) kernels_->contacts[1](in, out, *kernels_, &E);
  if (kernels_->walls[1]) kernels_->walls[1](in, out, *kernels_, &E);
  const Beads& b = scene_.beads;
  for (size_t i = 0; i < b.size(); ++i) {
    if (b.inv_mass[i] > 0) E.kinetic += 0.5 * b.mass[i] * b.v[i].squaredNorm();
    if (b.inv_inertia[i] > 0) E.rotational += 0.5 * b.inertia[i] * b.w[i].squaredNorm();
    E.potential -= b.mass[i] * scene_.gravity.dot(b.x[i]);
  }
  return E;
}

}  // namespace fibredem
