// The force kernels of a scene, chosen once at set-up for the physics it contains: the bond loop
// is compiled with or without failure checks and damping, the contact loops for the normal law
// and with or without friction; absent physics has no loop at all.
// The loops run on `threads` threads (parallel/threads.hpp).
#pragma once
#include "fibredem/interactions/contact.hpp"
#include "fibredem/interactions/energies.hpp"
#include "fibredem/neighbor/neighbor_list.hpp"
#include "fibredem/state/scene.hpp"
#include <memory>
#include "mesh_bins.hpp"
#include "parallel/threads.hpp"

namespace fibredem {

// What a force pass reads: the scene and the pair list, never written.
struct ForceInput {
  const Scene& scene;
  const NeighborList& pairs;
  double dt;
  size_t owned;  // the beads before the ghosts (all of them in one process): walls touch these
};

// What a force pass writes: forces and torques (added to), the contact histories it advances and
// the walls' total forces. A step writes into the scene; set-up and energy queries into copies.
struct ForceOutput {
  std::vector<Vec3>& f;
  std::vector<Vec3>& t;
  std::vector<Vec3>& pair_shear;          // per listed pair
  std::vector<PlaneWall>& walls;          // their `shear` and `force`
  std::vector<MeshWall>& meshes;          // their `contacts`, `force` and `torque`
  std::vector<double>& adhesive_opening;  // the adhesive bonds' damage (AdhesiveBonds::opening)
};

class ForceKernels {
 public:
  using Loop = void (*)(const ForceInput&, const ForceOutput&, ForceKernels&, Energies*);
  // `threads`: the integration setting (0: OMP_NUM_THREADS if set, else 1).
  static std::unique_ptr<ForceKernels> choose(const Scene& s, const ContactSettings& contact,
                                              int threads);

  // [0]: forces only, [1]: forces and energy tallies (the `eflag` of LAMMPS' pair styles).
  // Null when the scene has no such interaction.
  Loop bonds[2] = {nullptr, nullptr};
  Loop contacts[2] = {nullptr, nullptr};
  Loop walls[2] = {nullptr, nullptr};
  Loop meshes[2] = {nullptr, nullptr};
  Loop adhesion[2] = {nullptr, nullptr};
  bool friction = false;
  bool bond_failure = false;
  std::string description;  // e.g. "bonds(failure) + hertz/friction + walls + meshes"

  int materials = 0;
  std::vector<ContactPair> pairs;   // materials × materials
  std::vector<MeshBins> mesh_bins;  // one per mesh wall
  int pair_index(int a, int b) const { return a * materials + b; }
  const ContactPair& pair(int a, int b) const { return pairs[pair_index(a, b)]; }

  struct Breaking {
    size_t bond;
    double ratio[4];
  };
  std::vector<Breaking> breaking;  // bonds that reached the criterion this step
  struct AdhesiveBreaking {
    size_t bond;
    double mode_mix;
  };
  std::vector<AdhesiveBreaking> adhesive_breaking;  // adhesive bonds that failed this step

  int threads = 1;  // integration.threads resolved (parallel::thread_count)
  parallel::Scatter scatter;
  // What each thread of a loop sums on its own, combined in thread order after the loop.
  struct Part {
    Energies energies;
    Vec3 wall_force = Vec3::Zero(), wall_torque = Vec3::Zero();
    MeshWall::Contacts mesh_contacts;
    std::vector<Breaking> breaking;
  };
  std::vector<Part> parts;  // one per thread
  void clear_parts();
  void combine_parts(Energies* E);  // energies into *E (if not null), breaking bonds appended
};

// Bond n's failure criterion in the scene's present state (the sum of the four ratios of
// bond_force.hpp; ≥ 1: it breaks at its next force evaluation).
double bond_failure_ratio(const Scene& s, size_t n);

}  // namespace fibredem
