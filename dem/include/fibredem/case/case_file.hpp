// A case file (docs/case_files.md): TOML with units → the scene (a System), the output schedule
// and the stage chain, with the resolved case (every key, in SI, defaults filled in) beside it.
#pragma once
#include "fibredem/stages/stage.hpp"
#include <cstdio>

namespace fibredem {

// Every table of a case file, in document order, the [[stages]] keys common to all stage types
// among them; the reference of every declared parameter (case tables, then each stage type).
const std::vector<TableSchema>& case_schema();
const TableSchema& case_table(std::string_view path);
std::string parameter_reference(bool markdown);

struct OutputSchedule {
  double snapshot_every = 0;               // [s]; 0: at each stage's start and end only
  std::optional<double> timeseries_every;  // [s]; none: 200 rows per stage
  double checkpoint_every = 0;             // [s]; 0: at each stage's end only
};

struct Case {
  std::string file;
  toml::table document;  // the case as written: its lines name the keys of later errors
  System system;         // the scene as built, not yet set up
  OutputSchedule output;
  Decomposition decomposition;  // on MPI ranks ([parallel])
  std::vector<PlannedStage> stages;
  // The case as understood: every key, in SI, defaults filled in ("auto" stays "auto": the time
  // step follows the critical step at every set-up).
  toml::table resolved;
  // What is allowed but likely a mistake: "case.toml:12: key 'fibres.points': ...".
  std::vector<std::string> warnings;
  std::string resolved_toml() const;
  // system.set_up(), its errors (e.g. a dt above the critical step) naming the case file; then
  // check_schedule at the step it set.
  void set_up();
};

// Parses a case; `file_name` names it in messages. Every error is an Error naming file:line,
// the key and the reason; so are overlapping beads (Scene::kMaxOverlap) and what a stage
// needs of the scene (check_stages).
Case parse_case(std::string_view text, const std::string& file_name);
// Reads and parses a case file, its warnings printed to stderr.
Case read_case(const std::string& path);

// What the stages from `first` on need of the scene (Stage::check), starting from `scene`: the
// case's (parse_case checks it) or a loaded checkpoint's. An Error names the stage's line and
// its key 'type'.
void check_stages(const Case& c, const System& scene, size_t first = 0);

// The most steps a stage may take: some 3 years at 10⁷ steps/s; a bigger count is a typo.
inline constexpr double kMaxStageSteps = 1e15;

// The output schedule and the stages' lengths at the scene's time step dt (the set-up's, or a
// loaded checkpoint's): an output interval below dt (which would write every step, many times)
// or a stage of more than kMaxStageSteps steps at its dt (PlannedStage::dt_at) is an Error
// naming the key.
void check_schedule(const Case& c, double dt);

// The most beads a case file may list or resample ([[fibres]] and [[spheres]]); a generate stage
// builds larger scenes. Some 400 MB of state: a typo in a spacing is refused, not allocated.
inline constexpr double kMaxCaseBeads = 1e6;

// Points at equal arc-length spacing ≤ `spacing` along a polyline, both ends included, so the
// polyline's curl and kinks persist in the chain of beads; more than kMaxCaseBeads is an Error.
std::vector<Vec3> resample_polyline(const std::vector<Vec3>& polyline, double spacing);

// `fibrenet run`: locks DIR (a second run into it is refused before anything is touched), sets
// up the case's scene (or, from stage `from` on, loads the previous stage's checkpoint; or, with
// `resume`, the interrupted stage's partial checkpoint), writes DIR/resolved.toml and runs the
// stages, each writing DIR/<stage>.h5 and DIR/<stage>.checkpoint.h5; progress lines go to
// `progress`. A checkpoint is used only if the case still determines the state it holds. Every
// file is whole on disk after each write, so an Error or a stop loses nothing written.
struct RunOptions {
  std::string output_dir = ".";
  std::string from;              // a stage name; empty: the first
  bool resume = false;           // go on with the stage that left a partial checkpoint
  FluidSolver* fluid = nullptr;  // the CFD solver for stages that need one (fibreFoam)
  // Step on the ranks of MPI_COMM_WORLD (docs/parallel.md): every rank runs the chain, rank 0
  // writes the output directory, the others write theirs to a scratch directory they remove.
  bool on_ranks = false;
};
void run_case(Case c, const RunOptions& options, std::FILE* progress = stderr);

// Asks the running stage to stop after its current step (async-signal-safe: for a SIGINT or
// SIGTERM handler); false if a stop was asked for already. The run then writes a partial
// checkpoint where the stage can resume, and run_case throws Interrupted.
bool request_stop(int signal) noexcept;
struct Interrupted : Error {
  Interrupted(int signal, const std::string& what);
  int signal;
};

}  // namespace fibredem
