// FIRE relaxation (relaxation.hpp, docs/model.md §7) against static solutions: the cantilever
// under a tip load against Timoshenko, a sphere pressed on a wall by a constant force against the
// static linear and Hertz overlaps; its cost against viscous-damped dynamics to the same residual;
// kinematic beads and walls held; the Error when it does not converge. Each test prints its
// figure on a "[ figure ]" line.
#include "beam_fixture.hpp"
#include "fibredem/integrate/relaxation.hpp"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>

using namespace fibredem;
using fibredem::testing::Beam;
using fibredem::testing::make_cantilever;

namespace {

constexpr double kTipLoad = 1e-6;  // [N] (δ/L ~ 1e-3, as in test_beam.cpp)

// A 20-bond cantilever (beam_fixture.hpp) under a downward tip load, set up with dt = safety dt_c.
Beam loaded_cantilever(double damping_per_s = 0, double safety = 0.25) {
  Beam b = make_cantilever(20, damping_per_s);
  const int tip = b.tip;
  b.s.push_force_hook({[tip](const HookStep& h) { h.scene.beads.f[tip].z() -= kTipLoad; }});
  b.s.edit_integration().safety = safety;
  b.s.set_up();
  return b;
}

// Timoshenko: δ = P L³ / (3 E I) + P L / (κ G A).
double timoshenko(const Beam& b) {
  return kTipLoad * std::pow(b.L, 3) / (3 * b.E * b.I()) + kTipLoad * b.L / (b.kappa * b.G * b.A());
}

// The largest residual force (or torque / radius) over the free beads at the current state,
// without damping (the cantilever has no contact history, so an extra force pass changes nothing).
double residual(System& s) {
  const IntegrationSettings keep = s.integration();
  s.set_damping(0, keep.local_damping);
  s.compute_forces();
  s.set_damping(keep.global_damping, keep.local_damping);
  double r = 0;
  for (size_t i = 0; i < s.scene().beads.size(); ++i)
    if (s.scene().beads.inv_mass[i] > 0)
      r = std::max({r, s.scene().beads.f[i].norm(),
                    s.scene().beads.t[i].norm() / s.scene().beads.radius[i]});
  return r;
}

// A sphere (a = 1 mm) just touching a floor, pressed on it by a constant force F; set up.
System pressed_sphere(NormalLaw law, double F, double E, double nu) {
  System s;
  Material m;
  m.density = 2500;
  m.youngs_modulus = m.transverse_modulus = E;
  m.poisson_ratio = nu;
  m.shear_modulus = E / (2 * (1 + nu));
  m.restitution = 0.3;
  m.friction = 0.5;
  s.edit().add_material(m);
  s.edit_contact().normal = law;
  s.edit().domain.lo = Vec3::Constant(-4e-3);
  s.edit().domain.hi = Vec3::Constant(4e-3);
  s.edit().add_fibre({Vec3(0, 0, 1e-3)}, 1e-3, 0);
  s.edit().walls.emplace_back();
  s.push_force_hook({[F](const HookStep& h) { h.scene.beads.f[0].z() -= F; }});
  s.set_up();
  return s;
}

}  // namespace

// Timoshenko within 0.1 % (the chain's discretisation floor is ℓ²/4L² = 6.2e-4, test_beam.cpp),
// at a residual of 1e-7 P (the round-off floor of this beam's forces is about 3e-8 P).
TEST(Relaxation, CantileverTipLoadMatchesTimoshenko) {
  Beam b = loaded_cantilever();
  RelaxSettings c;
  c.tolerance = 1e-7;
  c.force_scale = kTipLoad;
  const RelaxResult r = relax(b.s, c);
  const double got = -b.s.scene().beads.x[b.tip].z(), expected = timoshenko(b);
  std::printf(
      "[ figure   ] FIRE cantilever: tip deflection %.6e m vs Timoshenko %.6e m (error "
      "%+.2e), %lld force evaluations, residual %.2e N\n",
      got, expected, got / expected - 1, static_cast<long long>(r.force_evaluations), r.residual);
  EXPECT_LE(r.residual, 1e-7 * kTipLoad);
  EXPECT_NEAR(got / expected, 1.0, 1e-3);
  // The relaxation is in pseudo-time and leaves the free beads at rest.
  EXPECT_EQ(b.s.scene().time, 0.0);
  EXPECT_EQ(b.s.scene().step, 0);
  for (const Vec3& v : b.s.scene().beads.v) EXPECT_EQ(v.norm(), 0.0);
}

