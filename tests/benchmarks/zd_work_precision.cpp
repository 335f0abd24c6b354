// Work–precision of a quasi-static ZD compression (docs/accuracy.md; not a ctest): the stress–
// strain curve of a formed network (the demo chain's bonded sheet) between the floor and a top
// platen, by three schemes, each against CPU time:
//   viscous — the zd_compression stage's loading: the platen driven at a constant strain rate,
//             global damping α (F −= α m v), masses × mass_scale;
//   local   — the same with Cundall local damping α_l instead (F_k −= α_l |F_k| sign v_k);
//   fire    — quasi-static strain increments Δε, each relaxed by FIRE to a residual of
//             tol × 1 N on every bead (relaxation.hpp), real masses;
//   viscous/N — viscous with the bonds on N sub-steps of the (N times longer) automatic step
//             (integration.bond_substeps); its evaluations count the contact evaluations.
// Every run starts from the same state: the sheet relaxed by FIRE under the platen placed at its
// top (gravity off: the sheet's weight, 2e-7 N, is 1e-6 of the load at 30 % strain, and mass
// scaling would multiply it). The stress σ = F_platen / area is recorded every 0.02 of strain up
// to 0.3; the error of a run is max_k |σ_k − σ_ref,k| / σ_ref(0.3) against the reference, the
// finest FIRE run (printed last).
// Usage: zd_work_precision [CHECKPOINT=results/demo/bond.checkpoint.h5]
//        [all|dynamic|fire|substeps|substeps-unbreakable] > zd.csv
// (dynamic or fire: only those runs; substeps: viscous with and without bond sub-steps;
// substeps-unbreakable: the same and four FIRE runs on the sheet with its bonds made unbreakable,
// to 24 % strain, against viscous loading at 30 /s; fire and the substeps modes end with their
// reference).
//        tests/benchmarks/zd_work_precision_plot.py zd.csv docs/figures
#include "fibredem/io/output.hpp"
#include "fibredem/integrate/relaxation.hpp"
#include "fibredem/analysis/sample_geometry.hpp"
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

using namespace fibredem;

