// Benchmarks B3 (zd_compression), B4 (tensile) and the embedded-flow side of B5 (deposit),
// docs/benchmarks.md: one stage of a case's chain, started from the checkpoint of the stage
// before it (written by `fibrenet run CASE --output DIR`), its stepping timed and split as
// bench_timing.hpp does. The stage's own file goes to DIR/bench_<stage>.h5. A CASE whose
// integration.bond_substeps differs from the checkpoint's runs the stage with its own (so one
// chain's checkpoints serve both settings).
//   usage: stage_bench CASE DIR STAGE [threads=1]
#include "bench_timing.hpp"
#include "fibredem/case/case_file.hpp"
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <optional>

using namespace fibredem;

namespace {

// Advances by bench::TimedRun: no snapshots, time series or checkpoints during the stage.
class BenchRun final : public StageRun {
 public:
  BenchRun(System& s, OutputFile& out, const PlannedStage& stage, int threads)
      : s_(s), out_(out), stage_(stage), threads_(threads) {}
  System& system() override { return s_; }
  OutputFile& output() override { return out_; }
  int64_t planned_steps() const override { return stage_.steps_at(s_.dt()); }
  double stage_start() const override { return start_; }
  double& saved_value(const std::string& name) override { return values_[name]; }
  std::vector<double>& saved_array(const std::string& name) override { return arrays_[name]; }
  void log(const std::string& line) override {
    std::printf("%s: %s\n", stage_.name.c_str(), line.c_str());
  }
  bool advance(int64_t steps) override {
    if (!timed_) {  // the stage has set its scene up: report what the steps run
      std::printf("stepping: %zu beads, %zu bonds, dt %.4g s, kernels: %s\n",
                  s_.scene().beads.size(), s_.scene().bonds.size(), s_.dt(),
                  s_.kernel_description().c_str());
      timed_.emplace(threads_, INT64_MAX, 0.25);  // a phase sample every 0.25 s of CPU time
    }
    timed_->run(s_, steps);
    return true;
  }
  std::optional<bench::TimedRun> timed_;

 private:
  System& s_;
  const double start_ = s_.scene().time;
  std::map<std::string, double> values_;
  std::map<std::string, std::vector<double>> arrays_;
  OutputFile& out_;
  const PlannedStage& stage_;
  int threads_;
};

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s CASE DIR STAGE [threads=1]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[2], name = argv[3];
  const int threads = argc > 4 ? std::atoi(argv[4]) : 1;
  Case c = read_case(argv[1]);
  size_t k = 0;
  while (k < c.stages.size() && c.stages[k].name != name) ++k;
  if (k == c.stages.size()) throw Error(name + ": no such stage in " + c.file);
  System s;
  if (k == 0) {
    c.system.edit_integration().threads = threads;
    c.set_up();
    s = std::move(c.system);
  } else {
    s = checkpoint::load(dir + "/" + c.stages[k - 1].name + ".checkpoint.h5");
    const int substeps = c.system.integration().bond_substeps;
    const bool other_substeps = s.integration().bond_substeps != substeps;
    s.edit_integration().threads = threads;
    if (other_substeps) {
      // The case's bond sub-steps on the state another case's chain left: set up again, the
      // step chosen anew (not bit for bit the chain's own run).
      s.edit_integration().bond_substeps = substeps;
      s.edit_integration().auto_dt = c.system.integration().auto_dt;
      s.set_up();
    } else {
      s.resume(s.neighbors());
    }
  }
  const PlannedStage& stage = c.stages[k];
  OutputFile out(dir + "/bench_" + name + ".h5", c.resolved_toml());
  BenchRun run(s, out, stage, threads);
  const auto t0 = bench::Clock::now();
  const double c0 = bench::cpu_seconds();
  stage.stage->run(run);
  const double wall = bench::seconds(t0, bench::Clock::now()), cpu = bench::cpu_seconds() - c0;
  if (!run.timed_) throw Error(name + " ran no steps");
  bench::TimedRun& t = *run.timed_;
  t.finish(s);
  std::printf(
      "%s of %s: %lld steps in %.3f s wall, %.3f s CPU stepping (the whole stage, with "
      "its recording: %.3f s wall, %.3f s CPU), %lld neighbour builds, %zu pairs in the "
      "list at the end, %zu broken bonds\n",
      name.c_str(), c.file.c_str(), static_cast<long long>(t.steps()), t.wall(), t.cpu(), wall, cpu,
      static_cast<long long>(t.builds()), s.neighbors().size(), s.scene().broken_bonds.size());
  std::printf("memory per bead: %.0f bytes\n", bench::memory_per_bead(s));
  t.print(stdout);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "stage_bench: %s\n", e.what());
  return 1;
}
