// Stability stress tests (docs/stability.md). test_time_step.cpp bisects the
// critical step of a free bond chain and of one sphere between two walls; here
// the time step is swept up to blow-up for scenes where several interactions
// share a bead (a compressed column of spheres, a bonded fibre resting on a
// floor, crossing fibres), under both integrators, against a stated band; the
// automatic step is run long and undamped, and on every shipped case; a forced
// instability never writes NaN; and extreme but valid inputs run or are refused
// with a reason.
#include "fibredem/case/case_file.hpp"
#include "fibredem/io/output.hpp"
#include <filesystem>
#include <gtest/gtest.h>
#include <hdf5/serial/hdf5.h>
#include <random>

using namespace fibredem;

namespace {

constexpr double a = 10e-6;

Material material(double Et, double E = 30e9) {
  Material m;
  m.youngs_modulus = E;
  m.shear_modulus = E / 2.6;
  m.transverse_modulus = Et;
  m.restitution = 1.0;  // undamped: the sweep sees the bare oscillator
  m.friction = 0;
  return m;
}

void excite(System& s, double speed, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (size_t k = 0; k < s.scene().beads.size(); ++k) {
    s.edit().beads.v[k] = speed * Vec3(u(rng), u(rng), u(rng));
    s.edit().beads.w[k] = speed / a * Vec3(u(rng), u(rng), u(rng));
  }
}

PlaneWall wall(double z, double nz) {
  PlaneWall w;
  w.point = Vec3(0, 0, z);
  w.normal = Vec3(0, 0, nz);
  return w;
}

// Scenes of the sweep; every bead keeps its contacts (overlaps ≫ the excitation
// amplitude).
enum class Arrangement { Column, FibreOnFloor, Crossing };
const char* name(Arrangement s) {
  return s == Arrangement::Column         ? "column of 4 spheres between walls"
         : s == Arrangement::FibreOnFloor ? "bonded fibre on a floor"
                                          : "two crossing fibres between walls";
}

System scene(Arrangement kind, double Et, Scheme scheme, double E = 30e9) {
  System s;
  s.edit().add_material(material(Et, E));
  s.edit().domain.lo = Vec3::Constant(-1e-3);
  s.edit().domain.hi = Vec3::Constant(1e-3);
  s.edit_contact().normal = NormalLaw::Linear;
  s.edit_contact().friction = false;
  s.edit_integration().scheme = scheme;
  s.set_check_every(0);             // the sweep detects blow-up itself
  const double squeeze = 0.01 * a;  // overlap of every contact
  if (kind == Arrangement::Column) {
    for (int k = 0; k < 4; ++k)
      s.edit().add_fibre({Vec3(0, 0, (2 * k + 1) * a - (k + 0.5) * squeeze)}, a, 0);
    s.edit().walls = {wall(0, 1), wall(8 * a - 4 * squeeze, -1)};
  } else if (kind == Arrangement::FibreOnFloor) {
    std::vector<Vec3> c;
    for (int k = 0; k < 10; ++k) c.emplace_back(2 * a * k, 0, a - squeeze);
    s.edit().add_fibre(c, a, 0);
    s.edit().walls = {wall(0, 1)};
  } else {
    std::vector<Vec3> x, y;
    for (int k = -3; k <= 3; ++k) {
      x.emplace_back(2 * a * k, 0, a - squeeze);
      y.emplace_back(0, 2 * a * k, 3 * a - 2 * squeeze);
    }
    s.edit().add_fibre(x, a, 0);
    s.edit().add_fibre(y, a, 0);
    s.edit().walls = {wall(0, 1), wall(4 * a - 3 * squeeze, -1)};
  }
  excite(s, 1e-4, 11);
  return s;
}

// 4000 steps at dt: the total energy leaves [0.5, 2] × its start, or turns
// non-finite.
bool blows_up(System s, double dt) {
  s.edit_integration().dt = 0;
  s.set_up();
  s.set_dt(dt);  // past set-up's check on purpose
  const double E0 = s.energies().total();
  for (int block = 0; block < 8; ++block) {
    s.run(500);
    const double E = s.energies().total();
    if (!(E < 2 * E0 && E > 0.5 * E0)) return true;
  }
  return false;
}

// Sweeps dt up from 0.9 × the estimate in steps of 5 % to the first blow-up,
// then bisects the last 5 % four times; returns the largest stable dt / the
// estimate (resolution 0.3 %).
double critical_ratio(const System& s) {
  const double est = s.estimate_time_step().dt_critical;
  double lo = 0.9, hi = lo;
  EXPECT_FALSE(blows_up(s, lo * est)) << "unstable at 0.9 × the estimate";
  while (!blows_up(s, (hi = lo * 1.05) * est) && hi < 4) lo = hi;
  for (int it = 0; it < 4; ++it) {
    const double mid = std::sqrt(lo * hi);
    (blows_up(s, mid * est) ? hi : lo) = mid;
  }
  return lo;
}

// Every floating-point dataset of an HDF5 file is finite.
herr_t check_dataset(hid_t file, const char* name, const H5O_info_t* info, void* bad) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  const hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  const hid_t t = H5Dget_type(d), space = H5Dget_space(d);
  if (H5Tget_class(t) == H5T_FLOAT) {
    std::vector<double> v(static_cast<size_t>(H5Sget_simple_extent_npoints(space)));
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    for (double x : v)
      if (!std::isfinite(x)) ++*static_cast<int*>(bad);
  }
  H5Sclose(space);
  H5Tclose(t);
  H5Dclose(d);
  return 0;
}
int non_finite_values(const std::string& path) {
  int bad = 0;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << path;
  H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_NATIVE, check_dataset, &bad, H5O_INFO_BASIC);
  H5Fclose(f);
  return bad;
}

