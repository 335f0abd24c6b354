// Linked cells + Verlet list with a skin (as ESyS-Particle and LAMMPS): the list holds every pair
// closer than a_i + a_j + skin and is rebuilt when a bead has moved more than half the skin.
// Tangential contact history lives with the pair and is carried over a rebuild by bead index.
#pragma once
#include "fibredem/state/beads.hpp"
#include "fibredem/state/domain.hpp"
#include <algorithm>

namespace fibredem {

// Pairs that never touch: beads of one chain within `bonds` bonds, and bonded pairs (sorted
// global-id pairs).
struct ContactExclusion {
  int bonds = 2;
  const std::vector<std::pair<int64_t, int64_t>>* bonded = nullptr;
  bool operator()(const Beads& b, int i, int j) const {
    if (b.chain[i] == b.chain[j] &&
        std::abs(b.position_in_fibre[i] - b.position_in_fibre[j]) <= bonds)
      return true;
    if (bonded == nullptr || bonded->empty()) return false;
    const auto key = b.gid[i] < b.gid[j] ? std::make_pair(b.gid[i], b.gid[j])
                                         : std::make_pair(b.gid[j], b.gid[i]);
    return std::binary_search(bonded->begin(), bonded->end(), key);
  }
};

struct NeighborList {
  std::vector<int32_t> i, j;  // pairs, i < j
  std::vector<Vec3> shear;    // tangential history per pair (friction only)
  std::vector<Vec3> x_ref;    // positions at the last build
  double skin = 0;
  int64_t builds = 0;

  size_t size() const { return i.size(); }
  // The beads in cell order go to *cell_order if given. The list does not depend on `threads`.
  // `occupied`: the share of the box the beads lie in (a rank's brick with its ghosts), which
  // scales the number of cells.
  void build(const Beads& beads, const Domain& domain, const ContactExclusion& excluded,
             bool keep_history, std::vector<int>* cell_order = nullptr, int threads = 1,
             double occupied = 1);
};

}  // namespace fibredem
