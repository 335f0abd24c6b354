// Adhesive bonds (the bilinear mixed-mode cohesive law of docs/model.md §3) against the law's
// analytic peak force and fracture energy: one bond opened in mode I, mode II and mixed mode at
// three speeds, a glued fibre strip sheared off (lap shear: peak N_b A S, energy N_b A G_IIc) and
// peeled at 90° by a constant force (Kendall 1975: it peels above F = G w and holds below). Each test states its tolerance and prints its figure
// on a "[ figure ]" line; docs/validation.md quotes them.
#include "fibredem/integrate/system.hpp"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>

using namespace fibredem;

namespace {

constexpr double kA = 10e-6;  // bead radius [m]

AdhesiveType glue(double N, double S, double GI, double GII) {
  AdhesiveType t;
  t.name = "glue";
  t.stiffness = 1e11;
  t.normal_strength = N;
  t.shear_strength = S;
  t.normal_energy = GI;
  t.shear_energy = GII;
  return t;
}

// A fibre of `beads` beads 2a apart along x at z = a on a floor z = 0 (E, G = 0.383 E, bond damping
// ratio 0.5; one bead is a sphere), beads `first_glued` on each glued where it lies (area π a²).
System glued(int beads, const AdhesiveType& t, double E = 30e9, int first_glued = 0) {
  System s;
  Material m;
  m.name = "fibre";
  m.youngs_modulus = m.transverse_modulus = E;
  m.shear_modulus = E * (11.5 / 30);
  m.density = 1500;
  m.friction = 0;
  m.bond_damping = 0.5;
  const int mat = s.edit().add_material(m);
  std::vector<Vec3> centres;
  for (int k = 0; k < beads; ++k) centres.emplace_back(2 * kA * k, 0, kA);
  s.edit().add_fibre(centres, kA, mat);
  PlaneWall floor;
  floor.name = "floor";
  floor.material = mat;
  s.edit().walls.push_back(floor);
  s.edit().domain.lo = Vec3(-200, -20, -20) * kA;
  s.edit().domain.hi = Vec3(2 * beads + 60, 20, 2 * beads + 200) * kA;
  s.edit().adhesive_types.push_back(t);
  for (int k = first_glued; k < beads; ++k)
    s.edit().adhesives.add(k, 0, 0, centres[k], kPi * kA * kA);
  s.edit_contact().friction = false;
  return s;
}

void figure(const char* what, double value, double expected) {
  std::printf("[ figure   ] %s: %.6g vs %.6g (error %+.2e)\n", what, value, expected,
              value / expected - 1);
}

// The work done on the kinematic bead 0 moved at velocity u until no bond is left, and the
// largest pull it feels. The speed rises as (1 − cos(π t/T))/2 over T = 10 µs, three periods of
// the strip on its glue, √(KA/m) = 1.8e6 /s (a sudden start rings that mode, which the bonds'
// damping does not reach: the strip moves as one body).
struct Pull {
  double work = 0, peak = 0;
  size_t broken = 0;
};
Vec3 ramped(const Vec3& u, double t) {
  constexpr double T = 10e-6;
  return t < T ? 0.5 * (1 - std::cos(kPi * t / T)) * u : u;
}
Pull pull(System& s, const Vec3& u, int64_t max_steps) {
  Pull p;
  s.edit().beads.make_kinematic(0);
  s.set_up();
  for (int64_t n = 0; n < max_steps && s.scene().adhesives.size() > 0; ++n) {
    s.drive().beads.v[0] = ramped(u, s.scene().time);
    s.step_once();
    const Vec3 F = -s.scene().beads.f[0];  // what the puller exerts
    p.work += F.dot(s.scene().beads.v[0]) * s.dt();
    p.peak = std::max(p.peak, F.norm());
  }
  p.broken = s.scene().broken_adhesives.size();
  return p;
}

}  // namespace

