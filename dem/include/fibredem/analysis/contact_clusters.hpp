// Contact clusters (thesis §5, Paper II): connected sets of beads joined by fibre–fibre contacts,
// and the clusters that bridge both platens, with their share of the contact energy.
#pragma once
#include "fibredem/integrate/system.hpp"

namespace fibredem {

struct ClusterStats {
  size_t clusters = 0;            // clusters of ≥ 2 beads
  size_t bridging = 0;            // clusters touching both platens
  double contact_energy = 0;      // elastic normal energy of all fibre–fibre contacts [J]
  double bridging_energy = 0;     // of the contacts inside bridging clusters [J]
  size_t contacts = 0;            // touching fibre–fibre pairs
  double contacts_per_fibre = 0;  // 2 × contacts / fibres
  double bridging_share() const { return clusters ? double(bridging) / clusters : 0; }
  double bridging_energy_share() const {
    return contact_energy > 0 ? bridging_energy / contact_energy : 0;
  }
};

// Edges: touching pairs of beads of different fibres (from the neighbour list). A bead belongs to
// the bottom (top) platen's side when it touches wall `bottom` (`top`); −1: no such wall.
ClusterStats contact_clusters(const System& s, int bottom, int top);

// The same on an explicit graph: `edges` between `n` nodes with an energy each, `bottom`/`top`
// flags per node (for tests and post-processing).
ClusterStats contact_clusters(size_t n, const std::vector<std::pair<int, int>>& edges,
                              const std::vector<double>& energy, const std::vector<char>& bottom,
                              const std::vector<char>& top);

// Whether a chain of bonds (fibre bonds along a fibre, fibre–fibre bonds between fibres) joins a
// bead of `from` to a bead of `to`: the load path of a bonded specimen pulled between two grips.
bool joined_by_bonds(const System& s, const std::vector<int>& from, const std::vector<int>& to);

}  // namespace fibredem
