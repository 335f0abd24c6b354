// A DEM scene and its time loop: beads, bonds, contacts, walls, body forces, integration.
// set_up() chooses the force kernels for the physics present (a scene never pays for physics it
// does not use), checks the time step and builds the neighbour list.
#pragma once
#include "fibredem/beads.hpp"
#include "fibredem/bonds.hpp"
#include "fibredem/contact.hpp"
#include "fibredem/domain.hpp"
#include "fibredem/energies.hpp"
#include "fibredem/integration.hpp"
#include "fibredem/neighbor_list.hpp"
#include "fibredem/wall.hpp"
#include <functional>
#include <memory>

namespace fibredem {

class ForceKernels;

class System {
 public:
  System();
  ~System();
  System(const System&);
  System& operator=(const System&);
  System(System&&) noexcept;
  System& operator=(System&&) noexcept;

  Domain domain;
  Beads beads;
  Bonds bonds;
  std::vector<BondType> bond_types;
  std::vector<Material> materials;
  std::vector<PlaneWall> walls;
  ContactSettings contact;
  IntegrationSettings integration;
  Vec3 gravity = Vec3::Zero();
  NeighborList neighbors;
  std::vector<BrokenBond> broken_bonds;

  double time = 0;
  int64_t step = 0;

  // Internal counters; part of the state a checkpoint saves.
  struct Bookkeeping {
    double max_drift2 = 0;          // largest squared displacement since the last list build
    int64_t last_sort_step = 0;
    int32_t next_chain = 0, next_fibre = 0;
    int64_t next_bond_gid = 0, next_bead_gid = 0;
    std::vector<std::pair<int64_t, int64_t>> bonded_pairs;  // inter-fibre bonded gids, sorted
  } book;

  // Called after the interaction forces of every step: drag, test loads, servo controls.
  std::vector<std::function<void(System&)>> force_hooks;

  // Adds a fibre through the given bead centres (spacing must be ≤ 2a); returns the fibre id.
  // Bead mass and inertia carry the cylinder's mass per length ρπa² (mass_correction), else spheres.
  int add_fibre(const std::vector<Vec3>& centres, double radius, int material,
                bool mass_correction = true);
  // Adds a bond of the given type between two existing beads in their current configuration.
  void add_bond(int i, int j, int type);
  // Removes bond n (keeps the gid order); a cut fibre becomes two chains, an unbonded pair may
  // touch again (from the next neighbour-list build).
  void remove_bond(size_t n);
  // Plastic set: every bond's reference state (length, bond vector, relative orientation) becomes
  // its present one, so the present shape of the fibres is stress-free (a wet-pressed sheet dried
  // in its pressed shape). Returns the bond strain energy released [J].
  double set_bond_shapes();
  int add_material(const Material& m);
  int add_bond_type(const BondType& t);

  void set_up();                       // must be called before stepping (and after changes)
  // After every field was restored from a checkpoint: chooses the kernels, keeps the saved
  // neighbour list and forces (so the run continues bit for bit).
  void resume();
  void run(int64_t steps);             // advances; throws Error on instability
  void step_once();
  TimeStepEstimate estimate_time_step() const;
  // Throws Error naming the bead, the stiffest interaction and a safe dt if the state is
  // non-finite, a bead moves too far in one step, or contacts overlap beyond their bound.
  void check_stability() const;
  Energies energies();                 // by mode, at the current state
  void compute_forces();               // forces and torques of the current state
  // One pseudo-time step of an energy minimiser (relax(), relaxation.hpp): kicks every bead by
  // dt F/m and dt T/I with the current forces, drifts it by dt and rebuilds the neighbour list
  // when due (without sorting, so bead indices stay); walls, time and step do not advance.
  void advance_beads(double dt);

  // Mass scaling for quasi-static stages: every mass and inertia × factor (the critical step
  // grows by sqrt(factor) at the next set-up); factor 1/previous undoes it.
  void scale_mass(double factor);

  double dt() const { return integration.dt; }
  double mass_total() const;
  bool set_up_done() const { return kernels_ != nullptr; }
  std::string kernel_description() const;  // the physics the chosen force kernels contain

  // δ = a_i + a_j − |x_j − x_i| (minimum image): how far beads i and j overlap (< 0: their gap).
  double overlap(int i, int j) const {
    return beads.radius[i] + beads.radius[j] -
           domain.minimum_image(beads.x[j] - beads.x[i]).norm();
  }
  // δ over the pair's contact radius 2 a_i a_j / (a_i + a_j) (a for equal beads).
  double relative_overlap(int i, int j) const {
    return overlap(i, j) * (beads.radius[i] + beads.radius[j]) /
           (2 * beads.radius[i] * beads.radius[j]);
  }
  // The largest relative overlap of a contact: beyond it the beads tunnel through each other, an
  // instability (check_stability) and an error in a case file.
  static constexpr double kMaxOverlap = 0.5;

 private:
  void move_walls();
  void integrate_first_half();
  void integrate_second_half();
  void apply_damping();
  void maybe_rebuild(bool allow_sort);
  void rebuild_neighbors(bool allow_sort);
  void break_bonds();

  // Restores the contact history (and wall forces) a force evaluation changes, on scope exit.
  class HistoryGuard {
   public:
    explicit HistoryGuard(System& s);
    ~HistoryGuard();
   private:
    System& s_;
    std::vector<Vec3> shear_;
    std::vector<std::vector<Vec3>> wall_shear_;
    std::vector<Vec3> wall_force_;
  };

  std::unique_ptr<ForceKernels> kernels_;
};

}  // namespace fibredem
