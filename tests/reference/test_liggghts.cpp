// LIGGGHTS 3.8 (Debian's libliggghts) as an independent reference for FibreNet's contacts:
// the same scenes in both codes, LIGGGHTS run in-process (LAMMPS_NS::LAMMPS fed with
// input->one()), its forces read back each step through `fix external` (pf/callback) and its
// final state from atom->x, v, omega.
//   (1) an oblique two-sphere collision with friction and rotation (Hertz, tangential history):
//       force and torque histories and final velocities and spins equal within 1e-6 (relative);
//   (2) a settling bed of 150 spheres falling onto a frictional wall in a box periodic in x and y:
//       the same trajectories for the first 1000 steps, the same bed afterwards (mean height,
//       top, kinetic energy) within a few per cent.
// Both use velocity Verlet (LIGGGHTS fix nve/sphere; FibreNet Scheme::VelocityVerlet), and
// FibreNet LIGGGHTS' tangential law (TangentialLaw::Liggghts; its default caps spring and dashpot
// together, docs/model.md §4).
// If LIGGGHTS or MPI was not found at configure time, each test skips and says why.
#include "fibredem/integrate/system.hpp"
#include <gtest/gtest.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

#if FIBRENET_HAVE_LIGGGHTS
#include <mpi.h>
#include "atom.h"
#include "fix_external.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#endif

using namespace fibredem;

