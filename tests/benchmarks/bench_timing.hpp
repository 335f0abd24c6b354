// What the benchmark programs share (docs/benchmarks.md): CPU time, memory per bead, and a timed
// run that also estimates the split of its time between neighbour search, bonds, contacts,
// walls, force hooks (drag) and integration. The split is sampled on copies of the scene, so the
// timed run itself is not disturbed.
#pragma once
#include "fibredem/integrate/system.hpp"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <time.h>

namespace bench {

using fibredem::System;
using Clock = std::chrono::steady_clock;

inline double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// CPU time of this process [s], all its threads: on a shared machine it is far less disturbed by
// other work than the wall clock.
inline double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

template <class T>
size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

// Bytes held per bead by the state a run uses: the bead arrays, the bonds, the neighbour list
// (pairs, their history, the reference positions) and the walls' per-bead history.
inline double memory_per_bead(const System& s) {
  const fibredem::Beads& b = s.scene().beads;
  size_t n = bytes(b.x) + bytes(b.v) + bytes(b.f) + bytes(b.w) + bytes(b.t) + bytes(b.q) +
             bytes(b.radius) + bytes(b.mass) + bytes(b.inertia) + bytes(b.inv_mass) +
             bytes(b.inv_inertia) + bytes(b.gid) + bytes(b.fibre) + bytes(b.position_in_fibre) +
             bytes(b.chain) + bytes(b.material);
  const fibredem::Bonds& bd = s.scene().bonds;
  n += bytes(bd.i) + bytes(bd.j) + bytes(bd.gid) + bytes(bd.type) + bytes(bd.length0) +
       bytes(bd.d_i) + bytes(bd.q0);
  const fibredem::NeighborList& nl = s.neighbors();
  n += bytes(nl.i) + bytes(nl.j) + bytes(nl.shear) + bytes(nl.x_ref);
  for (const fibredem::PlaneWall& w : s.scene().walls) n += bytes(w.shear);
  return static_cast<double>(n) / static_cast<double>(b.size());
}

// Seconds per call (neighbour) or per step (the others), CPU time.
struct Split {
  double neighbour = 0, bonds = 0, contacts = 0, walls = 0, hooks = 0;
};

// Times the phases on a copy of the scene: one neighbour-list build; each force loop as the
// force evaluation less the same with that interaction removed (hooks, then walls, contacts and
// bonds in turn, the copy set up again after each; what remains is the force reset and
// damping). Absent ones cost 0. The bond loop runs bond_substeps times a step.
inline Split time_phases(const System& s, int threads) {
  System c = s;
  const int reps = 5;
  auto per_call = [&](auto&& f) {
    f();  // warm the caches
    const double t0 = cpu_seconds();
    for (int r = 0; r < reps; ++r) f();
    return (cpu_seconds() - t0) / reps;
  };
  Split out;
  if (c.contact().normal != fibredem::NormalLaw::None) {
    const fibredem::ContactExclusion exclusion{c.contact().exclusion_bonds,
                                               &c.scene().book.bonded_pairs};
    fibredem::NeighborList list = c.neighbors();
    out.neighbour = per_call([&] {
      list.build(c.scene().beads, c.scene().domain, exclusion, c.contact().friction, nullptr,
                 threads);
    });
  }
  // Removing physics must not leave the copy without a time step.
  c.edit_integration().auto_dt = false;
  c.set_up();
  // The cost of what `clear` removes from the scene (0 when it is not there).
  double cost = per_call([&] { c.compute_forces(); });
  auto removed = [&](bool present, auto&& clear) {
    if (!present) return 0.0;
    clear();
    if (!c.set_up_done()) c.set_up();
    const double less = per_call([&] { c.compute_forces(); });
    const double d = std::max(0.0, cost - less);
    cost = less;
    return d;
  };
  out.hooks = removed(c.force_hook_count() > 0, [&] {
    while (c.force_hook_count() > 0) c.pop_force_hook();
  });
  // Walls: plane and mesh walls and the adhesive bonds to them.
  out.walls = removed(!c.scene().walls.empty() || !c.scene().meshes.empty(),
                      [&] { c.edit().remove_walls(); });
  out.contacts = removed(c.contact().normal != fibredem::NormalLaw::None,
                         [&] { c.edit_contact().normal = fibredem::NormalLaw::None; });
  out.bonds = s.integration().bond_substeps *
              removed(c.scene().bonds.size() > 0, [&] { c.edit().bonds = fibredem::Bonds{}; });
  return out;
}

// Runs a scene in calls of any length (a stage advancing in chunks), timing System::run by the
// wall clock and CPU time. The phases are sampled before the first call and whenever
// `sample_every` steps or `sample_cpu` seconds of CPU time have run since the last; the steps
// (and list builds) in between are charged the mean of the two samples around them (the cost
// of a step changes as a bed forms). finish() takes the last sample.
class TimedRun {
 public:
  TimedRun(int threads, int64_t sample_every, double sample_cpu = 1e300)
      : threads_(threads), every_(std::max<int64_t>(1, sample_every)), every_cpu_(sample_cpu) {}

