// How a run on MPI ranks cuts the box (docs/parallel.md; the case's [parallel] table): a brick grid
// in x and y, or Zoltan's recursive coordinate bisection (RCB) of the beads in x and y, cut again
// at a list build when the largest part exceeds `imbalance` × the mean.
#pragma once
#include "fibredem/types.hpp"
#include <string>

namespace fibredem {

struct Decomposition {
  enum class Balance { Bricks, Rcb };
  Balance balance = Balance::Bricks;
  double imbalance = 1.1;
  // What RCB balances: the beads, or the CPU time of each rank's own work measured between list
  // builds, each of its beads weighing its rank's time a bead (LAMMPS' fix balance weight time).
  enum class Weights { Beads, Time };
  Weights weights = Weights::Beads;
  // The brick grid's bricks along x and y; 0: chosen for the least boundary between bricks
  // (the other count given or not), as LAMMPS' `processors * * 1`.
  int bricks_x = 0, bricks_y = 0;

  // Why this decomposition cannot cut `ranks` ranks, or "" when it can.
  std::string conflict(int ranks) const;
};

// The balancing as the case key parallel.balance names it.
inline const std::vector<Option<Decomposition::Balance>>& balances() {
  static const std::vector<Option<Decomposition::Balance>> all = {
      {"bricks", "a brick grid in x and y", Decomposition::Balance::Bricks},
      {"rcb", "Zoltan's recursive coordinate bisection, cut again as the beads move",
       Decomposition::Balance::Rcb}};
  return all;
}

// The weights as the case key parallel.weights names them.
inline const std::vector<Option<Decomposition::Weights>>& weightings() {
  static const std::vector<Option<Decomposition::Weights>> all = {
      {"beads", "equal shares of beads", Decomposition::Weights::Beads},
      {"time", "equal shares of the CPU time measured between list builds",
       Decomposition::Weights::Time}};
  return all;
}

}  // namespace fibredem