// A single glued bead pulled off along the normal (mode I), along the wall (mode II) and at 45°
// (B = ½), each at 0.01, 0.1 and 1 m/s: the peak pull is A K δ_m0 and the work A G_c, with
// G_c = G_Ic + (G_IIc − G_Ic) B² (η = 2), within 2 %; the log names the mode shares.
TEST(Adhesion, SingleBondGivesThePeakAndEnergyOfTheLawInEveryModeAndAtEverySpeed) {
  const double N = 1e5, S = 2e5, GI = 1, GII = 2, K = 1e11, A = kPi * kA * kA;
  const AdhesiveType t = glue(N, S, GI, GII);
  struct Mode {
    const char* name;
    Vec3 direction;
    double peak, energy, mix;
  };
  const double dn0 = N / K, ds0 = S / K;
  const double dm0_45 = dn0 * ds0 * std::sqrt(2 / (ds0 * ds0 + dn0 * dn0));
  const Mode modes[] = {{"mode I", Vec3::UnitZ(), N, GI, 0},
                        {"mode II", Vec3::UnitX(), S, GII, 1},
                        {"mixed 45 deg", Vec3(1, 0, 1).normalized(), K * dm0_45,
                         GI + (GII - GI) * 0.25, 0.5}};
  for (const Mode& m : modes)
    for (double v : {0.01, 0.1, 1.0}) {
      System s = glued(1, t);
      s.edit_integration().dt = 1e-8;
      s.edit_integration().auto_dt = false;
      const Pull p = pull(s, v * m.direction, 100'000'000);
      char what[96];
      std::snprintf(what, sizeof what, "adhesion %s at %g m/s: peak [N]", m.name, v);
      figure(what, p.peak, A * m.peak);
      std::snprintf(what, sizeof what, "adhesion %s at %g m/s: work [J]", m.name, v);
      figure(what, p.work, A * m.energy);
      EXPECT_NEAR(p.peak / (A * m.peak), 1, 0.02) << m.name << " at " << v;
      EXPECT_NEAR(p.work / (A * m.energy), 1, 0.02) << m.name << " at " << v;
      ASSERT_EQ(p.broken, 1u);
      EXPECT_NEAR(s.scene().broken_adhesives[0].ratio[1], m.mix, 1e-6);
      EXPECT_EQ(s.scene().broken_adhesives[0].gid_j, -1);  // wall 0
    }
}

// A fibre strip of 40 beads 2a apart glued along its length, pulled along it at its first bead
// (lap shear, −x at 0.1 m/s). Its shear-lag length
// √(EA_f/(K w)) = 2.4 mm is three times its length, so the bonds load nearly together: the peak is
// N_b A S and the work N_b A G_IIc, within 2 %.
TEST(Adhesion, FibreStripShearedOffGivesTheLapShearPeakAndEnergy) {
  const double S = 1e5, GII = 1, A = kPi * kA * kA;
  const int beads = 40;
  System s = glued(beads, glue(S, S, GII, GII));
  const Pull p = pull(s, Vec3(-0.1, 0, 0), 10'000'000);
  figure("adhesion lap shear of a fibre strip: peak [N]", p.peak, beads * A * S);
  figure("adhesion lap shear of a fibre strip: work [J]", p.work, beads * A * GII);
  EXPECT_NEAR(p.peak / (beads * A * S), 1, 0.02);
  EXPECT_NEAR(p.work / (beads * A * GII), 1, 0.02);
  EXPECT_EQ(p.broken, static_cast<size_t>(beads));
}

// A fibre strip (E = 3 GPa, a = 10 µm, beads 2a apart) of 40 free beads and 20 glued ones
// (N = S = 1 MPa, G_Ic = G_IIc = 20 J/m², K = 1e12 Pa/m), pulled up at its free end by a constant
// force F (ramped over 0.5 ms; global damping 1000 /s). Kendall (1975): a strip at 90° peels when
// F (1 − cos 90°) > G w, w = A / spacing the glued area per length, whatever its bending stiffness
// (its bent part near the front, √(EI/F) = 0.28 mm long, travels with the front). At 0.98 G w
// it holds for 3 ms with every bond; at 1.02 G w it peels off within 3 ms.
TEST(Adhesion, FibreStripPeelsAboveKendallsForceAndHoldsBelow) {
  const double G = 20, A = kPi * kA * kA, w = A / (2 * kA);
  for (double f : {0.98, 1.02}) {
    const int arm = 40, beads = 60;
    AdhesiveType t = glue(1e6, 1e6, G, G);
    t.stiffness = 1e12;
    System s = glued(beads, t, 3e9, arm);
    s.edit_integration().global_damping = 1000;
    s.edit_integration().sort_every = 0;  // bead 0 stays the free end
    const double F = f * G * w, ramp = 0.5e-3;
    s.push_force_hook({[F, ramp](const HookStep& h) {
      const double t = h.scene.time, r = t < ramp ? 0.5 * (1 - std::cos(kPi * t / ramp)) : 1.0;
      h.scene.beads.f[0] += Vec3(0, 0, r * F);
    }});
    s.set_up();
    while (s.scene().time < 3e-3 && s.scene().adhesives.size() > 0) s.run(1000);
    std::printf("[ figure   ] adhesion peel by %.2f G w: %zu of %d bonds left after %.3g s\n", f,
                s.scene().adhesives.size(), beads - arm, s.scene().time);
    if (f < 1)
      EXPECT_EQ(s.scene().adhesives.size(), static_cast<size_t>(beads - arm));
    else
      EXPECT_EQ(s.scene().adhesives.size(), 0u);
  }
}
