// `fibrenet run`: the stage chain with its output (DIR/<stage>.h5, DIR/<stage>.checkpoint.h5), the
// restart from a stage (--from), the continuation of an interrupted stage (--resume), the lock of
// the output directory, stop requests (SIGINT, SIGTERM) and the progress line.
#include "fibredem/case/case_file.hpp"
#include "fibredem/io/output.hpp"
#include "case/output_lock.hpp"
#include "case/provenance.hpp"
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <optional>

namespace fibredem {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "set from a signal handler");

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
    skip_past(t, dt);
    return true;
  }
  // Steps of dt from time t that surely end at or before the step where the next event is due
  // (one short of it, so round-off in t cannot carry a chunk past it); at least 1.
  int64_t steps_before(double t, double dt) const {
    if (interval_ <= 0) return std::numeric_limits<int64_t>::max();
    const double steps = std::ceil((next_ - 0.5 * dt - t) / dt) - 1;
    return steps < 1 ? 1 : steps > 1e15 ? int64_t{1000000000000000} : static_cast<int64_t>(steps);
  }
  // The state after the events up to time t: the first event time after t (same additions as a
  // run that went through them, so a resumed run schedules the same steps).
  void skip_past(double t, double dt) {
    if (interval_ > 0)
      while (next_ < t + 0.5 * dt) next_ += interval_;
  }

 private:
  double interval_, next_;
};

// Where an interrupted stage goes on from: its partial checkpoint's record.
struct ResumePoint {
  double stage_start = 0;
  int64_t steps_done = 0;
  std::map<std::string, double> values;
  std::map<std::string, std::vector<double>> arrays;
};

class Driver final : public StageRun {
 public:
  Driver(System& s, const PlannedStage& stage, const OutputSchedule& sched, const fs::path& dir,
         OutputFile& out, FluidSolver* fluid, std::FILE* progress, std::string case_toml,
         const ResumePoint* resume)
      : s_(s),
        fluid_(fluid),
        stage_(stage),
        out_(out),
        progress_(progress),
        case_toml_(std::move(case_toml)),
        t0_(resume ? resume->stage_start : s.scene().time),
        snapshots_(sched.snapshot_every, t0_),
        rows_(sched.timeseries_every.value_or(stage.steps_at(s.dt()) * s.dt() / 200), t0_),
        checkpoints_(sched.checkpoint_every, t0_),
        partial_((dir / (stage.name + ".partial.checkpoint.h5")).string()),
        final_((dir / (stage.name + ".checkpoint.h5")).string()) {
    if (!resume) return;
    done_ = resume_at_ = resume->steps_done;
    values_ = resume->values;
    arrays_ = resume->arrays;
    snapshot_step_ = row_step_ = s.scene().step;  // the partial checkpoint came after both
    for (Schedule* sc : {&snapshots_, &rows_, &checkpoints_}) sc->skip_past(s.scene().time, s.dt());
  }

  System& system() override { return s_; }
  OutputFile& output() override { return out_; }
  int64_t planned_steps() const override { return stage_.steps_at(s_.dt()); }
  FluidSolver* fluid() override { return fluid_; }
  double stage_start() const override { return t0_; }
  double& saved_value(const std::string& name) override { return values_[name]; }
  std::vector<double>& saved_array(const std::string& name) override { return arrays_[name]; }
  void log(const std::string& line) override {
    fmt::print(progress_, "fibrenet: {}: {}\n", stage_.name, line);
    std::fflush(progress_);
  }

