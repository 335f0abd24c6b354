#include "fibredem/system.hpp"
#include "fibredem/bead_spacing.hpp"
#include "../interactions/force_kernels.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

static std::pair<int64_t, int64_t> ordered_pair(int64_t a, int64_t b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

System::System() = default;
System::~System() = default;
System::System(System&&) noexcept = default;

// A copy is independent: the force kernels (function pointers and tables) are cloned.
System::System(const System& o)
    : domain(o.domain), beads(o.beads), bonds(o.bonds), bond_types(o.bond_types),
      materials(o.materials), walls(o.walls), contact(o.contact), integration(o.integration),
      gravity(o.gravity), neighbors(o.neighbors), broken_bonds(o.broken_bonds), time(o.time),
      step(o.step), book(o.book), force_hooks(o.force_hooks),
      kernels_(o.kernels_ ? std::make_unique<ForceKernels>(*o.kernels_) : nullptr) {}

System& System::operator=(const System& o) {
  if (this != &o) *this = System(o);
  return *this;
}
System& System::operator=(System&&) noexcept = default;

int System::add_material(const Material& m) {
  materials.push_back(m);
  return static_cast<int>(materials.size()) - 1;
}

int System::add_bond_type(const BondType& t) {
  bond_types.push_back(t);
  return static_cast<int>(bond_types.size()) - 1;
}

int System::add_fibre(const std::vector<Vec3>& centres, double radius, int material,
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
      throw Error(fmt::format("bead spacing {:.4g} m between beads {} and {} of a fibre must be in "
                              "(0, 2a = {:.4g} m]", seg[k], k, k + 1, 2 * radius));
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
          std::fabs(bt.kb - m.youngs_modulus * kPi * std::pow(radius, 4) / 4 / mean) <= 1e-9 * bt.kb)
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
    for (size_t k = 0; k + 1 < n; ++k) add_bond(first + static_cast<int>(k), first + static_cast<int>(k) + 1, type);
  }
  kernels_.reset();
  return fibre;
}

void System::add_bond(int i, int j, int type) {
  beads.enable_orientation();
  const Vec3 r0 = domain.minimum_image(beads.x[j] - beads.x[i]);
  bonds.add(i, j, book.next_bond_gid++, type, r0, beads.q[i], beads.q[j]);
  if (!bond_types[type].fibre_bond) {
    auto key = ordered_pair(beads.gid[i], beads.gid[j]);
    book.bonded_pairs.insert(std::lower_bound(book.bonded_pairs.begin(), book.bonded_pairs.end(), key), key);
  }
  kernels_.reset();
}

double System::set_bond_shapes() {
  const double released = energies().bond();
  for (size_t k = 0; k < bonds.size(); ++k) {
    const int i = bonds.i[k], j = bonds.j[k];
    bonds.set_reference(k, domain.minimum_image(beads.x[j] - beads.x[i]), beads.q[i], beads.q[j]);
  }
  compute_forces();
  return released;
}

void System::scale_mass(double factor) {
  for (size_t i = 0; i < beads.size(); ++i) {
    beads.mass[i] *= factor;
    beads.inertia[i] *= factor;
    beads.inv_mass[i] /= factor;
    beads.inv_inertia[i] /= factor;
  }
}

double System::mass_total() const {
  double m = 0;
  for (double mi : beads.mass) m += mi;
  return m;
}

void System::set_up() {
  if (beads.size() == 0) throw Error("the scene has no beads");
  for (int k = 0; k < 3; ++k)
    if (!(domain.hi[k] > domain.lo[k]))
      throw Error(fmt::format("the domain is empty in direction {} (lo {:.4g} m ≥ hi {:.4g} m)",
                              "xyz"[k], domain.lo[k], domain.hi[k]));
  if (!walls.empty() && contact.normal == NormalLaw::None)
    throw Error("walls need a contact law: set contact.model to \"hertz\" or \"linear\"");
  for (PlaneWall& w : walls) {
    if (w.normal.norm() == 0) throw Error(fmt::format("wall '{}' has a zero normal", w.name));
    w.normal.normalize();
  }
  double amin = kInfinity, amax = 0;
  for (double a : beads.radius) {
    amin = std::min(amin, a);
    amax = std::max(amax, a);
  }
  if (contact.skin < 0) contact.skin = 0.3 * amin;
  neighbors.skin = contact.skin;
  if (contact.normal != NormalLaw::None)
    for (int k = 0; k < 3; ++k)
      if (domain.periodic[k] && domain.length()[k] < 2 * (2 * amax + contact.skin))
        throw Error(fmt::format("the periodic box is {:.4g} m long in {}, less than twice the "
                                "contact cut-off {:.4g} m", domain.length()[k], "xyz"[k],
                                2 * amax + contact.skin));
  kernels_ = ForceKernels::choose(*this);
  for (PlaneWall& w : walls)
    if (kernels_->friction) w.shear.resize(beads.size(), Vec3::Zero());

  const TimeStepEstimate est = estimate_time_step();
  if (integration.dt <= 0 || integration.auto_dt) {
    integration.dt = integration.safety * est.dt_critical;
    integration.auto_dt = true;
  } else if (integration.dt > est.dt_critical) {
    throw Error(fmt::format("time step {:.4g} s exceeds the critical step {:.4g} s set by {}; "
                            "use dt ≤ {:.4g} s or dt = \"auto\"", integration.dt, est.dt_critical,
                            est.limited_by, integration.safety * est.dt_critical));
  }
  if (!std::isfinite(integration.dt) || integration.dt <= 0)
    throw Error("no time step: the scene has no interaction and no dt was given");
  rebuild_neighbors(false);
  if (integration.scheme == Scheme::VelocityVerlet) {
    // The first half kick needs forces; evaluating them must not advance the contact history
    // (as LAMMPS/LIGGGHTS set-up, shearupdate = 0).
    const HistoryGuard keep(*this);
    compute_forces();
  }
}