const char* scheme_name(Scheme s) {
  return s == Scheme::SymplecticEuler ? "symplectic Euler" : "velocity Verlet";
}

}  // namespace

// The measured critical step over the estimate (dt_c = 2/ω_max with
// Gershgorin's bound, each bead's linear contact counted as two,
// time_step.cpp), in a band per scene: ≥ 1 (the estimate is safe) and ≤ 1.1 for
// the column (a chain of equal springs, Gershgorin nearly exact), ≤ 1.5 for the
// crossing fibres, ≤ 3 for the fibre on a floor (one-sided contacts: a bead
// that lifts off loses the stiff mode, so the growth saturates until dt far
// exceeds the estimate).
TEST(Stability, CriticalStepOfSharedBeadsWithinBand) {
  const std::pair<Arrangement, double> bands[] = {{Arrangement::Column, 1.1},
                                                  {Arrangement::FibreOnFloor, 3.0},
                                                  {Arrangement::Crossing, 1.5}};
  for (const auto& [kind, upper] : bands)
    for (double Et : {1e9, 10e9, 100e9})
      for (Scheme scheme : {Scheme::SymplecticEuler, Scheme::VelocityVerlet}) {
        const double r = critical_ratio(scene(kind, Et, scheme));
        std::printf("critical dt / estimate: %-36s E_t = %3.0f GPa  %-16s %.3f\n", name(kind),
                    Et / 1e9, scheme_name(scheme), r);
        EXPECT_GE(r, 1.0) << name(kind) << " E_t = " << Et;
        EXPECT_LE(r, upper) << name(kind) << " E_t = " << Et;
      }
}

// The automatic step (0.25 × the estimate) over 40,000 undamped steps: energy
// within 3 % (the linear law's energy error at each contact opening and
// closing, largest for E_t = 100 GPa).
TEST(Stability, AutomaticStepKeepsEnergyBounded) {
  for (Arrangement kind : {Arrangement::Column, Arrangement::FibreOnFloor, Arrangement::Crossing}) {
    System s = scene(kind, 100e9, Scheme::VelocityVerlet);
    s.set_check_every(100);
    s.set_up();
    const double E0 = s.energies().total();
    double worst = 0;
    for (int block = 0; block < 40; ++block) {
      s.run(1000);
      worst = std::max(worst, std::fabs(s.energies().total() / E0 - 1));
    }
    EXPECT_LT(worst, 0.03) << name(kind);
  }
}

// A system whose structure was edited is stepped, its forces or energies asked for only after
// set_up(): each says so instead of reading kernels that are gone.
TEST(Stability, ForcesOfASystemNotSetUpAreAnError) {
  System s = scene(Arrangement::Column, 30e9, Scheme::VelocityVerlet);
  s.set_up();
  s.edit();
  EXPECT_THROW(s.compute_forces(), Error);
  EXPECT_THROW(s.run(1), Error);
  EXPECT_THROW(s.energies(), Error);
  s.set_up();
  EXPECT_NO_THROW(s.run(1));
}

// Forced past the critical step by 1.5, 10 and 100 times, with the default
// check interval (100 steps) and output every 7 steps: the run stops with the
// stability error, and the file written so far holds no NaN or inf (the writers
// check the state before they write).
TEST(Stability, InstabilityStopsBeforeNaNReachesTheOutput) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "fibrenet_test_unstable.h5").string();
  for (Arrangement kind : {Arrangement::Column, Arrangement::FibreOnFloor})
    for (double factor : {1.5, 10.0, 100.0}) {
      SCOPED_TRACE(std::string(name(kind)) + " × " + std::to_string(factor));
      System s = scene(kind, 10e9, Scheme::SymplecticEuler);
      s.set_check_every(100);
      s.set_up();
      s.set_dt(factor * s.estimate_time_step().dt_critical);
      std::string message;
      {
        OutputFile out(path, "");
        try {
          for (int k = 0; k < 100000; ++k) {
            s.run(7);
            out.write_snapshot(s);
            out.append_timeseries(s);
          }
        } catch (const Error& e) {
          message = e.what();
        }
      }
      EXPECT_NE(message.find("unstable at step"), std::string::npos) << message;
      EXPECT_NE(message.find("a safe step is"), std::string::npos) << message;
      EXPECT_EQ(non_finite_values(path), 0);
    }
}

