// The engine that advances a Scene: contact and integration settings, the neighbour list (which
// carries the pair contact history), the force kernels and the time loop. set_up() chooses the
// kernels for the physics present (a scene never pays for physics it does not use), checks the
// time step and builds the neighbour list.
//
// The scene is read through scene() and changed through two explicit calls: edit() for changes of
// structure (beads, bonds, materials, walls, domain, masses: set_up() again before the next step)
// and drive() for prescribed motion and loads during a run (wall and kinematic-bead velocities,
// forces in a hook), which keep the engine as it is. Queries (energies, estimates, checks) are
// const and change nothing.
#pragma once
#include "fibredem/interactions/contact.hpp"
#include "fibredem/interactions/energies.hpp"
#include "fibredem/interactions/force_hook.hpp"
#include "fibredem/integrate/integration.hpp"
#include "fibredem/neighbor/neighbor_list.hpp"
#include "fibredem/parallel/communicator.hpp"
#include "fibredem/parallel/decomposition.hpp"
#include "fibredem/state/scene.hpp"
#include <array>
#include <functional>
#include <memory>

namespace fibredem {

class ForceKernels;
struct ForceOutput;
class DistributedRun;

class System {
 public:
  System();
  ~System();
  System(const System&);
  System& operator=(const System&);
  System(System&&) noexcept;
  System& operator=(System&&) noexcept;

  const Scene& scene() const { return scene_; }
  // The scene for a change of structure; the engine must be set up again before the next step.
  Scene& edit();
  // The scene for prescribed motion and loads during a run; the engine stays set up.
  Scene& drive() { return scene_; }

  const ContactSettings& contact() const { return contact_; }
  ContactSettings& edit_contact();
  const IntegrationSettings& integration() const { return integration_; }
  IntegrationSettings& edit_integration();
  const NeighborList& neighbors() const { return neighbors_; }

  // Called in order every step after the interaction forces: drag, test loads, servo controls
  // (force_hook.hpp).
  void push_force_hook(ForceHook hook) { force_hooks_.push_back(std::move(hook)); }
  void pop_force_hook() { force_hooks_.pop_back(); }
  size_t force_hook_count() const { return force_hooks_.size(); }

  // Plastic set: every bond's reference state becomes its present one, so the present shape of
  // the fibres is stress-free (a wet-pressed sheet dried in its pressed shape). Returns the bond
  // strain energy released [J].
  double set_bond_shapes();

  void set_up();  // must be called before stepping (and after changes)
  // After the scene and settings were restored from a checkpoint: chooses the kernels and takes
  // the saved neighbour list (with its history); the saved forces stay, so the run continues bit
  // for bit.
  void resume(NeighborList saved);
  void run(int64_t steps);  // advances; throws Error on instability
  void step_once();
  // The critical step of one explicit step for the given forces.
  TimeStepEstimate estimate_time_step(StepForces forces = StepForces::All) const;
  // The critical step of dt as the run steps it: with integration.bond_substeps > 1 the outer
  // step (the other forces' limit, or bond_substeps × the bonds'; and their resonance bound).
  TimeStepEstimate estimate_step() const;
  // Throws Error naming the bead, the stiffest interaction and a safe dt if the state is
  // non-finite, a bead moves too far in one step, or contacts overlap beyond their bound.
  void check_stability() const;
  // By mode, at the current state: the force loops evaluated with energy tallies (as LAMMPS'
  // eflag) on scratch copies of the forces and histories they update.
  Energies energies() const;
  void compute_forces();  // forces and torques of the current state
  // One pseudo-time step of an energy minimiser (relax(), relaxation.hpp): kicks every bead by
  // dt F/m and dt T/I with the current forces, drifts it by dt and rebuilds the neighbour list
  // when due (without sorting, so bead indices stay); walls, time and step do not advance.
  void advance_beads(double dt);