namespace {

[[maybe_unused]] void figure(const std::string& line) {
  std::printf("[ figure   ] %s\n", line.c_str());
  std::fflush(stdout);
}

[[maybe_unused]] std::string fmt_g(const char* format, double a, double b = 0, double c = 0,
                                   double d = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

struct SphereMaterial {
  double E = 1e7, nu = 0.3, e = 0.5, mu = 0.4;
};

[[maybe_unused]] Material fibrenet_material(const SphereMaterial& p, double density) {
  Material m;
  m.name = "sphere";
  m.density = density;
  m.transverse_modulus = p.E;
  m.youngs_modulus = p.E;
  m.shear_modulus = p.E / (2 * (1 + p.nu));
  m.poisson_ratio = p.nu;
  m.restitution = p.e;
  m.friction = p.mu;
  return m;
}

#if FIBRENET_HAVE_LIGGGHTS

bool g_mpi_started = false;

// One LIGGGHTS instance in this process. Its screen output goes to a file (LIGGGHTS' own error
// messages are written there, unbuffered, before it exits), named in the test's output.
class Liggghts {
 public:
  explicit Liggghts(const std::string& name) {
    if (!g_mpi_started) {
      int argc = 0;
      char** argv = nullptr;
      MPI_Init(&argc, &argv);
      g_mpi_started = true;
    }
    screen_ = std::string(LIGGGHTS_SCREEN_DIR) + "/liggghts_" + name + ".screen";
    std::printf("LIGGGHTS screen output: %s\n", screen_.c_str());
    std::vector<std::string> args = {"liggghts", "-screen", screen_, "-log",
                                     "none",     "-echo",   "screen"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    lmp_ = new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), MPI_COMM_WORLD);
    if (lmp_->screen) std::setvbuf(lmp_->screen, nullptr, _IONBF, 0);
  }
  ~Liggghts() { delete lmp_; }
  Liggghts(const Liggghts&) = delete;
  Liggghts& operator=(const Liggghts&) = delete;

  void cmd(const std::string& line) { lmp_->input->one(line.c_str()); }
  LAMMPS_NS::Atom& atom() { return *lmp_->atom; }
  int index(int tag) { return lmp_->atom->map(tag); }
  static Vec3 vec(const double* a) { return Vec3(a[0], a[1], a[2]); }
  Vec3 x(int tag) { return vec(atom().x[index(tag)]); }
  Vec3 v(int tag) { return vec(atom().v[index(tag)]); }
  Vec3 f(int tag) { return vec(atom().f[index(tag)]); }
  Vec3 omega(int tag) { return vec(atom().omega[index(tag)]); }
  Vec3 torque(int tag) { return vec(atom().torque[index(tag)]); }
  void set(double** field, int tag, const Vec3& value) {
    double* a = field[index(tag)];
    for (int k = 0; k < 3; ++k) a[k] = value[k];
  }

  // Calls `observe(step)` at the end of the force computation of every step (and once at set-up,
  // step 0): the forces in atom->f, torque are then those FibreNet has after its step.
  void observe_forces(std::function<void(int64_t)> observe) {
    observe_ = std::move(observe);
    cmd("fix observe all external pf/callback 1 1");
    auto* fix =
        static_cast<LAMMPS_NS::FixExternal*>(lmp_->modify->fix[lmp_->modify->find_fix("observe")]);
    fix->set_callback(&Liggghts::callback, this);
  }

  // The common set-up of a granular scene in SI units: one atom type, its material, Hertz with
  // tangential history.
  void granular(const std::string& boundary, const Vec3& lo, const Vec3& hi,
                const SphereMaterial& m, double skin, double dt,
                bool reset_history_on_separation = true) {
    cmd("atom_style granular");
    cmd("atom_modify map array sort 0 0");
    cmd("boundary " + boundary);
    cmd("newton off");
    cmd("communicate single vel yes");
    cmd("units si");
    cmd(fmt_g("region box block %.17g %.17g", lo.x(), hi.x()) +
        fmt_g(" %.17g %.17g", lo.y(), hi.y()) + fmt_g(" %.17g %.17g units box", lo.z(), hi.z()));
    cmd("create_box 1 box");
    cmd(fmt_g("neighbor %.17g bin", skin));
    cmd("neigh_modify delay 0");
    // LIGGGHTS 3.8 calls surfacesClose(), which resets the tangential history of a pair that no
    // longer touches, only for pairs closer than contact_distance_factor × (r_i + r_j); with the
    // default factor 1 that band is empty, so a pair that separates keeps its old shear
    // displacement until it leaves the neighbour list, and brings it into its next contact.
    // FibreNet (like LAMMPS' granular pair styles) resets it on separation; a factor of 1.5
    // makes LIGGGHTS do the same for every pair in its list.
    if (reset_history_on_separation) cmd("neigh_modify contact_distance_factor 1.5");
    cmd(fmt_g("fix m1 all property/global youngsModulus peratomtype %.17g", m.E));
    cmd(fmt_g("fix m2 all property/global poissonsRatio peratomtype %.17g", m.nu));
    cmd(fmt_g("fix m3 all property/global coefficientRestitution peratomtypepair 1 %.17g", m.e));
    cmd(fmt_g("fix m4 all property/global coefficientFriction peratomtypepair 1 %.17g", m.mu));
    cmd("pair_style gran model hertz tangential history");
    cmd("pair_coeff * *");
    cmd(fmt_g("timestep %.17g", dt));
  }
  void add_sphere(const Vec3& x, double radius, double density) {
    cmd(fmt_g("create_atoms 1 single %.17g %.17g %.17g units box", x.x(), x.y(), x.z()));
    const int tag = static_cast<int>(atom().natoms);
    cmd("set atom " + std::to_string(tag) +
        fmt_g(" diameter %.17g density %.17g", 2 * radius, density));
  }

 private:
  static void callback(void* self, LAMMPS_NS::bigint step, int nlocal, int*, double**,
                       double** fexternal) {
    for (int i = 0; i < nlocal; ++i)
      fexternal[i][0] = fexternal[i][1] = fexternal[i][2] = 0;  // adds nothing
    auto* me = static_cast<Liggghts*>(self);
    if (me->observe_) me->observe_(static_cast<int64_t>(step));
  }
  LAMMPS_NS::LAMMPS* lmp_ = nullptr;
  std::string screen_;
  std::function<void(int64_t)> observe_;
};

#endif  // FIBRENET_HAVE_LIGGGHTS

#if FIBRENET_HAVE_LIGGGHTS
#define REQUIRE_LIGGGHTS()
#else
#define REQUIRE_LIGGGHTS() \
  GTEST_SKIP() << "LIGGGHTS reference unavailable: " FIBRENET_LIGGGHTS_MISSING
#endif

}  // namespace

