// `fibrenet run`: the stage chain with its output (DIR/<stage>.h5, DIR/<stage>.checkpoint.h5), the
// restart from a stage (--from) and the progress line.
#include "fibredem/case_file.hpp"
#include "fibredem/output.hpp"
#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

namespace fibredem {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string clock_text(double seconds) {
  const auto s = static_cast<int64_t>(std::llround(seconds));
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

// Events every `interval` of simulated time from `start` (none when the interval is 0). In
// simulated time, not steps, so a stage may change dt (a re-set-up, mass scaling).
class Schedule {
 public:
  Schedule(double interval, double start) : interval_(interval), next_(start + interval) {}
  bool due(double t, double dt) {
    if (interval_ <= 0 || t < next_ - 0.5 * dt) return false;
    while (next_ < t + 0.5 * dt) next_ += interval_;
    return true;
  }

 private:
  double interval_, next_;
};

class Driver final : public StageRun {
 public:
  Driver(System& s, const PlannedStage& stage, const OutputSchedule& sched, const fs::path& dir,
         OutputFile& out, FluidSolver* fluid, std::FILE* progress)
      : s_(s),
        fluid_(fluid),
        stage_(stage),
        out_(out),
        progress_(progress),
        t0_(s.time),
        snapshots_(sched.snapshot_every, t0_),
        rows_(sched.timeseries_every.value_or(stage.steps_at(s.dt()) * s.dt() / 200), t0_),
        checkpoints_(sched.checkpoint_every, t0_),
        partial_((dir / (stage.name + ".partial.checkpoint.h5")).string()),
        final_((dir / (stage.name + ".checkpoint.h5")).string()) {}

  System& system() override { return s_; }
  OutputFile& output() override { return out_; }
  int64_t planned_steps() const override { return stage_.steps_at(s_.dt()); }
  FluidSolver* fluid() override { return fluid_; }

  void advance(int64_t steps) override {
    for (int64_t n = 0; n < steps; ++n) {
      s_.step_once();
      ++done_;
      if (snapshots_.due(s_.time, s_.dt())) snapshot();
      if (rows_.due(s_.time, s_.dt())) row();
      if (checkpoints_.due(s_.time, s_.dt())) checkpoint::save(partial_, s_);
      if (done_ % 64 == 0 && Clock::now() - last_report_ >= std::chrono::seconds(2)) report(false);
    }
  }

  void start() {
    snapshot();
    row();
  }

  void finish() {
    if (snapshot_step_ != s_.step) snapshot();
    if (row_step_ != s_.step) row();
    out_.write_broken_bonds(s_);
    out_.flush();
    checkpoint::save(final_, s_);
    std::error_code ignored;  // there is none unless checkpoint_every wrote one
    fs::remove(partial_, ignored);
    report(true);
  }

 private:
  void snapshot() {
    out_.write_snapshot(s_);
    snapshot_step_ = s_.step;
  }
  void row() {
    out_.append_timeseries(s_);
    row_step_ = s_.step;
  }

  // The share of the stage done: of its duration, or of its steps.
  double fraction() const {
    return stage_.duration ? (s_.time - t0_) / *stage_.duration
                           : static_cast<double>(done_) / static_cast<double>(*stage_.steps);
  }

  // stage, step, simulated time, steps/s, ETA (or the wall time at the end), the stage figure.
  void report(bool end) {
    const auto now = Clock::now();
    last_report_ = now;
    const double wall = std::chrono::duration<double>(now - started_).count();
    const double rate = wall > 0 ? done_ / wall : 0, f = std::min(fraction(), 1.0);
    const std::string when = end     ? fmt::format("done in {}", clock_text(wall))
                             : f > 0 ? fmt::format("ETA {}", clock_text(wall * (1 - f) / f))
                                     : std::string("ETA ?");
    fmt::print(progress_, "fibrenet: {} step {} ({:.0f}%)  t = {}  {:.3g} steps/s  {}  {}\n",
               stage_.name, done_, 100 * f, format_quantity(s_.time, dim::time), rate, when,
               stage_.stage->figure(s_));
    std::fflush(progress_);
  }

  System& s_;
  FluidSolver* fluid_;
  const PlannedStage& stage_;
  OutputFile& out_;
  std::FILE* progress_;
  const double t0_;
  Schedule snapshots_, rows_, checkpoints_;
  const std::string partial_, final_;
  int64_t done_ = 0, snapshot_step_ = -1, row_step_ = -1;
  const Clock::time_point started_ = Clock::now();
  Clock::time_point last_report_ = started_;
};

}  // namespace

void run_case(Case c, const RunOptions& options, std::FILE* progress) {
  const fs::path dir(options.output_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw Error(
        fmt::format("cannot create the output directory {}: {}", dir.string(), ec.message()));

  size_t first = 0;
  if (!options.from.empty()) {
    std::string names;
    while (first < c.stages.size() && c.stages[first].name != options.from) {
      names += (names.empty() ? "" : ", ") + c.stages[first].name;
      ++first;
    }
    if (first == c.stages.size())
      throw Error(fmt::format("--from {}: {} has no such stage; its stages are: {}", options.from,
                              c.file, names));
  }
  for (size_t k = first; k < c.stages.size(); ++k)
    if (c.stages[k].stage->needs_fluid() && !options.fluid)
      throw Error(fmt::format("{}: stage \"{}\" needs a coupled fluid: run it with fibreFoam, "
                              "from an OpenFOAM case whose constant/couplingProperties names this "
                              "file (`fibrenet run CASE_DIR`; docs/coupling.md)",
                              c.file, c.stages[k].name));
  System s;
  if (first > 0) {
    const std::string previous = (dir / (c.stages[first - 1].name + ".checkpoint.h5")).string();
    if (!fs::exists(previous))
      throw Error(
          fmt::format("--from {}: the checkpoint {} of the previous stage \"{}\" does not "
                      "exist; run that stage first",
                      options.from, previous, c.stages[first - 1].name));
    s = checkpoint::load(previous);
    s.integration.threads = c.system.integration.threads;  // a run setting, not saved state
    s.resume();
  } else {
    c.set_up();
    s = std::move(c.system);
  }
  const std::string resolved = c.resolved_toml();
  std::ofstream file(dir / "resolved.toml");
  if (!(file << resolved))
    throw Error(fmt::format("cannot write {}", (dir / "resolved.toml").string()));
  file.close();

  for (size_t k = first; k < c.stages.size(); ++k) {
    const PlannedStage& stage = c.stages[k];
    OutputFile out((dir / (stage.name + ".h5")).string(), resolved);
    Driver d(s, stage, c.output, dir, out, options.fluid, progress);
    d.start();
    stage.stage->run(d);
    d.finish();
  }
}

}  // namespace fibredem

namespace fibredem {

void run_coupled_case(const std::string& case_file, const std::string& output_dir,
                      const std::string& from, FluidSolver& fluid, std::FILE* progress) {
  RunOptions options;
  options.output_dir = output_dir;
  options.from = from;
  options.fluid = &fluid;
  run_case(read_case(case_file), options, progress);
}

}  // namespace fibredem