  double dt() const { return integration_.dt; }
  // Settings a run may change without a new set-up: the time step of the following steps (a
  // divisor of a fluid step, FIRE's pseudo-time step; the stability monitor still watches it) and
  // the damping.
  void set_dt(double dt);
  void set_damping(double global, double local);
  void set_check_every(int steps) { integration_.check_every = steps; }  // 0: no checks
  bool set_up_done() const { return kernels_ != nullptr; }
  // Steps run on the ranks of `comm`, each owning a subdomain of the box (docs/parallel.md); every
  // rank holds the whole scene between runs. All ranks call the same functions in the same order.
  // Throws Error when `d` cannot cut the communicator's ranks (Decomposition::conflict).
  void distribute(parallel::Communicator comm, Decomposition d = Decomposition());
  const parallel::Communicator& communicator() const { return comm_; }
  // This rank's part at the last list build of a run on ranks (the decomposition's load and
  // communication, docs/parallel.md "Model").
  struct RankLoad {
    int64_t owned = 0, ghosts = 0;  // beads
    int64_t pairs = 0, bonds = 0;   // listed pairs and bonds with an owned bead
    int64_t neighbours = 0;         // ranks it sends ghosts to
    int64_t doubles_sent = 0;       // a step, to all of them
    int64_t rebalances = 0;         // new RCB cuts during the run
  };
  const RankLoad& rank_load() const { return rank_load_; }
  std::string kernel_description() const;  // the physics the chosen force kernels contain

 private:
  // Writing forces and histories to `out`: every force, or all but the bonds'.
  void compute_forces(const ForceOutput& out, bool bonds = true);
  void move_walls();
  void step_bonds_substepped();  // symplectic Euler with the bonds on dt / bond_substeps
  // Its pieces (DistributedRun steps them with the ghosts forwarded between): the step's mean
  // velocities zeroed; one sub-step's kick and drift by the bond forces, adding to the means;
  // the velocities and the means swapped (the other forces read the means); the forces but the
  // bonds'; the outer kick, then the last sub-step's bond forces added to the forces.
  void begin_substeps();
  void bond_substep_drift();
  void swap_mean_velocities();
  void compute_other_forces();
  void end_substeps();
  // Into bond_f_, bond_t_; bonds that fail are removed (on a rank's part: left to DistributedRun).
  void compute_bond_forces();
  // Kick by `kick` with the current forces, drift by dt; the largest drift goes to the book.
  void kick_and_drift(double kick, double dt);
  void integrate_first_half();
  void integrate_second_half();
  void apply_local_damping();  // the non-viscous damping of Cundall (1987), after all forces
  void maybe_rebuild(bool allow_sort);
  void rebuild_neighbors(bool allow_sort);
  void break_bonds();
  void break_adhesives();  // the adhesive bonds that failed this pass, removed and logged

  Scene scene_;
  ContactSettings contact_;
  IntegrationSettings integration_;
  NeighborList neighbors_;
  std::vector<ForceHook> force_hooks_;
  std::unique_ptr<ForceKernels> kernels_;
  parallel::Communicator comm_;
  // A rank's part of a distributed scene: its last ghost_beads_ beads are copies of beads other
  // ranks own, which per-bead interactions (walls, meshes) skip (DistributedRun).
  size_t ghost_beads_ = 0;
  // A rank's part: the bonds that fail stay in the kernels' list for DistributedRun to apply on
  // every rank in one order.
  bool defer_bond_failures_ = false;
  RankLoad rank_load_;
  Decomposition decomposition_;
  // RCB on ranks, carried from run to run (DistributedRun): the last cuts (per rank x_lo, x_hi,
  // y_lo, y_hi) in the box they were made for, the imbalance right after them, and the CPU time
  // and steps this rank has measured since (time weights).
  struct RcbState {
    std::vector<std::array<double, 4>> boxes;
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    double cut_imbalance = 1, busy = 0;
    int64_t steps_timed = 0;
  };
  RcbState rcb_;
  // A rank's part: the whole scene as HookStep::whole gives it (DistributedRun); empty: scene_.
  std::function<const Scene&()> whole_scene_;
  friend class DistributedRun;
  // bond_substeps > 1: the bond forces of a sub-step and the step's mean velocities.
  std::vector<Vec3> bond_f_, bond_t_, mean_v_, mean_w_;
};

}  // namespace fibredem