// ---------------------------------------------------------------------------------------------
// Oblique collision of two unequal spheres (radii 1 and 1.2 mm, densities 2500 and 3000 kg/m³)
// with friction and initial spins: E = 10 MPa, ν = 0.3, e = 0.5, μ = 0.1, dt = 1e-7 s; the
// contact slides (Coulomb limit) for part of its duration and sticks for the rest.
// Tolerance: the force and torque of every step within 1e-6 of the peak force (torque), the final
// velocities and spins within 1e-6 of the largest.
TEST(Liggghts, ObliqueCollisionWithFrictionAndRotation) {
  REQUIRE_LIGGGHTS();
#if FIBRENET_HAVE_LIGGGHTS
  SphereMaterial mat;
  mat.mu = 0.1;  // low enough that the contact slides for a quarter of its duration
  const double dt = 1e-7;
  const int steps = 4000;
  const double r[2] = {1e-3, 1.2e-3}, rho[2] = {2500, 3000};
  const Vec3 x0[2] = {Vec3(0, 0, 0), Vec3(2.24e-3, 0.6e-3, 0.25e-3)};
  const Vec3 v0[2] = {Vec3(0.6, 0.0, 0.05), Vec3(-0.4, -0.1, 0.0)};
  const Vec3 w0[2] = {Vec3(0, 0, 150), Vec3(-80, 40, 20)};

  // FibreNet.
  System s;
  for (int k = 0; k < 2; ++k) s.edit().add_material(fibrenet_material(mat, rho[k]));
  s.edit_contact().normal = NormalLaw::Hertz;
  s.edit_contact().friction = true;
  s.edit_contact().tangential = TangentialLaw::Liggghts;  // LIGGGHTS 3.8 tangential_model_history
  s.edit_integration().scheme = Scheme::VelocityVerlet;
  s.edit_integration().dt = dt;
  s.edit().domain.lo = Vec3(-5e-3, -5e-3, -5e-3);
  s.edit().domain.hi = Vec3(5e-3, 5e-3, 5e-3);
  for (int k = 0; k < 2; ++k) {
    s.edit().add_fibre({x0[k]}, r[k], k);
    s.edit().beads.v[k] = v0[k];
    s.edit().beads.w[k] = w0[k];
  }
  s.set_up();
  std::vector<std::array<Vec3, 4>> ours(steps + 1), theirs(steps + 1);
  int sliding = 0, sticking = 0;
  for (int n = 1; n <= steps; ++n) {
    s.step_once();
    ours[n] = {s.scene().beads.f[0], s.scene().beads.f[1], s.scene().beads.t[0],
               s.scene().beads.t[1]};
    const Vec3 d = s.scene().beads.x[0] - s.scene().beads.x[1];
    if (d.norm() >= r[0] + r[1]) continue;
    const Vec3 en = d.normalized();
    const double fn = s.scene().beads.f[0].dot(en), ft = (s.scene().beads.f[0] - fn * en).norm();
    ++(ft >= mat.mu * std::fabs(fn) * (1 - 1e-9) ? sliding : sticking);
  }

  // LIGGGHTS.
  Liggghts L("collision");
  L.granular("f f f", s.scene().domain.lo, s.scene().domain.hi, mat, 0.3e-3, dt);
  for (int k = 0; k < 2; ++k) L.add_sphere(x0[k], r[k], rho[k]);
  L.cmd("fix integrate all nve/sphere");
  for (int k = 0; k < 2; ++k) {
    L.set(L.atom().v, k + 1, v0[k]);
    L.set(L.atom().omega, k + 1, w0[k]);
  }
  L.observe_forces([&](int64_t step) {
    if (step >= 1 && step <= steps) theirs[step] = {L.f(1), L.f(2), L.torque(1), L.torque(2)};
  });
  L.cmd("run " + std::to_string(steps));

  double fpeak = 0, tpeak = 0, ferr = 0, terr = 0;
  int contact_steps = 0;
  for (int n = 1; n <= steps; ++n) {
    fpeak = std::max({fpeak, theirs[n][0].norm(), theirs[n][1].norm()});
    tpeak = std::max({tpeak, theirs[n][2].norm(), theirs[n][3].norm()});
    if (theirs[n][0].norm() > 0) ++contact_steps;
  }
  for (int n = 1; n <= steps; ++n) {
    ferr = std::max({ferr, (ours[n][0] - theirs[n][0]).norm(), (ours[n][1] - theirs[n][1]).norm()});
    terr = std::max({terr, (ours[n][2] - theirs[n][2]).norm(), (ours[n][3] - theirs[n][3]).norm()});
  }
  ASSERT_GT(contact_steps, 500) << "the spheres must collide";
  ASSERT_GT(sliding, 100) << "the contact must slide (Coulomb limit)";
  ASSERT_GT(sticking, 100) << "and stick (tangential spring and damping)";
  ASSERT_LT(contact_steps, steps - 100) << "and separate";
  double vmax = 0, wmax = 0, verr = 0, werr = 0;
  for (int k = 0; k < 2; ++k) {
    vmax = std::max(vmax, L.v(k + 1).norm());
    wmax = std::max(wmax, L.omega(k + 1).norm());
    verr = std::max(verr, (s.scene().beads.v[k] - L.v(k + 1)).norm());
    werr = std::max(werr, (s.scene().beads.w[k] - L.omega(k + 1)).norm());
  }
  figure(fmt_g("Liggghts collision: %.0f contact steps (%.0f sliding, %.0f sticking), ",
               static_cast<double>(contact_steps), sliding, sticking) +
         fmt_g("peak force %.4e N, max force difference %.2e (relative), max torque difference "
               "%.2e (relative)",
               fpeak, ferr / fpeak, terr / tpeak));
  figure(
      fmt_g("Liggghts collision: final velocity difference %.2e, spin difference %.2e "
            "(relative); FibreNet v1 = %.9f m/s, LIGGGHTS %.9f m/s",
            verr / vmax, werr / wmax, s.scene().beads.v[0].x(), L.v(1).x()));
  figure(fmt_g("Liggghts collision: final spin of sphere 1 FibreNet (%.6f, %.6f, %.6f) rad/s",
               s.scene().beads.w[0].x(), s.scene().beads.w[0].y(), s.scene().beads.w[0].z()) +
         fmt_g(", LIGGGHTS (%.6f, %.6f, %.6f)", L.omega(1).x(), L.omega(1).y(), L.omega(1).z()));
  EXPECT_LT(ferr / fpeak, 1e-6);
  EXPECT_LT(terr / tpeak, 1e-6);
  EXPECT_LT(verr / vmax, 1e-6);
  EXPECT_LT(werr / wmax, 1e-6);
#endif
}