  // Step by step on one process; on MPI ranks in runs up to the next due event (snapshot, row,
  // checkpoint), which the ranks step without gathering the scene between.
  bool advance(int64_t steps) override {
    requested_ += steps;
    const bool ranks = s_.communicator().distributed();
    while (done_ < requested_) {
      const double t = s_.scene().time, dt = s_.dt();
      const int64_t chunk =
          ranks ? std::min({requested_ - done_, snapshots_.steps_before(t, dt),
                            rows_.steps_before(t, dt), checkpoints_.steps_before(t, dt)})
                : 1;
      s_.run(chunk);
      done_ += chunk;
      if (snapshots_.due(s_.scene().time, s_.dt())) snapshot();
      if (rows_.due(s_.scene().time, s_.dt())) row();
      if (checkpoints_.due(s_.scene().time, s_.dt())) save_partial();
      if ((ranks || done_ % 64 == 0) && Clock::now() - last_report_ >= std::chrono::seconds(2))
        report(false);
      check_stop();
    }
    return requested_ >= resume_at_;
  }
  // On MPI ranks every rank stops at the same point, when any has been asked to.
  void check_stop() override {
    double sig = stop_signal.load();
    s_.communicator().max(&sig, 1);
    if (sig > 0) interrupt(static_cast<int>(sig));
  }

  // A stage run anew: its earlier checkpoints would no longer describe its results.
  void start() {
    for (const std::string& old : {final_, partial_}) {
      if (!out_.writes()) break;
      std::error_code ec;
      fs::remove(old, ec);
      if (ec) throw Error(fmt::format("cannot remove the earlier {}: {}", old, ec.message()));
    }
    if (!s_.set_up_done()) s_.set_up();  // the first row's energies need the force kernels
    snapshot();
    row();
  }

  void finish() {
    if (snapshot_step_ != s_.scene().step) snapshot();
    if (row_step_ != s_.scene().step) row();
    out_.write_broken_bonds(s_);
    if (out_.writes()) {
      checkpoint::save(final_, s_, {case_toml_, "", 0, 0, {}, {}});
      std::error_code ignored;  // there is none unless checkpoint_every wrote one
      fs::remove(partial_, ignored);
    }
    report(true);
  }

 private:
  void snapshot() {
    out_.write_snapshot(s_);
    snapshot_step_ = s_.scene().step;
  }
  void row() {
    out_.append_timeseries(s_);
    row_step_ = s_.scene().step;
  }
  void save_partial() {
    if (!out_.writes()) return;
    checkpoint::Provenance p{case_toml_, stage_.name, t0_, done_, {}, {}};
    p.stage_values.assign(values_.begin(), values_.end());
    p.stage_arrays.assign(arrays_.begin(), arrays_.end());
    checkpoint::save(partial_, s_, p);
  }
  // After the step in progress: the state goes to the partial checkpoint (every file is already
  // whole on disk), then the run stops.
  [[noreturn]] void interrupt(int sig) {
    if (stage_.stage->resumable()) save_partial();
    report(false);
    throw Interrupted(
        sig, fmt::format("stopped by {} in stage \"{}\" at step {} (t = {}); what was written "
                         "is complete{}",
                         sig == SIGINT    ? "SIGINT"
                         : sig == SIGTERM ? "SIGTERM"
                                          : "a signal",
                         stage_.name, s_.scene().step, format_quantity(s_.scene().time, dim::time),
                         stage_.stage->resumable()
                             ? fmt::format("; --resume goes on from {}", partial_)
                             : fmt::format("; stage \"{}\" restarts with --from {}", stage_.name,
                                           stage_.name)));
  }

  // The share of the stage done: of its duration, or of its steps.
  double fraction() const {
    return stage_.duration ? (s_.scene().time - t0_) / *stage_.duration
                           : static_cast<double>(done_) / static_cast<double>(*stage_.steps);
  }

  // stage, step, simulated time, steps/s, ETA (or the wall time at the end), the stage figure.
  void report(bool end) {
    const auto now = Clock::now();
    last_report_ = now;
    const double wall = std::chrono::duration<double>(now - started_).count();
    const double rate = wall > 0 ? (done_ - resume_at_) / wall : 0;
    const double f = end ? 1.0 : std::min(fraction(), 1.0);
    const std::string when = end     ? fmt::format("done in {}", clock_text(wall))
                             : f > 0 ? fmt::format("ETA {}", clock_text(wall * (1 - f) / f))
                                     : std::string("ETA ?");
    fmt::print(progress_, "fibrenet: {} step {} ({:.0f}%)  t = {}  {:.3g} steps/s  {}  {}\n",
               stage_.name, done_, 100 * f, format_quantity(s_.scene().time, dim::time), rate, when,
               stage_.stage->figure(s_));
    std::fflush(progress_);
  }