namespace {

constexpr double kRecordStrain = 0.02, kMaxStrain = 0.3;
int points = 15;  // recorded strains 0.02 … 0.3 (0.24 with unbreakable bonds)

double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// The sheet at rest under a platen touching its top, with floor and platen indices.
struct Specimen {
  System s;
  int floor = -1, top = -1;
  double z0 = 0, h0 = 0, area = 0;
};

Specimen prepare(const std::string& checkpoint) {
  Specimen p;
  p.s = checkpoint::load(checkpoint);
  p.s.edit().gravity = Vec3::Zero();
  p.floor = floor_wall(p.s);
  if (p.floor < 0) throw Error("the checkpoint has no floor (a wall with normal +z)");
  const SampleGeometry g = sample_geometry(p.s);
  p.z0 = p.s.scene().walls[p.floor].point.z();
  p.h0 = g.top - p.z0;
  p.area = g.area;
  p.top = add_top_platen(p.s, g.top, 0, p.floor);
  p.s.set_up();
  RelaxSettings c;
  c.tolerance = 1e-6;
  relax(p.s, c);
  return p;
}

struct Run {
  std::string scheme;
  double level = 0;  // α [1/s] (viscous), α_l (local) or the FIRE tolerance
  double rate = 0;   // strain rate [1/s] (dynamic), or the increment Δε (fire)
  double mass_scale = 1;
  double cpu = 0;
  int64_t evaluations = 0;  // force evaluations (steps)
  std::vector<double> stress;
};

void print(const Run& r) {
  std::printf("run,%s,%g,%g,%g,%.6g,%lld", r.scheme.c_str(), r.level, r.rate, r.mass_scale, r.cpu,
              static_cast<long long>(r.evaluations));
  for (double v : r.stress) std::printf(",%.8g", v);
  std::printf("\n");
  std::fflush(stdout);
}

// Dynamic loading as the zd_compression stage does it: the platen at −ε̇ h0, masses scaled,
// the stress read from the platen force at each recorded strain.
Run dynamic(const Specimen& start, const std::string& scheme, double level, double rate,
            double mass_scale, int bond_substeps = 1) {
  Specimen p = start;
  System& s = p.s;
  s.edit().walls[p.top].velocity = Vec3(0, 0, -rate * p.h0);
  s.edit_integration().global_damping = scheme == "viscous" ? level : 0;
  s.edit_integration().local_damping = scheme == "local" ? level : 0;
  s.edit_integration().bond_substeps = bond_substeps;
  s.edit_integration().auto_dt = true;
  s.edit().scale_mass(mass_scale);
  s.set_up();
  Run r{bond_substeps > 1 ? scheme + "/" + std::to_string(bond_substeps) : scheme, level, rate,
        mass_scale};
  const double t0 = cpu_seconds();
  for (int k = 0; k < points; ++k) {
    const double target = p.s.scene().time + kRecordStrain / rate;  // the next recorded strain
    while (s.scene().time < target) {
      s.step_once();
      ++r.evaluations;
    }
    r.stress.push_back(s.scene().walls[p.top].force.z() / p.area);
  }
  r.cpu = cpu_seconds() - t0;
  return r;
}

// Quasi-static: the platen moved by Δε h0, then FIRE to tol; the stress at each recorded strain.
Run quasi_static(const Specimen& start, double increment, double tol) {
  Specimen p = start;
  System& s = p.s;
  Run r{"fire", tol, increment, 1};
  RelaxSettings c;
  c.tolerance = tol;
  // A fixed scale, about the platen force at 30 % strain (0.92 N): the largest force at the start
  // of an increment is the platen's jump into the top beads, not the load.
  c.force_scale = 1.0;
  const int per_record = static_cast<int>(std::lround(kRecordStrain / increment));
  const double t0 = cpu_seconds();
  for (int k = 0; k < points; ++k) {
    for (int n = 0; n < per_record; ++n) {
      s.drive().walls[p.top].point.z() -= increment * p.h0;
      r.evaluations += relax(s, c).force_evaluations;
    }
    r.stress.push_back(s.scene().walls[p.top].force.z() / p.area);
  }
  r.cpu = cpu_seconds() - t0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "results/demo/bond.checkpoint.h5";
  const std::string which = argc > 2 ? argv[2] : "all";
  const bool unbreakable = which == "substeps-unbreakable";
  if (which != "all" && which != "dynamic" && which != "fire" && which != "substeps" &&
      !unbreakable) {
    std::fprintf(stderr,
                 "usage: zd_work_precision [CHECKPOINT] "
                 "[all|dynamic|fire|substeps|substeps-unbreakable]\n");
    return 2;
  }
  Specimen start = prepare(path);
  if (unbreakable) {
    // Without failure the curve is a smooth function of the integration; the contacts reach
    // half a radius of overlap near 28 % strain, so it stops at 24 %.
    for (BondType& t : start.s.edit().bond_types) t.Fr0 = t.Fs0 = t.Gb0 = t.Gt0 = kInfinity;
    start.s.set_up();
    points = 12;
  }
  std::fprintf(stderr, "%zu beads, %zu bonds, h0 = %.4g m, dt = %.3g s\n",
               start.s.scene().beads.size(), start.s.scene().bonds.size(), start.h0, start.s.dt());
  std::printf("kind,scheme,level,rate,mass_scale,cpu_s,evaluations");
  for (int k = 1; k <= points; ++k) std::printf(",s%.2f", k * kRecordStrain);
  std::printf("\n");
  if (which == "substeps") {
    // The stage's loading with 2 and 4 bond sub-steps, beside the single step at the same rates.
    for (double rate : {300.0, 100.0, 30.0}) {
      for (int n : {1, 2, 4}) print(dynamic(start, "viscous", 2000, rate, 100, n));
    }
    print(quasi_static(start, 0.0025, 1e-5));
    return 0;
  }
  if (unbreakable) {
    for (double rate : {1000.0, 300.0, 100.0})
      for (int n : {1, 2, 4}) print(dynamic(start, "viscous", 2000, rate, 100, n));
    for (double tol : {1e-4, 1e-5})
      for (double inc : {0.02, 0.005}) print(quasi_static(start, inc, tol));
    print(dynamic(start, "viscous", 2000, 30, 100));  // the reference
    return 0;
  }
  if (which != "fire") {
    // (a) the stage's loading with its viscous damping (cases/demo: α = 2000 1/s, masses × 100)
    // at strain rates from 3 times the demo's 1000 1/s down, and with a 10 times heavier damping.
    for (double rate : {3000.0, 1000.0, 300.0, 100.0, 30.0})
      print(dynamic(start, "viscous", 2000, rate, 100));
    for (double rate : {1000.0, 300.0, 100.0}) print(dynamic(start, "viscous", 20000, rate, 100));
    // (b) local damping.
    for (double rate : {3000.0, 1000.0, 300.0, 100.0})
      print(dynamic(start, "local", 0.5, rate, 100));
  }
  if (which == "dynamic") return 0;
  // (c) quasi-static increments with FIRE; the last (finest) run is the reference.
  for (double tol : {1e-2, 1e-3, 1e-4, 1e-5})
    for (double inc : {0.02, 0.01, 0.005}) print(quasi_static(start, inc, tol));
  print(quasi_static(start, 0.0025, 1e-5));
}