// Static overlap of a sphere on a wall (R* = a, one material, so E_t* = E and
// Y* = E / 2(1 − ν²)): linear F = π E a δ (k_n = π E_t a*/2, a* = 2R*), Hertz F = 4/3 Y* √a δ^{3/2}.
// Within 1e-6 of the overlap at a residual of 1e-9 F.
TEST(Relaxation, SphereOnWallReachesStaticLinearAndHertzOverlap) {
  const double a = 1e-3, F = 1e-3, E = 1e8, nu = 0.3;
  for (NormalLaw law : {NormalLaw::Linear, NormalLaw::Hertz}) {
    System s = pressed_sphere(law, F, E, nu);
    RelaxSettings c;
    c.tolerance = 1e-9;
    const RelaxResult r = relax(s, c);
    const double Y = E / (2 * (1 - nu * nu));
    const double expected = law == NormalLaw::Linear
                                ? F / (kPi * E * a)
                                : std::pow(3 * F / (4 * Y * std::sqrt(a)), 2.0 / 3);
    const double got = a - s.scene().beads.x[0].z();
    std::printf(
        "[ figure   ] FIRE sphere on wall (%s): overlap %.8e m vs %.8e m (error %+.2e), "
        "%lld force evaluations\n",
        law == NormalLaw::Linear ? "linear" : "Hertz", got, expected, got / expected - 1,
        static_cast<long long>(r.force_evaluations));
    EXPECT_DOUBLE_EQ(r.force_scale, F);  // the load at the start: the sphere does not touch yet
    EXPECT_NEAR(got / expected, 1.0, 1e-6);
    EXPECT_NEAR(s.scene().walls[0].force.z(), -F, 1e-6 * F);
  }
}

// FIRE against viscous-damped dynamics at the damping fastest to 1 % in docs/accuracy.md
// (α = 2ω₁, critical for the first mode), at the default dt = 0.25 dt_c and at 0.9 dt_c (the
// fastest stable step there), both run until the largest residual force is below 1e-6 P. FIRE
// must need at least 10 and 3 times fewer force evaluations.
TEST(Relaxation, FasterThanViscousDampingToTheSameResidual) {
  const double tol = 1e-6 * kTipLoad;
  Beam fire = loaded_cantilever();
  RelaxSettings c;
  c.tolerance = 1e-6;
  c.force_scale = kTipLoad;
  const int64_t fire_evaluations = relax(fire.s, c).force_evaluations;

  const double omega1 = fibredem::testing::first_bending_frequency(make_cantilever(20));
  for (const auto& [safety, at_least] : {std::pair{0.25, 10.0}, std::pair{0.9, 3.0}}) {
    Beam damped = loaded_cantilever(2 * omega1, safety);
    const int tip = damped.tip;
    int64_t steps = 0;
    while (residual(damped.s) > tol && steps < 2000000) {
      damped.s.run(10);
      steps += 10;
    }
    const double ratio = static_cast<double>(steps) / static_cast<double>(fire_evaluations);
    std::printf(
        "[ figure   ] residual 1e-6 P: FIRE %lld force evaluations, viscous α = 2ω₁ at "
        "dt = %.2g dt_c %lld steps, ratio %.1f; tip deflections %.6e and %.6e m\n",
        static_cast<long long>(fire_evaluations), safety, static_cast<long long>(steps), ratio,
        -fire.s.scene().beads.x[fire.tip].z(), -damped.s.scene().beads.x[tip].z());
    EXPECT_LT(residual(damped.s), tol);
    EXPECT_GE(ratio, at_least);
    EXPECT_NEAR(fire.s.scene().beads.x[fire.tip].z() / damped.s.scene().beads.x[tip].z(), 1.0,
                1e-4);
  }
}

// A kinematic bead moving at a prescribed velocity and a moving wall are held during the
// relaxation, and get their velocities back after it.
TEST(Relaxation, HoldsKinematicBeadsAndWalls) {
  System s = pressed_sphere(NormalLaw::Linear, 1e-3, 1e8, 0.3);
  s.edit().walls[0].velocity = Vec3(0, 0, 0.1);
  s.edit().add_fibre({Vec3(2.5e-3, 0, 2e-3)}, 1e-3,
                     0);  // a held bead off the wall, moving sideways
  s.edit().beads.make_kinematic(1);
  s.edit().beads.v[1] = Vec3(1, 0, 0);
  s.set_up();
  const Vec3 held = s.scene().beads.x[1], wall = s.scene().walls[0].point;
  relax(s, RelaxSettings{});
  EXPECT_EQ(s.scene().beads.x[1], held);
  EXPECT_EQ(s.scene().walls[0].point, wall);
  EXPECT_EQ(s.scene().beads.v[1], Vec3(1, 0, 0));
  EXPECT_EQ(s.scene().walls[0].velocity, Vec3(0, 0, 0.1));
  EXPECT_EQ(s.scene().beads.v[0], Vec3::Zero());
}

// Too few iterations: an Error naming the residual and the tolerance.
TEST(Relaxation, NotConvergedIsAnError) {
  Beam b = loaded_cantilever();
  RelaxSettings c;
  c.tolerance = 1e-8;
  c.max_iterations = 50;
  try {
    relax(b.s, c);
    FAIL() << "relax() returned without converging";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("did not converge in 50 force evaluations"), std::string::npos) << what;
    EXPECT_NE(what.find("bead"), std::string::npos) << what;
  }
}