  System& s_;
  FluidSolver* fluid_;
  const PlannedStage& stage_;
  OutputFile& out_;
  std::FILE* progress_;
  const std::string case_toml_;
  const double t0_;
  Schedule snapshots_, rows_, checkpoints_;
  const std::string partial_, final_;
  int64_t done_ = 0, requested_ = 0, resume_at_ = 0, snapshot_step_ = -1, row_step_ = -1;
  std::map<std::string, double> values_;
  std::map<std::string, std::vector<double>> arrays_;
  const Clock::time_point started_ = Clock::now();
  Clock::time_point last_report_ = started_;
};

// The <file>.part that a stopped process left half written (h5::File::commit): never read.
void remove_unfinished_writes(const fs::path& dir, const Case& c) {
  std::vector<fs::path> parts = {dir / "resolved.toml.part"};
  for (const PlannedStage& st : c.stages) {
    for (const char* suffix : {".h5", ".xdmf", ".checkpoint.h5", ".partial.checkpoint.h5"})
      parts.push_back(dir / (st.name + suffix + std::string(".part")));
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir / (st.name + ".snapshots"), ec))
      if (e.path().extension() == ".part") parts.push_back(e.path());
  }
  for (const fs::path& p : parts) {
    std::error_code ignored;  // absent, mostly
    fs::remove(p, ignored);
  }
}

size_t stage_index(const Case& c, const std::string& name, const std::string& option) {
  std::string names;
  for (size_t k = 0; k < c.stages.size(); ++k) {
    if (c.stages[k].name == name) return k;
    names += (names.empty() ? "" : ", ") + c.stages[k].name;
  }
  throw Error(
      fmt::format("{} {}: {} has no such stage; its stages are: {}", option, name, c.file, names));
}

// The checkpoint a run starts from, refused unless the case still determines its state.
System load_checked(const std::string& path, const Case& c, size_t stages,
                    const std::string& option, checkpoint::Provenance& p) {
  System s = checkpoint::load(path, &p);
  if (p.case_toml.empty())
    throw Error(
        fmt::format("{}: {} records no case, so what it holds cannot be checked against "
                    "{}; run the chain from its first stage",
                    option, path, c.file));
  const std::string changed =
      provenance::differences(provenance::parse(p.case_toml, path),
                              provenance::state_defining(c.resolved, stages));
  if (!changed.empty())
    throw Error(
        fmt::format("{}: {} was written for another case: {}. The state it holds does not "
                    "follow from {} as it is now; run from the first stage it changes "
                    "(or from the start)",
                    option, path, changed, c.file));
  // A run setting, not saved state; the kernels are chosen again for it, on the saved list.
  s.edit_integration().threads = c.system.integration().threads;
  s.resume(s.neighbors());
  return s;
}

}  // namespace

bool request_stop(int signal) noexcept {
  int none = 0;
  return stop_signal.compare_exchange_strong(none, signal);
}

Interrupted::Interrupted(int sig, const std::string& what) : Error(what), signal(sig) {}