void System::resume() {
  kernels_ = ForceKernels::choose(*this);
}

std::string System::kernel_description() const {
  return kernels_ ? kernels_->description : std::string("not set up");
}

void System::rebuild_neighbors(bool allow_sort) {
  for (Vec3& x : beads.x) domain.wrap(x);
  if (contact.normal == NormalLaw::None) {
    neighbors.x_ref = beads.x;
    book.max_drift2 = 0;
    return;
  }
  const ContactExclusion excluded{contact.exclusion_bonds, &book.bonded_pairs};
  const bool history = kernels_->friction;
  if (allow_sort && integration.sort_every > 0 && step - book.last_sort_step >= integration.sort_every) {
    std::vector<int> order;
    neighbors.build(beads, domain, excluded, history, &order, kernels_->threads);
    std::vector<int> new_of_old(order.size());
    for (size_t k = 0; k < order.size(); ++k) new_of_old[order[k]] = static_cast<int>(k);
    beads.permute(order);
    bonds.remap(new_of_old);
    // The list just built (and its history) still names beads by their old index.
    for (int32_t& a : neighbors.i) a = new_of_old[a];
    for (int32_t& a : neighbors.j) a = new_of_old[a];
    for (PlaneWall& w : walls)
      if (!w.shear.empty()) {
        std::vector<Vec3> s(w.shear.size());
        for (size_t k = 0; k < order.size(); ++k) s[k] = w.shear[order[k]];
        w.shear.swap(s);
      }
    book.last_sort_step = step;
  }
  neighbors.build(beads, domain, excluded, history, nullptr, kernels_->threads);
  book.max_drift2 = 0;
}

void System::compute_forces() {
  Beads& b = beads;
  parallel::for_chunks(b.size(), kernels_->threads, [&](int, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
    for (size_t i = begin; i < end; ++i) {
      b.f[i] = b.mass[i] * gravity;
      b.t[i].setZero();
    }
  });
  kernels_->breaking.clear();
  if (kernels_->bonds[0]) kernels_->bonds[0](*this, *kernels_, nullptr);
  if (kernels_->contacts[0]) kernels_->contacts[0](*this, *kernels_, nullptr);
  if (kernels_->walls[0]) kernels_->walls[0](*this, *kernels_, nullptr);
  for (auto& hook : force_hooks) hook(*this);
  apply_damping();
  if (!kernels_->breaking.empty()) break_bonds();
}

void System::apply_damping() {
  // Kinematic beads (prescribed motion) are not damped.
  Beads& b = beads;
  const double a = integration.global_damping, al = integration.local_damping;
  if (a <= 0 && al <= 0) return;
  parallel::for_chunks(b.size(), kernels_->threads, [&](int, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
    if (a > 0)
      for (size_t i = begin; i < end; ++i)
        if (b.inv_mass[i] > 0) {
          b.f[i] -= a * b.mass[i] * b.v[i];
          b.t[i] -= a * b.inertia[i] * b.w[i];
        }
    if (al > 0)
      for (size_t i = begin; i < end; ++i)
        if (b.inv_mass[i] > 0)
          for (int k = 0; k < 3; ++k) {
            b.f[i][k] -= al * std::fabs(b.f[i][k]) * (b.v[i][k] > 0 ? 1 : b.v[i][k] < 0 ? -1 : 0);
            b.t[i][k] -= al * std::fabs(b.t[i][k]) * (b.w[i][k] > 0 ? 1 : b.w[i][k] < 0 ? -1 : 0);
          }
  });
}

