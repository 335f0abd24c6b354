// The stage chain (DESIGN.md §4, thesis §4.2). A stage type is one file in dem/src/stages/ that
// declares its name, its keys, what it needs from the scene or the earlier stages, and how it
// runs; stage_registry.cpp lists them (an explicit list, since self-registration is dropped by
// the linker from a static library: STYLE.md lesson 1). The chain is checked before any work.
#pragma once
#include "fibredem/fluid_solver.hpp"
#include "fibredem/output.hpp"
#include "fibredem/parameters.hpp"
#include "fibredem/system.hpp"
#include <memory>

namespace fibredem {

// What a running stage sees: the system and a way to advance it with output on schedule.
class StageRun {
 public:
  virtual ~StageRun() = default;
  virtual System& system() = 0;
  // The stage's file DIR/<stage>.h5, for what the stage records itself (e.g. a curve).
  virtual OutputFile& output() = 0;
  // The stage's duration (or steps) as a number of steps at the current dt.
  virtual int64_t planned_steps() const = 0;
  // Steps the system, writing snapshots, time series and checkpoints when due and the progress
  // line on stderr.
  virtual void advance(int64_t steps) = 0;
  // The CFD solver driving this run (fibreFoam), or none.
  virtual FluidSolver* fluid() { return nullptr; }
};

// One configured stage; its own keys were read from the case when it was made.
class Stage {
 public:
  virtual ~Stage() = default;
  virtual void run(StageRun& run) = 0;
  // Changes the scene before it is set up, when this is the chain's first stage (the generate
  // stage places its fibres here, so an empty scene can be checked and set up).
  virtual void build(System&) {}
  // True when the stage needs a CFD solver (StageRun::fluid()); checked before any work.
  virtual bool needs_fluid() const { return false; }
  // The figure on the progress line; by default the kinetic energy.
  virtual std::string figure(System& s) const;
};

struct StageType {
  std::string name, meaning;
  // What the scene or an earlier stage must provide ("beads", "fibres", "network"), and what
  // this stage adds for the later ones.
  std::vector<std::string> needs, provides;
  std::vector<Parameter> keys;  // beyond type, name, duration and steps
  std::unique_ptr<Stage> (*make)(Section& keys);
};

const std::vector<StageType>& stage_types();
std::vector<std::string> stage_type_names();
// The keys of a [[stages]] entry of this type: the common ones and its own.
TableSchema stage_schema(const StageType& type);

struct PlannedStage {
  std::string name;
  const StageType* type = nullptr;
  std::optional<double> duration;  // [s]; or
  std::optional<int64_t> steps;
  std::unique_ptr<Stage> stage;
  int64_t steps_at(double dt) const;
};

// Reads the [[stages]] entries (stage names unique, each stage's needs met by `scene_provides`
// or an earlier stage) and appends their resolved tables to `resolved`.
std::vector<PlannedStage> plan_stages(const toml::array& entries,
                                      const std::vector<std::string>& scene_provides,
                                      toml::array& resolved);

}  // namespace fibredem