void run_case(Case c, const RunOptions& options, std::FILE* progress) {
  const fs::path dir(options.output_dir);
  if (!options.from.empty() && options.resume)
    throw Error(
        "--from and --resume: give one (--from restarts a stage, --resume continues the "
        "interrupted one)");
  size_t first = options.from.empty() ? 0 : stage_index(c, options.from, "--from");
  for (size_t k = first; k < c.stages.size(); ++k)
    if (c.stages[k].stage->needs_fluid() && !options.fluid)
      throw Error(
          fmt::format("{}: stage \"{}\" needs a coupled fluid: run it with fibreFoam, "
                      "from an OpenFOAM case whose constant/couplingProperties names this "
                      "file (`fibrenet run CASE_DIR`; docs/coupling.md)",
                      c.file, c.stages[k].name));
  const parallel::Communicator ranks =
      options.on_ranks ? parallel::Communicator::world() : parallel::Communicator();
  const bool writer = ranks.rank() == 0;
  std::error_code ec;
  std::optional<OutputLock> lock;
  if (writer) {
    fs::create_directories(dir, ec);
    if (ec)
      throw Error(
          fmt::format("cannot create the output directory {}: {}", dir.string(), ec.message()));
    lock.emplace(dir);  // before anything in it is read or written
    remove_unfinished_writes(dir, c);
  }
  // Ranks > 0 write nothing (their files are Discard, their progress lines go nowhere).
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> nowhere(writer ? nullptr
                                                                 : std::fopen("/dev/null", "w"),
                                                          std::fclose);
  std::FILE* log = writer ? progress : nowhere.get();
  if (!log) throw Error("cannot open /dev/null for the progress lines of a rank > 0");

  System s;
  std::optional<ResumePoint> resume;
  if (options.resume) {
    first = c.stages.size();
    for (size_t k = 0; k < c.stages.size() && first == c.stages.size(); ++k)
      if (fs::exists(dir / (c.stages[k].name + ".partial.checkpoint.h5"))) first = k;
    if (first == c.stages.size())
      throw Error(
          fmt::format("--resume: {} holds no <stage>.partial.checkpoint.h5 of a stage of "
                      "{}: nothing to continue (--from restarts a stage)",
                      dir.string(), c.file));
    const PlannedStage& stage = c.stages[first];
    if (!stage.stage->resumable())
      throw Error(
          fmt::format("--resume: stage \"{}\" ({}) keeps state of its own between steps "
                      "that no checkpoint holds, so it cannot go on from inside; "
                      "--from {} restarts it",
                      stage.name, stage.type->name, stage.name));
    const std::string path = (dir / (stage.name + ".partial.checkpoint.h5")).string();
    checkpoint::Provenance p;
    s = load_checked(path, c, first + 1, "--resume", p);
    if (p.stage != stage.name)
      throw Error(fmt::format("--resume: {} was taken in stage \"{}\", not \"{}\"", path, p.stage,
                              stage.name));
    resume = ResumePoint{p.stage_start,
                         p.steps_done,
                         {p.stage_values.begin(), p.stage_values.end()},
                         {p.stage_arrays.begin(), p.stage_arrays.end()}};
  } else if (first > 0) {
    const std::string previous = (dir / (c.stages[first - 1].name + ".checkpoint.h5")).string();
    if (!fs::exists(previous))
      throw Error(
          fmt::format("--from {}: the checkpoint {} of the previous stage \"{}\" does not "
                      "exist; run that stage first",
                      options.from, previous, c.stages[first - 1].name));
    checkpoint::Provenance p;
    s = load_checked(previous, c, first, "--from", p);
  } else {
    c.set_up();  // checks the schedule and the chain too
    s = std::move(c.system);
  }
  if (first > 0 || resume) {  // the chain from here on, against the state it starts from
    check_stages(c, s, first);
    check_schedule(c, s.dt());
  }
  if (ranks.distributed()) {
    try {
      s.distribute(ranks, c.decomposition);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", c.file, e.what()));
    }
  }
  const std::string resolved = c.resolved_toml();
  if (writer) {
    const fs::path path = dir / "resolved.toml", part = dir / "resolved.toml.part";
    std::ofstream file(part);
    if (!(file << resolved) || (file.close(), !file) || (fs::rename(part, path, ec), ec))
      throw Error(fmt::format("cannot write {}", path.string()));
  }

  for (size_t k = first; k < c.stages.size(); ++k) {
    const PlannedStage& stage = c.stages[k];
    const std::string path = (dir / (stage.name + ".h5")).string();
    const ResumePoint* from = k == first && resume ? &*resume : nullptr;
    std::unique_ptr<OutputFile> results =
        !writer ? std::make_unique<OutputFile>(OutputFile::Discard{})
        : from  ? std::make_unique<OutputFile>(path, s, OutputFile::Continue{})
                : std::make_unique<OutputFile>(path, resolved);
    Driver d(s, stage, c.output, dir, *results, options.fluid, log,
             provenance::to_text(provenance::state_defining(c.resolved, k + 1)), from);
    if (!from) d.start();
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
