// The `fibrenet` command: run a case's stage chain, check or resolve a case, list the declared
// parameters and the output layout.
#include "fibredem/case/case_file.hpp"
#include "fibredem/io/output_layout.hpp"
#include "openfoam_case.hpp"
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fmt/format.h>
#include <thread>
#include <unistd.h>

using namespace fibredem;

namespace {

// `fibrenet check`: builds and sets up the scene without stepping and says what it found.
void check(const std::string& path) {
  Case c = read_case(path);
  c.set_up();
  const System& s = c.system;
  int fibres = 0, singles = 0;
  for (int32_t k : s.scene().beads.position_in_fibre) {
    fibres += k == 1;
    singles += k == 0;
  }
  const TimeStepEstimate est = s.estimate_time_step();
  fmt::print("case        {}\n", c.file);
  fmt::print(
      "scene       {} beads, {} bonds, {} fibres, {} spheres, {} materials, {} walls; mass {}\n",
      s.scene().beads.size(), s.scene().bonds.size(), fibres, singles - fibres,
      s.scene().materials.size(), s.scene().walls.size(),
      format_quantity(s.scene().mass_total(), dim::mass));
  fmt::print("kernels     {}\n", s.kernel_description());
  const bool stiff = std::isfinite(est.dt_critical), auto_dt = s.integration().auto_dt;
  if (stiff)
    fmt::print("critical dt {}, limited by {}\n", format_quantity(est.dt_critical, dim::time),
               est.limited_by);
  else
    fmt::print("critical dt none: no stiff interaction (no bond or contact on a free bead)\n");
  fmt::print("dt          {} ({})\n", format_quantity(s.dt(), dim::time),
             auto_dt ? fmt::format("auto: {} × critical", s.integration().safety)
             : stiff ? fmt::format("given: {:.3g} × critical", s.dt() / est.dt_critical)
                     : std::string("given"));
  for (const PlannedStage& st : c.stages) {
    const double dt = st.dt_at(s.dt(), auto_dt), f = st.stage->mass_scaling();
    fmt::print("stage       {} ({}): {} steps = {}{}\n", st.name, st.type->name, st.steps_at(dt),
               format_quantity(st.steps_at(dt) * dt, dim::time),
               f == 1 ? ""
                      : fmt::format(" (masses × {:g}: dt {})", f, format_quantity(dt, dim::time)));
  }
  const auto bond = std::find_if(c.stages.begin(), c.stages.end(),
                                 [](const PlannedStage& st) { return st.type->name == "bond"; });
  if (auto_dt && bond != c.stages.end() && bond + 1 != c.stages.end())
    fmt::print(
        "note        the bonds that stage \"{}\" adds may shorten the automatic dt of the "
        "stages after it (more steps)\n",
        bond->name);
}

// `fibrenet run CASE --np N` of a TOML case: this command again under `mpirun -np N`, without the
// --np option (Open MPI's run-as-root variables set as for fibreFoam). Returns only on failure.
int run_on_ranks(int argc, char** argv, int processes) {
  if (geteuid() == 0) {
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n <= 0) throw Error("cannot find this program's path (/proc/self/exe)");
  self[n] = '\0';
  std::vector<std::string> args = {"mpirun", "-np", std::to_string(processes), "--oversubscribe",
                                   self};
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--np" || a == "-n") {
      ++k;
      continue;
    }
    if (a.rfind("--np=", 0) == 0) continue;
    args.push_back(a);
  }
  std::vector<char*> exec;
  for (std::string& a : args) exec.push_back(a.data());
  exec.push_back(nullptr);
  execvp("mpirun", exec.data());
  throw Error(fmt::format("cannot start mpirun: {}", std::strerror(errno)));
}

// An error on MPI ranks: rank 0 says it and ends every rank; another rank says it (naming itself)
// only if rank 0, which has most likely met the same error, has not ended the run within 10 s.
[[noreturn]] void fail_on_ranks(const parallel::Communicator& world, const std::string& line,
                                int code) {
  if (world.rank() > 0) std::this_thread::sleep_for(std::chrono::seconds(10));
  fmt::print(stderr, "fibrenet{}: {}\n",
             world.rank() > 0 ? fmt::format(" (rank {})", world.rank()) : std::string(), line);
  std::fflush(stderr);
  world.abort(code);
}

}  // namespace

