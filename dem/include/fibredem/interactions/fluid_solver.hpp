// The interface between the DEM and a CFD solver that drives it (fibreFoam; docs/coupling.md,
// "Exchange"). Plain standard C++ only: the OpenFOAM side includes this header and nothing else of
// the DEM, and the DEM includes no OpenFOAM header. Fields live on the solver's uniform Cartesian
// grid, cell (i, j, k) at index i + nx (j + ny k); vectors are stored as 3 doubles per cell.
// Every rank of a parallel solver sees the whole grid.
#pragma once
#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace fibredem {

struct FluidGrid {
  std::array<double, 3> lo{}, hi{};  // [m], the box the cells fill
  std::array<int, 3> cells{};
  std::array<bool, 3> periodic{};  // cyclic patches
  size_t size() const { return size_t(cells[0]) * cells[1] * cells[2]; }
};

// What may cross (couplingProperties `exchange`): the fluid velocity always goes to the DEM;
// `momentum` sends the drag reaction to the fluid (two-way coupling), `voidfraction` the volume
// the beads displace.
struct Exchange {
  bool momentum = true;
  bool voidfraction = true;
};

// What the DEM hands to the fluid after the sub-steps of one fluid step (SI units).
struct ExchangeFields {
  std::vector<double> void_fraction;  // ε [-], 1 − solid volume / cell volume (never clamped)
  std::vector<double>
      drag_coefficient;  // K_sl [kg/(m³ s)], Σ_b w_bc β_b / V_c, β the bead's secant drag coefficient
  std::vector<double>
      drag_source;  // S [N/m³] (3 per cell), −Σ_b w_bc J_b / (Δt V_c), J_b the drag impulse on bead b over the step
  std::vector<double> velocity_used;  // u [m/s] (3 per cell): the fluid velocity the DEM saw
};

class FluidSolver {
 public:
  virtual ~FluidSolver() = default;
  virtual FluidGrid grid() const = 0;
  virtual Exchange exchange() const = 0;
  virtual double density() const = 0;    // [kg/m³]
  virtual double viscosity() const = 0;  // dynamic [Pa s]
  virtual double time_step() const = 0;  // the fluid step [s]; the DEM sub-steps it
  // The fluid velocity of every cell (3 per cell), the same on every rank.
  virtual std::vector<double> velocity() const = 0;
  // Advances the fluid by one step with what the DEM sent.
  virtual void advance(const ExchangeFields& fields) = 0;
  // Progress and check messages (the solver's master rank prints them).
  virtual void message(const std::string& text) const = 0;
};

// Runs the DEM case file `case_file` (its stages, `from` on; docs/case_files.md) with `fluid`
// driving the stages that ask for a coupled fluid (deposit with fluid = "coupled"). Results go to
// `output_dir` as for `fibrenet run`. Errors are thrown as std::runtime_error with the message of
// the DEM's Error (file, key, reason).
void run_coupled_case(const std::string& case_file, const std::string& output_dir,
                      const std::string& from, FluidSolver& fluid, std::FILE* progress);

}  // namespace fibredem
