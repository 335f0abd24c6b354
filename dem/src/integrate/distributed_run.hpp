// Steps a System on the ranks of its communicator by spatial decomposition (docs/parallel.md):
// each rank owns the beads whose centres lie in its brick (parallel/brick_grid.hpp) and holds
// copies (ghosts) of the other ranks' beads within the ghost cut-off of its brick. A pair or bond
// with beads on two ranks is computed on both, each keeping the force on its own bead (LAMMPS'
// newton off), with the pair's history advanced identically on both; ghosts get their owners'
// positions, velocities and orientations every step.
//
// At a list build the ranks alone migrate the beads that left their brick (with their bonds,
// pair, wall and mesh histories and adhesive bonds), exchange ghosts and build their lists. A bond
// failure is told to every rank, which applies all of a step's failures in one order (bonds,
// chains, bonded pairs) and builds its list again, as one process does. The whole scene is cut
// into parts at the start of a run and gathered on every rank at its end.
#pragma once
#include "fibredem/integrate/system.hpp"
#include "fibredem/parallel/communicator.hpp"
#include "parallel/regions.hpp"
#include <time.h>

namespace fibredem {

class DistributedRun {
 public:
  explicit DistributedRun(System& global);
  void run(int64_t steps);

 private:
  // This rank's part of the global scene and list, ghosts the beads its bonds and pairs reach.
  void start();
  // Migration, ghosts and a new list, each rank with its neighbours only.
  void rebuild();
  // Ghosts within `cutoff` of this rank's brick from the other ranks' owned beads.
  void exchange_ghosts(double cutoff);
  void forward();  // the ghosts' positions, velocities and orientations from their owners
  void gather();   // the owned state of every rank into the global scene
  // The global scene with every bead's position now (a force hook's HookStep::whole); its other
  // fields stay as the run started (bonds failed since are still listed).
  const Scene& whole_scene();
  double owned_drift2() const;
  void step();
  void step_substepped();  // integration.bond_substeps > 1
  // The per-bead values that migrate with a bead besides its own fields: its plane-wall
  // histories, and with bond sub-steps the step's bond forces and mean velocities.
  std::vector<std::vector<Vec3>*> travelling();
  // The checks every rank makes together after a drift (a list build due) and after the forces
  // (bonds failed: applied on every rank), each ending the run if a rank failed.
  void after_drift();
  void after_forces();
  // Ends every rank with the first rank's error, if any rank has one.
  void raise_if_failed(double failed);
  // Runs `what`, this rank's own work, keeping its Error for the next check every rank makes
  // together; with time weights its CPU time is counted (System::RcbState::busy).
  template <class F>
  void attempt(F&& what) {
    const double start = timed_ ? cpu_seconds() : 0;
    try {
      what();
    } catch (const Error& e) {
      error_ = e.what();
    }
    if (timed_) global_.rcb_.busy += cpu_seconds() - start;
  }
  // The CPU time of this thread [s] (not of MPI's helper threads, which a process clock counts).
  static double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }

  void choose_kernels();
  void record_load();  // into the global system's rank_load()

  System& global_;
  parallel::Communicator comm_;
  parallel::Regions regions_;
  int rebalances_ = 0;
  // Time weights (System::RcbState): each of this rank's beads weighs the CPU time of its own
  // work since the last cut over its beads; fewer steps than kTimedSteps tell too little.
  bool timed_ = false;
  static constexpr int64_t kTimedSteps = 20;
  // Of the whole scene (a part may hold no bead, pair or wall contact): orientations, and the
  // tangential history of pairs and plane walls.
  bool rot_ = false, friction_ = false;
  std::vector<int> global_of_gid_;  // bead gid → index in the global scene
  std::vector<int> local_of_gid_;   // bead gid → index in the part (−1: not there)
  std::vector<int64_t> mapped_;     // the gids local_of_gid_ holds
  System part_;
  size_t owned_ = 0;  // the part's owned beads come first, then the ghosts
  std::vector<int> send_to_, recv_from_;
  std::vector<std::vector<int>> send_beads_;  // owned local indices, per rank sent to
  std::vector<size_t> recv_first_;            // first ghost of each rank received from
  std::vector<std::vector<double>> send_buf_, recv_buf_;
  std::string error_;  // this rank's error in the current step
};

}  // namespace fibredem