  void run(System& s, int64_t steps) {
    if (!sampled_) {
      last_ = time_phases(s, threads_);
      sampled_ = true;
    }
    const int64_t builds0 = s.neighbors().builds;
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    s.run(steps);
    const double cpu = cpu_seconds() - c0;
    cpu_ += cpu;
    pending_cpu_ += cpu;
    wall_ += seconds(t0, Clock::now());
    steps_ += steps;
    bead_steps_ += static_cast<double>(s.scene().beads.size()) * static_cast<double>(steps);
    pending_steps_ += steps;
    pending_builds_ += s.neighbors().builds - builds0;
    if (pending_steps_ >= every_ || pending_cpu_ >= every_cpu_) finish(s);
  }

  void finish(const System& s) {
    if (pending_steps_ == 0) return;
    const Split now = time_phases(s, threads_);
    const double n = static_cast<double>(pending_steps_), b = static_cast<double>(pending_builds_);
    split_.neighbour += 0.5 * (last_.neighbour + now.neighbour) * b;
    split_.bonds += 0.5 * (last_.bonds + now.bonds) * n;
    split_.contacts += 0.5 * (last_.contacts + now.contacts) * n;
    split_.walls += 0.5 * (last_.walls + now.walls) * n;
    split_.hooks += 0.5 * (last_.hooks + now.hooks) * n;
    builds_ += pending_builds_;
    last_ = now;
    pending_steps_ = pending_builds_ = 0;
    pending_cpu_ = 0;
  }

  double wall() const { return wall_; }
  double cpu() const { return cpu_; }
  int64_t steps() const { return steps_; }
  int64_t builds() const { return builds_ + pending_builds_; }
  double bead_steps() const { return bead_steps_; }

  // "bead-steps per second: W (wall clock), C (CPU time)" and the split, as b1_settling prints.
  void print(std::FILE* f) const {
    print_rates(f);
    print_split(f);
  }
  void print_rates(std::FILE* f) const {
    std::fprintf(f, "bead-steps per second: %.4e (wall clock), %.4e (CPU time)\n",
                 bead_steps_ / wall_, bead_steps_ / cpu_);
  }
  void print_split(std::FILE* f) const {
    const Split& p = split_;
    const double rest = cpu_ - p.neighbour - p.bonds - p.contacts - p.walls - p.hooks;
    std::fprintf(f,
                 "time split (estimated, CPU time): neighbour search %.1f %%, bonds %.1f %%, "
                 "contacts %.1f %%, walls %.1f %%, drag and other force hooks %.1f %%, "
                 "integration and the rest %.1f %%\n",
                 100 * p.neighbour / cpu_, 100 * p.bonds / cpu_, 100 * p.contacts / cpu_,
                 100 * p.walls / cpu_, 100 * p.hooks / cpu_, 100 * rest / cpu_);
  }

 private:
  int threads_;
  int64_t every_;
  double every_cpu_, pending_cpu_ = 0;
  bool sampled_ = false;
  Split last_, split_;
  double wall_ = 0, cpu_ = 0, bead_steps_ = 0;
  int64_t steps_ = 0, builds_ = 0, pending_steps_ = 0, pending_builds_ = 0;
};

// Each rank's part at the last list build of a run on MPI ranks (docs/parallel.md, "Model"),
// printed by rank 0; nothing on one process.
inline void print_rank_loads(const fibredem::parallel::Communicator& world, const System& s) {
  if (!world.distributed()) return;
  const System::RankLoad& load = s.rank_load();
  std::vector<char> mine;
  for (int64_t v :
       {load.owned, load.ghosts, load.pairs, load.bonds, load.neighbours, load.doubles_sent})
    fibredem::parallel::pack(mine, v);
  const std::vector<char> all = world.all_gather(mine);
  const char* at = all.data();
  for (int r = 0; r < world.size(); ++r) {
    long long v[6];
    for (long long& x : v) x = fibredem::parallel::unpack<int64_t>(at);
    std::printf(
        "rank %d of %d: %lld owned, %lld ghosts, %lld pairs, %lld bonds, %lld neighbours, %lld "
        "doubles sent a step\n",
        r, world.size(), v[0], v[1], v[2], v[3], v[4], v[5]);
  }
}

}  // namespace bench