int main(int argc, char** argv) {
  parallel::init_mpi(argc, argv);
  const parallel::Communicator world = parallel::Communicator::world();
  CLI::App app{"FibreNet: fibre DEM process simulator"};
  app.require_subcommand(1);
  std::string case_path;
  RunOptions run_options;
  run_options.output_dir = "results";
  bool markdown = false;

  CLI::App* run = app.add_subcommand("run", "run the stages of a case");
  int processes = 1;
  run->add_option("case", case_path, "case file (TOML), or an OpenFOAM case directory (fibreFoam)")
      ->required();
  run->add_option("-o,--output", run_options.output_dir, "output directory")->capture_default_str();
  run->add_option(
      "--from", run_options.from,
      "start at this stage from the previous stage's checkpoint in the output directory");
  run->add_flag("--resume", run_options.resume,
                "go on with the interrupted stage from its partial checkpoint in the output "
                "directory");
  run->add_option("-n,--np", processes,
                  "MPI processes: a TOML case's DEM on that many ranks (docs/parallel.md); an "
                  "OpenFOAM case's fibreFoam (system/decomposeParDict)")
      ->capture_default_str();
  CLI::App* chk = app.add_subcommand("check", "build and set up a case without stepping");
  chk->add_option("case", case_path, "case file (TOML)")->required();
  CLI::App* resolve =
      app.add_subcommand("resolve",
                         "print the resolved case (bases merged, every default filled in, SI), as "
                         "DIR/resolved.toml holds it");
  resolve->add_option("case", case_path, "case file (TOML)")->required();
  CLI::App* params = app.add_subcommand("params", "print every declared case-file parameter");
  params->add_flag("--markdown", markdown, "as Markdown (docs/parameters.md)");
  CLI::App* layout = app.add_subcommand(
      "layout",
      "print every group, dataset and attribute of the results, snapshot and checkpoint files");
  layout->add_flag("--markdown", markdown, "as Markdown (the generated part of docs/output.md)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
      return app.exit(e);  // --help
    fmt::print(stderr, "fibrenet: error: {}\nRun with --help for more information.\n", e.what());
    return 2;  // a usage error; 1: an error of the case or the run
  }

  try {
    if (*run && is_openfoam_case(case_path)) {
      if (run->count("--output") || run->count("--from") || run_options.resume)
        throw Error(
            fmt::format("{} is an OpenFOAM case: its DEM output directory and first stage "
                        "are demOutput and from in constant/couplingProperties",
                        case_path));
      run_openfoam_case(case_path, processes);
    } else if (*run) {
      if (processes > 1 && !world.distributed()) return run_on_ranks(argc, argv, processes);
      if (run->count("--np") && processes != world.size())
        throw Error(fmt::format("--np {} under an MPI launcher that started {} processes",
                                processes, world.size()));
      run_options.on_ranks = world.distributed();
      // SIGINT, SIGTERM: the stage stops after its current step, its files complete; a second
      // one ends the process at once (its files are still whole: every write is committed).
      for (int sig : {SIGINT, SIGTERM})
        std::signal(sig, [](int sig) {
          if (request_stop(sig)) return;
          std::signal(sig, SIG_DFL);
          std::raise(sig);
        });
      run_case(read_case(case_path), run_options);
    }
    if (*chk) check(case_path);
    if (*resolve) fmt::print("{}", read_case(case_path).resolved_toml());
    if (*params) fmt::print("{}", parameter_reference(markdown));
    if (*layout) fmt::print("{}", layout::reference(markdown));
  } catch (const Interrupted& e) {
    if (world.distributed()) fail_on_ranks(world, e.what(), 128 + e.signal);
    fmt::print(stderr, "fibrenet: {}\n", e.what());
    return 128 + e.signal;  // as a shell reports a process ended by the signal
  } catch (const std::exception& e) {
    if (world.distributed()) fail_on_ranks(world, fmt::format("error: {}", e.what()), 1);
    fmt::print(stderr, "fibrenet: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
