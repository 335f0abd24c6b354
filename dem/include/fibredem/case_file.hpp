// A case file (docs/case_files.md): TOML with units → the scene (a System), the output schedule
// and the stage chain, with the resolved case (every key, in SI, defaults filled in) beside it.
#pragma once
#include "fibredem/stage.hpp"
#include <cstdio>

namespace fibredem {

struct OutputSchedule {
  double snapshot_every = 0;               // [s]; 0: at each stage's start and end only
  std::optional<double> timeseries_every;  // [s]; none: 200 rows per stage
  double checkpoint_every = 0;             // [s]; 0: at each stage's end only
};

struct Case {
  std::string file;
  System system;  // the scene as built, not yet set up
  OutputSchedule output;
  std::vector<PlannedStage> stages;
  // The case as understood: every key, in SI, defaults filled in ("auto" stays "auto": the time
  // step follows the critical step at every set-up).
  toml::table resolved;
  std::string resolved_toml() const;
  // system.set_up(), its errors (e.g. a dt above the critical step) naming the case file.
  void set_up();
};

// Parses a case; `file_name` names it in messages. Every error is an Error naming file:line,
// the key and the reason.
Case parse_case(std::string_view text, const std::string& file_name);
Case read_case(const std::string& path);

// The most beads a case file may list or resample ([[fibres]] and [[spheres]]); a generate stage
// builds larger scenes. Some 400 MB of state: a typo in a spacing is refused, not allocated.
inline constexpr double kMaxCaseBeads = 1e6;

// Points at equal arc-length spacing ≤ `spacing` along a polyline, both ends included, so the
// polyline's curl and kinks persist in the chain of beads; more than kMaxCaseBeads is an Error.
std::vector<Vec3> resample_polyline(const std::vector<Vec3>& polyline, double spacing);

// `fibrenet run`: sets up the case's scene (or, from stage `from` on, loads the previous stage's
// checkpoint), writes DIR/resolved.toml and runs the stages, each writing DIR/<stage>.h5 and
// DIR/<stage>.checkpoint.h5; progress lines go to `progress`. An Error leaves everything
// written so far flushed and closed.
struct RunOptions {
  std::string output_dir = ".";
  std::string from;  // a stage name; empty: the first
  FluidSolver* fluid = nullptr;  // the CFD solver for stages that need one (fibreFoam)
};
void run_case(Case c, const RunOptions& options, std::FILE* progress = stderr);

}  // namespace fibredem