void System::remove_bond(size_t n) {
  const int i = bonds.i[n], j = bonds.j[n];
  const bool fibre_bond = bond_types[bonds.type[n]].fibre_bond;
  bonds.remove(n);
  if (fibre_bond) {
    // The fibre splits: the beads after the cut form a new chain, free to touch the others.
    const int chain = beads.chain[i], split = std::max(beads.position_in_fibre[i], beads.position_in_fibre[j]);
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

void System::break_bonds() {
  auto& brk = kernels_->breaking;
  std::sort(brk.begin(), brk.end(), [](auto& p, auto& q) { return p.bond > q.bond; });
  for (const auto& e : brk) {
    const size_t n = e.bond;
    const int i = bonds.i[n], j = bonds.j[n];
    BrokenBond log{bonds.gid[n], beads.gid[i], beads.gid[j], bonds.type[n], time,
                   beads.x[i] + 0.5 * domain.minimum_image(beads.x[j] - beads.x[i]),
                   {e.ratio[0], e.ratio[1], e.ratio[2], e.ratio[3]}};
    broken_bonds.push_back(log);
    remove_bond(n);
  }
  brk.clear();
  rebuild_neighbors(false);  // the freed pairs may touch from now on
}

System::HistoryGuard::HistoryGuard(System& s) : s_(s), shear_(s.neighbors.shear) {
  for (const PlaneWall& w : s.walls) {
    wall_shear_.push_back(w.shear);
    wall_force_.push_back(w.force);
  }
}

System::HistoryGuard::~HistoryGuard() {
  s_.neighbors.shear = std::move(shear_);
  for (size_t k = 0; k < s_.walls.size(); ++k) {
    s_.walls[k].shear = std::move(wall_shear_[k]);
    s_.walls[k].force = wall_force_[k];
  }
}

static inline void rotate(Quat& q, const Vec3& w, double dt) {
  // Exact rotation by the angle |ω| dt about ω (world frame).
  const double angle = w.norm() * dt;
  if (angle > 0) {
    q = Quat(Eigen::AngleAxisd(angle, w / w.norm())) * q;
    q.normalize();
  }
}

// Kick by `kick` (dt, or dt/2 in velocity Verlet), then drift by dt; returns the largest squared
// displacement from x_ref.
static double kick_drift(Beads& b, const std::vector<Vec3>& x_ref, double kick, double dt,
                         int threads) {
  const bool rot = b.has_orientation();
  return parallel::max_over_chunks(b.size(), threads, [&](size_t begin, size_t end) FIBREDEM_LOOP_BODY {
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
  const double dt = integration.dt;
  book.max_drift2 = std::max(book.max_drift2,
                             kick_drift(beads, neighbors.x_ref, 0.5 * dt, dt, kernels_->threads));
}

void System::integrate_second_half() {
  Beads& b = beads;
  const double h = 0.5 * integration.dt;
  parallel::for_chunks(b.size(), kernels_->threads, [&](int, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
    const double hk = h;  // a local: a store to b.v cannot change it
    for (size_t i = begin; i < end; ++i) {
      b.v[i] += hk * b.inv_mass[i] * b.f[i];
      b.w[i] += hk * b.inv_inertia[i] * b.t[i];
    }
  });
}

void System::maybe_rebuild(bool allow_sort) {
  const double half = 0.5 * neighbors.skin;
  if (book.max_drift2 > half * half) rebuild_neighbors(allow_sort);
}

void System::advance_beads(double dt) {
  if (!kernels_) throw Error("System::set_up() must be called before relaxing");
  book.max_drift2 = std::max(book.max_drift2,
                             kick_drift(beads, neighbors.x_ref, dt, dt, kernels_->threads));
  maybe_rebuild(false);
}

void System::move_walls() {
  for (PlaneWall& w : walls) w.point += integration.dt * w.velocity;
}

void System::step_once() {
  if (!kernels_) throw Error("System::set_up() must be called before stepping");
  const double dt = integration.dt;
  if (integration.scheme == Scheme::SymplecticEuler) {
    // ESyS-Particle: forces at x_n, v_{n+1} = v_n + dt a_n, x_{n+1} = x_n + dt v_{n+1}.
    compute_forces();
    book.max_drift2 = std::max(book.max_drift2,
                               kick_drift(beads, neighbors.x_ref, dt, dt, kernels_->threads));
    move_walls();
    time += dt;
    ++step;
    maybe_rebuild(true);
  } else {
    integrate_first_half();
    move_walls();
    time += dt;
    ++step;
    maybe_rebuild(true);
    compute_forces();
    integrate_second_half();
  }
  if (integration.check_every > 0 && step % integration.check_every == 0) check_stability();
}

void System::run(int64_t steps) {
  for (int64_t n = 0; n < steps; ++n) step_once();
}

Energies System::energies() {
  if (!kernels_) set_up();
  Energies E;
  {
    // Evaluate on copies of the state a force pass changes (history, forces).
    const HistoryGuard keep(*this);
    const std::vector<Vec3> f = beads.f, t = beads.t;
    if (kernels_->bonds[1]) kernels_->bonds[1](*this, *kernels_, &E);
    if (kernels_->contacts[1]) kernels_->contacts[1](*this, *kernels_, &E);
    if (kernels_->walls[1]) kernels_->walls[1](*this, *kernels_, &E);
    beads.f = f;
    beads.t = t;
  }
  for (size_t i = 0; i < beads.size(); ++i) {
    if (beads.inv_mass[i] > 0) E.kinetic += 0.5 * beads.mass[i] * beads.v[i].squaredNorm();
    if (beads.inv_inertia[i] > 0) E.rotational += 0.5 * beads.inertia[i] * beads.w[i].squaredNorm();
    E.potential -= beads.mass[i] * gravity.dot(beads.x[i]);
  }
  return E;
}

}  // namespace fibredem