// Every shipped case, set up as `fibrenet run` sets it up (its first stage
// builds the scene), runs 300 steps at its automatic step under the stability
// monitor without an error, energy finite.
TEST(Stability, ShippedCasesAreStableAtTheirAutomaticStep) {
  for (const auto& dir : std::filesystem::directory_iterator(FIBRENET_SOURCE_DIR "/cases")) {
    const std::string path = (dir.path() / "case.toml").string();
    if (!std::filesystem::exists(path)) continue;
    SCOPED_TRACE(path);
    Case c = read_case(path);
    c.set_up();
    ASSERT_TRUE(c.system.integration().auto_dt);
    c.system.set_check_every(50);
    EXPECT_NO_THROW(c.system.run(300));
    const double E = c.system.energies().total();
    std::printf("%s: %zu beads, dt = %.4g s (%s), 300 steps, energy %.4g J\n", path.c_str(),
                c.system.scene().beads.size(), c.system.dt(),
                c.system.estimate_time_step().limited_by.c_str(), E);
    EXPECT_TRUE(std::isfinite(E));
  }
}

// A fibre of E = E_t = 1 TPa (33 × wood): the estimate follows its stiffness
// and the run is stable.
TEST(Stability, VeryStiffFibreRuns) {
  System soft = scene(Arrangement::FibreOnFloor, 30e9, Scheme::SymplecticEuler);
  System stiff = scene(Arrangement::FibreOnFloor, 1e12, Scheme::SymplecticEuler, 1e12);
  stiff.set_check_every(100);
  soft.set_up();
  stiff.set_up();
  // Stiffness × 33 → step / sqrt(33) (bond modes; contacts × 33 as well).
  EXPECT_NEAR(stiff.dt() / soft.dt(), std::sqrt(30e9 / 1e12), 0.02 * std::sqrt(30e9 / 1e12));
  const double E0 = stiff.energies().total();
  stiff.run(20000);
  EXPECT_NEAR(stiff.energies().total() / E0, 1, 0.02);
}

// Two spheres overlapping by 60 % of their contact radius at start (linear, E_t
// = 10 GPa, e = 1): they fly apart within a few steps (each moving < 0.2 radii
// per step at the automatic step), with the stored energy turned into kinetic
// energy; nothing is refused.
TEST(Stability, HeavyOverlapAtStartRuns) {
  System s;
  s.edit().add_material(material(10e9));
  s.edit().domain.lo = Vec3::Constant(-1e-3);
  s.edit().domain.hi = Vec3::Constant(1e-3);
  s.edit_contact().normal = NormalLaw::Linear;
  s.edit().add_fibre({Vec3(-0.7 * a, 0, 0)}, a, 0);
  s.edit().add_fibre({Vec3(0.7 * a, 0, 0)}, a, 0);  // overlap 0.6 a = 60 % of 2 R* = a
  s.set_up();
  const double E0 = s.energies().total();
  s.run(1000);
  const Energies E = s.energies();
  EXPECT_EQ(E.contact_normal, 0) << "still in contact";
  EXPECT_NEAR(E.total() / E0, 1, 0.01);
  EXPECT_GT(s.scene().beads.x[1].x() - s.scene().beads.x[0].x(), 2 * a);
}

// A straight fibre 1.5 times as long as its periodic box overlaps its own
// periodic image (beads k and k + 19 of 30 lie 10 µm apart); the run must stop
// with that reason, not NaN.
TEST(Stability, FibreLongerThanThePeriodicBoxIsRefused) {
  System s;
  s.edit().add_material(material(10e9));
  s.edit().domain.lo = Vec3(0, 0, 0);
  s.edit().domain.hi = Vec3(390e-6, 390e-6, 390e-6);
  s.edit().domain.periodic[0] = true;
  s.edit_contact().normal = NormalLaw::Linear;
  std::vector<Vec3> c;
  for (int k = 0; k < 30; ++k) c.emplace_back(2 * a * k, 200e-6, 200e-6);
  s.edit().add_fibre(c, a, 0);
  std::string message;
  try {
    s.set_up();
    s.run(10000);
  } catch (const Error& e) {
    message = e.what();
  }
  std::printf("fibre longer than the box: %s\n", message.c_str());
  EXPECT_NE(message.find("overlap"), std::string::npos) << message;
  EXPECT_NE(message.find("meets its own image through the periodic boundary"), std::string::npos)
      << message;
  for (const Vec3& x : s.scene().beads.x) EXPECT_TRUE(x.allFinite());
}