// ---------------------------------------------------------------------------------------------
// A settling bed: 150 spheres (radius 1 mm, 2500 kg/m³, E = 5 MPa, ν = 0.45, e = 0.3, μ = 0.5,
// the B1 material) on a 5 × 5 × 6 simple-cubic lattice of 2.5 mm, jittered in x and y by up to
// 0.1 mm, in a 12.5 × 12.5 mm box periodic in x and y, falling onto a frictional wall at z = 0,
// dt = 2e-5 s, 15000 steps (0.3 s). FibreNet with its defaults (spatial sort every 1000 steps).
// Tolerances:
//  - trajectories: every position within 1e-6 of a radius up to step 2000 (0.04 s: the lower
//    three layers have hit the wall and each other, the spheres have been re-sorted once);
//    after that round-off (the two codes sum forces in different orders) grows chaotically;
//  - kinetic energy at 0.05 s (upper layers still falling onto the bed) within 2 %;
//  - the bed after 0.3 s: mean centre height and height of the top layer (mean of the 25 highest
//    centres, plus a) within 2 %; both beds at rest (kinetic energy below 1e-5 of the potential
//    energy released).
TEST(Liggghts, SettlingBedOfSpheres) {
  REQUIRE_LIGGGHTS();
#if FIBRENET_HAVE_LIGGGHTS
  SphereMaterial mat;
  mat.E = 5e6;
  mat.nu = 0.45;
  mat.e = 0.3;
  mat.mu = 0.5;
  const double a = 1e-3, rho = 2500, dt = 2e-5, pitch = 2.5e-3, L = 5 * pitch, H = 30e-3;
  const double mass = 4.0 / 3.0 * kPi * a * a * a * rho, inertia = 0.4 * mass * a * a;
  const int steps = 15000;
  std::vector<Vec3> x0;
  std::mt19937_64 rng(10007);
  std::uniform_real_distribution<double> jitter(-0.1e-3, 0.1e-3);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i)
        x0.emplace_back((i + 0.5) * pitch + jitter(rng), (j + 0.5) * pitch + jitter(rng),
                        1.25e-3 + k * pitch);
  const int N = static_cast<int>(x0.size());
  const std::vector<int64_t> checkpoints = {250,  500,  750,  1000, 1250,  1500,
                                            2000, 2500, 3000, 5000, 10000, 15000};
  struct State {
    std::vector<Vec3> x;
    double kinetic = 0;
  };

  System s;
  s.edit().add_material(fibrenet_material(mat, rho));
  s.edit_contact().normal = NormalLaw::Hertz;
  s.edit_contact().friction = true;
  s.edit_contact().tangential = TangentialLaw::Liggghts;  // LIGGGHTS 3.8 tangential_model_history
  s.edit_integration().scheme = Scheme::VelocityVerlet;
  s.edit_integration().dt = dt;
  s.edit().gravity = Vec3(0, 0, -9.81);
  s.edit().domain.lo = Vec3(0, 0, 0);
  s.edit().domain.hi = Vec3(L, L, H);
  s.edit().domain.periodic[0] = s.edit().domain.periodic[1] = true;
  for (const Vec3& x : x0) s.edit().add_fibre({x}, a, 0);
  PlaneWall floor;
  floor.name = "floor";
  s.edit().walls.push_back(floor);
  s.set_up();
  std::map<int64_t, State> ours, theirs;
  for (int64_t n = 1; n <= steps; ++n) {
    s.step_once();
    if (std::find(checkpoints.begin(), checkpoints.end(), n) == checkpoints.end()) continue;
    State& st = ours[n];
    st.x.resize(N);
    for (int k = 0; k < N; ++k) {
      st.x[s.scene().beads.gid[k]] = s.scene().beads.x[k];
      st.kinetic += 0.5 * mass * s.scene().beads.v[k].squaredNorm() +
                    0.5 * inertia * s.scene().beads.w[k].squaredNorm();
    }
  }

  Liggghts lig("bed");
  lig.granular("p p f", s.scene().domain.lo, s.scene().domain.hi, mat, s.contact().skin, dt);
  for (const Vec3& x : x0) lig.add_sphere(x, a, rho);
  lig.cmd("fix gravity all gravity 9.81 vector 0 0 -1");
  lig.cmd("fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0");
  lig.cmd("fix integrate all nve/sphere");
  lig.observe_forces([&](int64_t step) {
    if (std::find(checkpoints.begin(), checkpoints.end(), step) == checkpoints.end()) return;
    // At the end of the force computation x is at the new step and v, ω at the half step: the
    // final half kick (fix nve/sphere) gives the full-step values FibreNet reports.
    State& st = theirs[step];
    st.x.resize(N);
    for (int k = 0; k < N; ++k) {
      st.x[k] = lig.x(k + 1);
      const Vec3 v = lig.v(k + 1) + 0.5 * dt * lig.f(k + 1) / mass;
      const Vec3 w = lig.omega(k + 1) + 0.5 * dt * lig.torque(k + 1) / inertia;
      st.kinetic += 0.5 * mass * v.squaredNorm() + 0.5 * inertia * w.squaredNorm();
    }
  });
  lig.cmd("run " + std::to_string(steps));
  ASSERT_EQ(static_cast<int>(lig.atom().natoms), N) << "LIGGGHTS lost spheres";

  for (int64_t n : checkpoints) {
    double err = 0;
    for (int k = 0; k < N; ++k)
      err = std::max(err, s.scene().domain.minimum_image(ours[n].x[k] - theirs[n].x[k]).norm());
    figure(fmt_g("Liggghts bed step %.0f (t = %.3f s): max position difference %.2e radii, ",
                 static_cast<double>(n), n * dt, err / a) +
           fmt_g("kinetic energy FibreNet %.4e J, LIGGGHTS %.4e J (ratio %.4f)", ours[n].kinetic,
                 theirs[n].kinetic, ours[n].kinetic / theirs[n].kinetic));
    if (n <= 2000) {
      EXPECT_LT(err / a, 1e-6) << "step " << n;
    }
  }
  EXPECT_NEAR(ours[2500].kinetic / theirs[2500].kinetic, 1.0, 0.02);

  auto bed = [&](const std::vector<Vec3>& x) {
    std::vector<double> z;
    for (const Vec3& p : x) z.push_back(p.z());
    std::sort(z.begin(), z.end());
    double mean = 0, top = 0;
    for (double v : z) mean += v / N;
    for (int k = N - 25; k < N; ++k) top += z[k] / 25;
    return std::make_pair(mean, top + a);
  };
  const auto got = bed(ours[steps].x), ref = bed(theirs[steps].x);
  double released = 0;
  for (int k = 0; k < N; ++k) released += mass * 9.81 * (x0[k].z() - ours[steps].x[k].z());
  figure(
      fmt_g("Liggghts bed after 0.3 s: mean height FibreNet %.4f mm, LIGGGHTS %.4f mm "
            "(difference %+.2e)",
            1e3 * got.first, 1e3 * ref.first, got.first / ref.first - 1));
  figure(
      fmt_g("Liggghts bed after 0.3 s: top layer FibreNet %.4f mm, LIGGGHTS %.4f mm "
            "(difference %+.2e)",
            1e3 * got.second, 1e3 * ref.second, got.second / ref.second - 1));
  figure(
      fmt_g("Liggghts bed after 0.3 s: kinetic energy / released potential energy FibreNet "
            "%.2e, LIGGGHTS %.2e",
            ours[steps].kinetic / released, theirs[steps].kinetic / released));
  EXPECT_NEAR(got.first / ref.first, 1.0, 0.02);
  EXPECT_NEAR(got.second / ref.second, 1.0, 0.02);
  EXPECT_LT(ours[steps].kinetic, 1e-5 * released);
  EXPECT_LT(theirs[steps].kinetic, 1e-5 * released);
#endif
}

// MPI is started by the first LIGGGHTS instance (so listing the tests needs no MPI) and
// finalised here, once.
int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
#if FIBRENET_HAVE_LIGGGHTS
  if (g_mpi_started) MPI_Finalize();
#endif
  return rc;
}
