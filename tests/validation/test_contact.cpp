// Contact mechanics against theory: Hertz impact (peak overlap and contact time), coefficient of
// restitution (Hertz with the LIGGGHTS damping, and linear), Coulomb friction on a wall (sliding
// deceleration, rolling, sticking and sliding on an incline, an oblique impact in gross sliding
// against impulse theory, no friction under tension), the linear stiffness k_n = π E_t a/2,
// and force = −∇energy for the normal contact laws. Each test states its tolerance and prints its
// figure on a "[ figure ]" line; docs/validation.md quotes them.
#include "fibredem/integrate/system.hpp"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <random>

using namespace fibredem;

namespace {

constexpr double kG = 9.81;
constexpr double kRadius = 1e-3;  // [m]
constexpr double kRho = 2500;     // [kg/m^3]

void figure(const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  std::printf("[ figure   ] ");
  std::vprintf(format, args);
  std::printf("\n");
  std::fflush(stdout);
  va_end(args);
}

Material sphere_material(double E, double nu, double e, double mu) {
  Material m;
  m.name = "sphere";
  m.density = kRho;
  m.transverse_modulus = E;
  m.youngs_modulus = E;
  m.shear_modulus = E / (2 * (1 + nu));
  m.poisson_ratio = nu;
  m.restitution = e;
  m.friction = mu;
  return m;
}

double sphere_mass(double a) { return 4.0 / 3.0 * kPi * a * a * a * kRho; }

// 1/Y* = Σ (1−ν²)/E over the two bodies (one material for both here).
double yeff(const Material& m) {
  return m.transverse_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
}

// Hertz impact without damping, F = K δ^{3/2} with K = 4/3 Y* sqrt(R*):
// ½ m* v² = 2/5 K δ_max^{5/2} gives δ_max = (15 m* v² / (16 Y* sqrt R*))^{2/5}, and
// t_c = 2 ∫_0^{δmax} dδ / sqrt(v² − 4K δ^{5/2}/(5 m*)) = 2 I δ_max / v with
// I = ∫_0^1 (1 − x^{5/2})^{−1/2} dx = (2/5) B(2/5, 1/2), so t_c = 2.9432 δ_max / v
// (Johnson 1985, Contact Mechanics, §11.4, eq. 11.24: t = 2.94 δ*/V).
double hertz_delta_max(double meff, double reff, double Y, double v) {
  return std::pow(15 * meff * v * v / (16 * Y * std::sqrt(reff)), 0.4);
}
double hertz_tc_constant() {
  return 2 * 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
}

struct Impact {
  double delta_max = 0;  // largest overlap [m]
  double t_contact = 0;  // duration of the overlap, crossings interpolated [s]
  double e = 0;          // −(separation speed)/(approach speed)
};

// Head-on impact at approach speed v0 of a sphere of radius a0 on a sphere of radius a1, or on a
// plane wall when a1 <= 0; no gravity, no friction, centre-of-mass frame.
Impact head_on(NormalLaw law, double a0, double a1, const Material& m, double v0, double dt) {
  System s;
  const int mat = s.edit().add_material(m);
  s.edit_contact().normal = law;
  s.edit_contact().friction = false;
  s.edit_integration().scheme = Scheme::VelocityVerlet;
  s.edit_integration().dt = dt;
  s.set_check_every(0);
  s.edit().domain.lo = Vec3(-8, -8, -8) * kRadius;
  s.edit().domain.hi = Vec3(8, 8, 8) * kRadius;
  const bool wall = a1 <= 0;
  const double gap = 2 * v0 * dt + 1e-3 * a0;
  if (wall) {
    s.edit().add_fibre({Vec3(0, 0, a0 + gap)}, a0, mat);
    s.edit().beads.v[0] = Vec3(0, 0, -v0);
    PlaneWall w;
    w.name = "floor";
    w.material = mat;
    s.edit().walls.push_back(w);
  } else {
    s.edit().add_fibre({Vec3(-a0 - gap / 2, 0, 0)}, a0, mat);
    s.edit().add_fibre({Vec3(a1 + gap / 2, 0, 0)}, a1, mat);
    const double m0 = s.scene().beads.mass[0], m1 = s.scene().beads.mass[1];
    s.edit().beads.v[0] = Vec3(v0 * m1 / (m0 + m1), 0, 0);
    s.edit().beads.v[1] = Vec3(-v0 * m0 / (m0 + m1), 0, 0);
  }
  s.set_up();
  auto overlap = [&] {
    return wall ? a0 - s.scene().beads.x[0].z()
                : a0 + a1 - (s.scene().beads.x[1] - s.scene().beads.x[0]).norm();
  };
  auto approach = [&] {
    return wall ? -s.scene().beads.v[0].z() : (s.scene().beads.v[0] - s.scene().beads.v[1]).x();
  };
  Impact out;
  double t_in = -1, prev = overlap();
  for (int64_t n = 0; n < 50'000'000; ++n) {
    s.step_once();
    const double d = overlap();
    out.delta_max = std::max(out.delta_max, d);
    if (prev <= 0 && d > 0) t_in = s.scene().time - dt * d / (d - prev);
    if (prev > 0 && d <= 0) {
      out.t_contact = (s.scene().time - dt * d / (d - prev)) - t_in;
      s.step_once();  // free flight from here on
      out.e = -approach() / v0;
      return out;
    }
    prev = d;
  }
  ADD_FAILURE() << "the beads never separated";
  return out;
}

// Independent reference for the damped Hertz law of LIGGGHTS (normal_model_hertz.h):
// m* δ'' = −(k_n δ + γ_n δ'), k_n = 4/3 Y* sqrt(R* δ), γ_n = −2 sqrt(5/6) β sqrt(2 Y* sqrt(R* δ) m*),
// integrated with classical RK4 and a fine step; returns the coefficient of restitution.
double hertz_restitution_rk4(double meff, double reff, double Y, double e_input, double v0) {
  const double lne = std::log(e_input);
  const double beta = lne / std::sqrt(lne * lne + kPi * kPi);
  auto accel = [&](double d, double dv) {
    const double s = std::sqrt(reff * std::max(d, 0.0));
    const double kn = 4.0 / 3.0 * Y * s;
    const double gn = -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2 * Y * s * meff);
    return -(kn * d + gn * dv) / meff;
  };
  const double tc = hertz_tc_constant() * hertz_delta_max(meff, reff, Y, v0) / v0;
  const double h = tc / 2e5;
  double d = 0, dv = v0;
  for (int n = 0; n < 10'000'000; ++n) {
    const double k1x = dv, k1v = accel(d, dv);
    const double k2x = dv + 0.5 * h * k1v, k2v = accel(d + 0.5 * h * k1x, dv + 0.5 * h * k1v);
    const double k3x = dv + 0.5 * h * k2v, k3v = accel(d + 0.5 * h * k2x, dv + 0.5 * h * k2v);
    const double k4x = dv + h * k3v, k4v = accel(d + h * k3x, dv + h * k3v);
    const double dn = d + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double dvn = dv + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (n > 10 && dn <= 0) {
      // The rate at the crossing, interpolated linearly between the two steps.
      const double f = d / (d - dn);
      return -(dv + f * (dvn - dv)) / v0;
    }
    d = dn;
    dv = dvn;
  }
  return NAN;
}

// Scenes on a frictional floor at z = 0 under a (possibly tilted) gravity.
struct Floor {
  System s;
  int mat = 0;
  Floor(const Material& m, const Vec3& g, double dt) {
    mat = s.edit().add_material(m);
    s.edit_contact().normal = NormalLaw::Hertz;
    s.edit_contact().friction = true;
    s.edit_integration().scheme = Scheme::VelocityVerlet;
    s.edit_integration().dt = dt;
    s.edit().gravity = g;
    s.edit().domain.lo = Vec3(-1, -1, -0.1);
    s.edit().domain.hi = Vec3(1, 1, 0.1);
    PlaneWall w;
    w.name = "floor";
    w.material = mat;
    s.edit().walls.push_back(w);
  }
  // Height of a sphere resting on the floor under the normal load W (Hertz, R* = a).
  double resting_height(double a, double W) const {
    const double Y = yeff(s.scene().materials[mat]);
    const double delta = std::pow(W / (4.0 / 3.0 * Y * std::sqrt(a)), 2.0 / 3.0);
    return a - delta;
  }
  Vec3 centre_of_mass_velocity() const {
    Vec3 p = Vec3::Zero();
    for (size_t i = 0; i < s.scene().beads.size(); ++i)
      p += s.scene().beads.mass[i] * s.scene().beads.v[i];
    return p / s.scene().mass_total();
  }
  Vec3 centre_of_mass() const {
    Vec3 p = Vec3::Zero();
    for (size_t i = 0; i < s.scene().beads.size(); ++i)
      p += s.scene().beads.mass[i] * s.scene().beads.x[i];
    return p / s.scene().mass_total();
  }
};

// Least-squares slope of y(t).
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  const double n = static_cast<double>(t.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    st += t[k];
    sy += y[k];
    stt += t[k] * t[k];
    sty += t[k] * y[k];
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Hertz impact without damping (e = 1): peak overlap and contact time against Hertz theory,
// within 1 %, for two equal spheres, two unequal spheres and a sphere on a wall.
TEST(Hertz, HeadOnImpactPeakOverlapAndContactTime) {
  const Material m = sphere_material(1e7, 0.3, 1.0, 0.0);
  const double v0 = 1.0;
  struct Case {
    const char* name;
    double a0, a1;
  };
  for (const Case c :
       {Case{"equal spheres", kRadius, kRadius}, Case{"spheres 1 mm + 2 mm", kRadius, 2 * kRadius},
        Case{"sphere on wall", kRadius, 0.0}}) {
    const bool wall = c.a1 <= 0;
    const double m0 = sphere_mass(c.a0), m1 = wall ? 0 : sphere_mass(c.a1);
    const double meff = wall ? m0 : m0 * m1 / (m0 + m1);
    const double reff = wall ? c.a0 : c.a0 * c.a1 / (c.a0 + c.a1);
    const double Y = yeff(m);
    const double dmax = hertz_delta_max(meff, reff, Y, v0);
    const double tc = hertz_tc_constant() * dmax / v0;
    const Impact got = head_on(NormalLaw::Hertz, c.a0, c.a1, m, v0, tc / 2000);
    const double err_d = got.delta_max / dmax - 1, err_t = got.t_contact / tc - 1;
    figure(
        "Hertz %s: delta_max %.6e m (theory %.6e, error %+.2e), t_c %.6e s (theory %.6e, "
        "error %+.2e), e %.6f",
        c.name, got.delta_max, dmax, err_d, got.t_contact, tc, err_t, got.e);
    EXPECT_NEAR(got.delta_max / dmax, 1.0, 0.01) << c.name;
    EXPECT_NEAR(got.t_contact / tc, 1.0, 0.01) << c.name;
    EXPECT_NEAR(got.e, 1.0, 1e-3) << c.name << ": an undamped impact is elastic";
  }
  figure("Hertz contact-time constant t_c v / delta_max = %.5f (Johnson eq. 11.24: 2.94)",
         hertz_tc_constant());
}

// The contact time of a Hertz impact scales as v^{-1/5} (over two decades of impact speed, 1 %).
TEST(Hertz, ContactTimeScalesAsVelocityToMinusOneFifth) {
  const Material m = sphere_material(1e7, 0.3, 1.0, 0.0);
  const double meff = sphere_mass(kRadius) / 2, reff = kRadius / 2, Y = yeff(m);
  for (double v0 : {0.01, 0.1, 1.0}) {
    const double tc = hertz_tc_constant() * hertz_delta_max(meff, reff, Y, v0) / v0;
    const Impact got = head_on(NormalLaw::Hertz, kRadius, kRadius, m, v0, tc / 2000);
    figure("Hertz v0 = %.2f m/s: t_c %.6e s, theory 2.868 (m*^2/(R* Y*^2 v))^(1/5) = %.6e s", v0,
           got.t_contact, 2.8683 * std::pow(meff * meff / (reff * Y * Y * v0), 0.2));
    EXPECT_NEAR(got.t_contact / tc, 1.0, 0.01) << "v0 = " << v0;
  }
}

// ---------------------------------------------------------------------------------------------
// Linear spring–dashpot: e is reproduced exactly by γ = −2β sqrt(k m*), β = ln e/sqrt(ln²e + π²);
// tolerance 2 % (the measured error is that of the time step, ~1e-4). The contact time is
// π/(ω0 sqrt(1 − β²)), ω0 = sqrt(k_n/m*), also within 2 %.
TEST(Restitution, LinearReproducesInput) {
  for (double e : {0.3, 0.5, 0.8}) {
    const Material m = sphere_material(1e7, 0.3, e, 0.0);
    const double kn = kPi * m.transverse_modulus * kRadius / 2;
    const double meff = sphere_mass(kRadius) / 2;
    const double lne = std::log(e), beta = lne / std::sqrt(lne * lne + kPi * kPi);
    const double tc = kPi / (std::sqrt(kn / meff) * std::sqrt(1 - beta * beta));
    const Impact got = head_on(NormalLaw::Linear, kRadius, kRadius, m, 1.0, tc / 2000);
    figure("Restitution linear e = %.1f: measured %.6f (error %+.2e), t_c %.6e s (theory %.6e)", e,
           got.e, got.e / e - 1, got.t_contact, tc);
    EXPECT_NEAR(got.e / e, 1.0, 0.02) << "e = " << e;
    EXPECT_NEAR(got.t_contact / tc, 1.0, 0.02) << "e = " << e;
  }
}

// Hertz with the LIGGGHTS damping γ_n = −2 sqrt(5/6) β sqrt(S_n m*), S_n = 2Y* sqrt(R*δ), and the
// linear mapping β(e). Checked, each within 0.2 %:
// (1) FibreNet against an independent RK4 integration of the same law (fine step);
// (2) the restitution does not depend on the impact speed (0.1 and 1 m/s), a property of the
//     δ^{1/4} damping, and is the same for a sphere on a wall;
// (3) against the input e: measured here, the law reproduces e far better than its derivation
//     promises (RK4: |e − e_input| < 1e-6 for e = 0.1–0.95; FibreNet at dt = t_c/2000: −4e-4 for
//     e = 0.3, from the time step); the tolerance of 2 % is kept for the input check.
TEST(Restitution, HertzLiggghtsDamping) {
  for (double e : {0.3, 0.5, 0.8}) {
    const Material m = sphere_material(1e7, 0.3, e, 0.0);
    const double meff = sphere_mass(kRadius) / 2, reff = kRadius / 2, Y = yeff(m);
    double e_at[2];
    int k = 0;
    for (double v0 : {0.1, 1.0}) {
      const double tc = hertz_tc_constant() * hertz_delta_max(meff, reff, Y, v0) / v0;
      e_at[k++] = head_on(NormalLaw::Hertz, kRadius, kRadius, m, v0, tc / 2000).e;
    }
    const double ref = hertz_restitution_rk4(meff, reff, Y, e, 1.0);
    const double tc_wall =
        hertz_tc_constant() * hertz_delta_max(sphere_mass(kRadius), kRadius, Y, 1.0);
    const double e_wall = head_on(NormalLaw::Hertz, kRadius, 0, m, 1.0, tc_wall / 2000).e;
    figure(
        "Restitution Hertz e = %.1f: measured %.6f (v0 = 1 m/s), %.6f (v0 = 0.1 m/s), "
        "on a wall %.6f; RK4 of the same law %.6f; deviation from input %+.2f %%",
        e, e_at[1], e_at[0], e_wall, ref, 100 * (e_at[1] / e - 1));
    EXPECT_NEAR(e_at[1] / ref, 1.0, 0.002) << "e = " << e;
    EXPECT_NEAR(e_at[0] / e_at[1], 1.0, 0.002) << "e = " << e;
    EXPECT_NEAR(e_wall / e_at[1], 1.0, 0.002) << "e = " << e;
    EXPECT_NEAR(e_at[1] / e, 1.0, 0.02) << "e = " << e;
    EXPECT_NEAR(ref / e, 1.0, 1e-4) << "e = " << e;
  }
}

// ---------------------------------------------------------------------------------------------
// A sphere launched without spin on a frictional floor slides, decelerating at μg (within 1 %),
// until its contact point sticks; it then rolls at v0/(1 + I/(m c²)) ≈ 5/7 v0 (c = a − δ/2,
// within 1 %).
TEST(Coulomb, SphereSlidingOnWallDeceleratesAtMuG) {
  const double mu = 0.3, v0 = 0.5;
  Floor f(sphere_material(1e7, 0.3, 0.5, mu), Vec3(0, 0, -kG), 5e-6);
  const double mass = sphere_mass(kRadius);
  f.s.edit().add_fibre({Vec3(0, 0, f.resting_height(kRadius, mass * kG))}, kRadius, f.mat);
  f.s.edit().beads.v[0] = Vec3(v0, 0, 0);
  f.s.set_up();
  const double t_slide = 2.0 / 7.0 * v0 / (mu * kG);
  std::vector<double> t, v;
  while (f.s.scene().time < 2 * t_slide) {
    f.s.step_once();
    if (f.s.scene().time > 0.1 * t_slide && f.s.scene().time < 0.9 * t_slide) {
      t.push_back(f.s.scene().time);
      v.push_back(f.s.scene().beads.v[0].x());
    }
  }
  const double decel = -slope(t, v);
  const double c = kRadius - (kRadius - f.s.scene().beads.x[0].z()) / 2;
  const double inertia = 0.4 * mass * kRadius * kRadius;
  const double v_roll = v0 / (1 + inertia / (mass * c * c));
  const double slip = f.s.scene().beads.v[0].x() - c * f.s.scene().beads.w[0].y();
  figure(
      "Coulomb sphere sliding: deceleration %.6f m/s^2 vs mu g = %.6f (error %+.2e); rolling "
      "speed %.6f m/s vs %.6f (error %+.2e), slip speed %.2e m/s",
      decel, mu * kG, decel / (mu * kG) - 1, f.s.scene().beads.v[0].x(), v_roll,
      f.s.scene().beads.v[0].x() / v_roll - 1, slip);
  EXPECT_NEAR(decel / (mu * kG), 1.0, 0.01);
  EXPECT_NEAR(f.s.scene().beads.v[0].x() / v_roll, 1.0, 0.01);
  EXPECT_LT(std::fabs(slip), 1e-3 * v0);
}

namespace {
// A straight fibre of three bonded beads lying along x on the floor (sphere masses, so every bead
// carries the same load); bending bonds keep it from rolling.
void add_lying_fibre(Floor& f, double normal_g) {
  const double h = f.resting_height(kRadius, sphere_mass(kRadius) * normal_g);
  f.s.edit().add_fibre({Vec3(-2 * kRadius, 0, h), Vec3(0, 0, h), Vec3(2 * kRadius, 0, h)}, kRadius,
                       f.mat, false);
}
Material fibre_material(double mu) {
  Material m = sphere_material(1e7, 0.3, 0.5, mu);
  m.youngs_modulus = 1e8;  // bonds: stiff enough to stay straight, soft enough for a fast test
  m.shear_modulus = 1e8 / 2.6;
  m.bond_damping = 0.5;
  return m;
}
}  // namespace

// A short fibre sliding along its axis cannot roll: its centre of mass decelerates at μg until it
// stops (within 1 %), and it stays stopped.
TEST(Coulomb, FibreSlidingOnWallDeceleratesAtMuG) {
  const double mu = 0.3, v0 = 0.3;
  Floor f(fibre_material(mu), Vec3(0, 0, -kG), 0);
  add_lying_fibre(f, kG);
  for (auto& v : f.s.edit().beads.v) v = Vec3(v0, 0, 0);
  f.s.set_up();
  const double t_stop = v0 / (mu * kG);
  std::vector<double> t, v;
  while (f.s.scene().time < 1.5 * t_stop) {
    f.s.step_once();
    if (f.s.scene().time > 0.1 * t_stop && f.s.scene().time < 0.9 * t_stop) {
      t.push_back(f.s.scene().time);
      v.push_back(f.centre_of_mass_velocity().x());
    }
  }
  const double decel = -slope(t, v);
  const double v_end = f.centre_of_mass_velocity().norm();
  figure(
      "Coulomb fibre (3 beads, dt %.3g s) sliding: deceleration %.6f m/s^2 vs mu g = %.6f "
      "(error %+.2e); speed after stopping %.2e m/s",
      f.s.dt(), decel, mu * kG, decel / (mu * kG) - 1, v_end);
  EXPECT_NEAR(decel / (mu * kG), 1.0, 0.01);
  EXPECT_LT(v_end, 1e-3 * v0);
}

// A fibre on an incline (gravity tilted by θ) sticks when tan θ < μ and slides with
// a = g (sin θ − μ cos θ) (within 1 %) when tan θ > μ.
TEST(Coulomb, FibreOnInclineSticksBelowAndSlidesAboveFrictionAngle) {
  const double mu = 0.4;
  for (double ratio : {0.8, 1.25}) {
    const double th = std::atan(ratio * mu);
    Floor f(fibre_material(mu), kG * Vec3(std::sin(th), 0, -std::cos(th)), 0);
    add_lying_fibre(f, kG * std::cos(th));
    f.s.set_up();
    const double T = 0.1;
    std::vector<double> t, v;
    double x_settled = 0;
    while (f.s.scene().time < T) {
      f.s.step_once();
      if (f.s.scene().time > 0.3 * T) {
        t.push_back(f.s.scene().time);
        v.push_back(f.centre_of_mass_velocity().x());
      }
      if (x_settled == 0 && f.s.scene().time > 0.3 * T) x_settled = f.centre_of_mass().x();
    }
    const double creep = f.centre_of_mass().x() - x_settled;
    const double acc = slope(t, v);
    if (ratio < 1) {
      figure(
          "Coulomb fibre on incline tan(theta) = %.2f mu: sticks, creep over the last %.2f s "
          "%.2e m, speed %.2e m/s",
          ratio, 0.7 * T, creep, f.centre_of_mass_velocity().norm());
      EXPECT_LT(std::fabs(creep), 1e-9) << "tan θ = " << ratio << " μ: must stick";
      EXPECT_LT(f.centre_of_mass_velocity().norm(), 1e-6);
    } else {
      const double a = kG * (std::sin(th) - mu * std::cos(th));
      figure(
          "Coulomb fibre on incline tan(theta) = %.2f mu: slides, a = %.6f m/s^2 vs "
          "g(sin - mu cos) = %.6f (error %+.2e)",
          ratio, acc, a, acc / a - 1);
      EXPECT_NEAR(acc / a, 1.0, 0.01);
    }
  }
}

// A sphere on an incline rolls without slipping, a = g sin θ/(1 + I/(m c²)), when
// tan θ < (1 + m c²/I) μ ≈ 3.5 μ, and slides with a = g (sin θ − μ cos θ) above; within 1 %.
TEST(Coulomb, SphereOnInclineRollsBelowAndSlidesAbove) {
  const double mu = 0.2;
  for (double tan_th : {0.5, 1.0}) {
    const double th = std::atan(tan_th);
    Floor f(sphere_material(1e7, 0.3, 0.5, mu), kG * Vec3(std::sin(th), 0, -std::cos(th)), 5e-6);
    const double mass = sphere_mass(kRadius);
    f.s.edit().add_fibre({Vec3(0, 0, f.resting_height(kRadius, mass * kG * std::cos(th)))}, kRadius,
                         f.mat);
    f.s.set_up();
    const double T = 0.05;
    std::vector<double> t, v;
    while (f.s.scene().time < T) {
      f.s.step_once();
      if (f.s.scene().time > 0.2 * T) {
        t.push_back(f.s.scene().time);
        v.push_back(f.s.scene().beads.v[0].x());
      }
    }
    const double acc = slope(t, v);
    const double c = kRadius - (kRadius - f.s.scene().beads.x[0].z()) / 2;
    const double inertia = 0.4 * mass * kRadius * kRadius;
    const bool rolls = tan_th < (1 + mass * c * c / inertia) * mu;
    const double a = rolls ? kG * std::sin(th) / (1 + inertia / (mass * c * c))
                           : kG * (std::sin(th) - mu * std::cos(th));
    figure(
        "Coulomb sphere on incline tan(theta) = %.2f (mu = %.2f): %s, a = %.6f m/s^2 vs %.6f "
        "(error %+.2e)",
        tan_th, mu, rolls ? "rolls" : "slides", acc, a, acc / a - 1);
    EXPECT_NEAR(acc / a, 1.0, 0.01) << "tan θ = " << tan_th;
    EXPECT_EQ(rolls, tan_th < 0.7);
  }
}

// ---------------------------------------------------------------------------------------------
// Oblique impact on a wall in gross sliding against rigid-body impulse theory with Coulomb
// friction (Brach 1991; Stronge 2000, §5): a sphere of radius a without spin meets the wall at
// normal speed v_n and tangential speed v_t > 7/2 μ(1+e) v_n, so its contact point slides
// throughout and the tangential impulse is μ times the normal one:
//   v_n' = e v_n,   v_t' = v_t − μ(1+e) v_n,   ω' = 5/2 μ(1+e) v_n / a.
namespace {
struct Oblique {
  double vn = 0, vt = 0, w = 0;  // after the impact: rebound speed, tangential speed, spin
  double tensile_impulse = 0;    // ∫ max(−F_n, 0) dt [N s]
  int contact_steps = 0, tensile_steps = 0;
  int tensile_with_friction = 0;  // steps with F_n ≤ 0 and a tangential force
  int below_cap = 0;              // steps with F_n > 0 and |F_t| < μ F_n (1 − 1e-9): not sliding
  double worst_cap = 0;           // max |F_t| / (μ F_n) over the steps with F_n > 0
};
Oblique oblique_impact(TangentialLaw law, double mu, double e, double vn, double vt) {
  // E = 1 GPa at v_n = 0.5 m/s: δ_max/a = 0.7 %, so the lever arm a − δ/2 is a within 0.4 %.
  Floor f(sphere_material(1e9, 0.3, e, mu), Vec3::Zero(), 0);
  f.s.edit_contact().tangential = law;
  const Material& m = f.s.scene().materials[f.mat];
  const double meff = sphere_mass(kRadius);
  const double tc = hertz_tc_constant() * hertz_delta_max(meff, kRadius, yeff(m), vn) / vn;
  const double dt = tc / 2000;
  f.s.edit_integration().dt = dt;
  f.s.edit().add_fibre({Vec3(0, 0, kRadius + 2 * vn * dt + 1e-4 * kRadius)}, kRadius, f.mat);
  f.s.edit().beads.v[0] = Vec3(vt, 0, -vn);
  f.s.set_up();
  Oblique out;
  bool touched = false;
  for (int64_t n = 0; n < 10'000'000; ++n) {
    f.s.step_once();
    const bool touching = f.s.scene().beads.x[0].z() < kRadius;
    if (touching) {
      touched = true;
      ++out.contact_steps;
      // No gravity: the force on the sphere is the wall's (normal +z).
      const Vec3 F = f.s.scene().beads.f[0];
      const double Ft = std::hypot(F.x(), F.y());
      if (F.z() <= 0) {
        ++out.tensile_steps;
        out.tensile_with_friction += Ft > 0;
        out.tensile_impulse -= F.z() * dt;
      } else {
        out.worst_cap = std::max(out.worst_cap, Ft / (mu * F.z()));
        out.below_cap += Ft < mu * F.z() * (1 - 1e-9);
      }
    } else if (touched) {
      f.s.step_once();  // free flight from here on
      out.vn = f.s.scene().beads.v[0].z();
      out.vt = f.s.scene().beads.v[0].x();
      out.w = f.s.scene().beads.w[0].y();
      return out;
    }
  }
  ADD_FAILURE() << "the sphere never left the wall";
  return out;
}
}  // namespace

// Hertz, E = 1 GPa, ν = 0.3, v_n = 0.5 m/s, v_t = 2 × 7/2 μ(1+e) v_n (slides throughout), over
// μ = 0.1, 0.3, 0.5 and e = 0.5, 0.7, 0.9, with the default law (spring and dashpot capped
// together at μ max(F_n, 0)). The damped Hertz force turns tensile before the sphere leaves, and
// gives no friction then, so the friction impulse is μ J₊, J₊ = m(v_n' + v_n) + J₋ the impulse of
// the compressive part, J₋ the tensile impulse (3.4 % of m(1+e)v_n at e = 0.5, 1.1 % at 0.7,
// 0.1 % at 0.9). Tolerances:
//  - ω' within 0.5 % of 5/2 μ J₊/(m a), and v_t − v_t' within 0.1 % of μ J₊/m: the cap holds on
//    every compressive step; what is left is the lever arm a − δ/2 (ω' only, ≤ δ_max/2a = 0.4 %);
//  - ω' and v_t − v_t' within 4 % of rigid-body theory: the tensile impulse (≤ 3.4 %) less the
//    lever arm;
//  - v_n' within 0.5 % of e v_n (the restitution of the damped Hertz law, Restitution.*).
// LIGGGHTS 3.8's law (spring alone capped at μ|F_n|, dashpot on top at the full slip velocity,
// friction also under tension) gives up to 17 % more spin here, and fails both.
TEST(Coulomb, ObliqueImpactInGrossSlidingMatchesImpulseTheory) {
  const double vn = 0.5, mass = sphere_mass(kRadius);
  double worst = 0, worst_old = 0, worst_pos = 0, worst_old_pos = 0;
  for (double mu : {0.1, 0.3, 0.5})
    for (double e : {0.5, 0.7, 0.9}) {
      const double dv = mu * (1 + e) * vn;  // the rigid-body tangential velocity change
      const double vt = 2 * 3.5 * dv;
      const double w_rigid = 2.5 * dv / kRadius;
      const Oblique got = oblique_impact(TangentialLaw::Luding, mu, e, vn, vt);
      const Oblique old = oblique_impact(TangentialLaw::Liggghts, mu, e, vn, vt);
      // μ J₊ / m, the friction impulse per mass of a contact that slides while it is compressive.
      auto dv_pos = [&](const Oblique& o) { return mu * ((o.vn + vn) + o.tensile_impulse / mass); };
      const double err = got.w / w_rigid - 1, err_old = old.w / w_rigid - 1;
      const double err_pos = got.w / (2.5 * dv_pos(got) / kRadius) - 1;
      const double err_old_pos = old.w / (2.5 * dv_pos(old) / kRadius) - 1;
      const double err_vt = (vt - got.vt) / dv - 1, err_vt_pos = (vt - got.vt) / dv_pos(got) - 1;
      figure(
          "Coulomb oblique impact mu = %.1f, e = %.1f: spin %.4f rad/s vs rigid 5/2 mu(1+e)vn/a "
          "= %.4f: error %+.2f %% (liggghts law %+.2f %%); vs 5/2 mu J+/(m a): %+.2f %% "
          "(liggghts %+.2f %%); tensile impulse %.2f %% of m(1+e)vn",
          mu, e, got.w, w_rigid, 100 * err, 100 * err_old, 100 * err_pos, 100 * err_old_pos,
          100 * got.tensile_impulse / (mass * (1 + e) * vn));
      figure(
          "Coulomb oblique impact mu = %.1f, e = %.1f: vt - vt' error %+.2f %% vs rigid, "
          "%+.2e vs mu J+/m; vn'/(e vn) - 1 = %+.2e; %d contact steps, %d tensile, %d below "
          "the cap (liggghts law %d), max |F_t|/(mu F_n) %.12f",
          mu, e, 100 * err_vt, err_vt_pos, got.vn / (e * vn) - 1, got.contact_steps,
          got.tensile_steps, got.below_cap, old.below_cap, got.worst_cap);
      const std::string at = "mu = " + std::to_string(mu) + ", e = " + std::to_string(e);
      EXPECT_NEAR(err_pos, 0, 0.005) << at;
      EXPECT_NEAR(err_vt_pos, 0, 1e-9) << at;
      EXPECT_NEAR(err, 0, 0.04) << at;
      EXPECT_NEAR(err_vt, 0, 0.04) << at;
      EXPECT_NEAR(got.vn / (e * vn), 1.0, 0.005) << at;
      EXPECT_EQ(got.below_cap, 0) << at << ": the contact must slide while it is compressive";
      EXPECT_LE(got.worst_cap, 1 + 1e-12) << at;
      EXPECT_GT(got.vt - kRadius * got.w, 0) << at << ": the contact point must still slide";
      worst = std::max(worst, std::fabs(err));
      worst_old = std::max(worst_old, std::fabs(err_old));
      worst_pos = std::max(worst_pos, std::fabs(err_pos));
      worst_old_pos = std::max(worst_old_pos, std::fabs(err_old_pos));
    }
  figure(
      "Coulomb oblique impact: worst spin error vs rigid theory %.2f %% (liggghts law %.2f %%), "
      "vs 5/2 mu J+/(m a) %.2f %% (liggghts law %.2f %%)",
      100 * worst, 100 * worst_old, 100 * worst_pos, 100 * worst_old_pos);
  EXPECT_GT(worst_old, 0.04) << "the test must tell the two laws apart";
  EXPECT_GT(worst_old_pos, 0.005) << "the test must tell the two laws apart";
}

// The tangential force never exceeds μ F_n, spring and dashpot together, and is zero while the
// damped normal force is tensile (F_n ≤ 0, at the end of a damped Hertz contact): checked on
// every contact step of an oblique impact in gross sliding (μ = 0.3, e = 0.3, whose damping makes
// the tensile phase long): |F_t| ≤ μ F_n (1 + 1e-12), and F_t = 0 exactly when F_n ≤ 0. LIGGGHTS'
// law is shown breaking both.
TEST(Coulomb, NoTangentialForceWhileTheNormalForceIsTensile) {
  const double mu = 0.3, e = 0.3, vn = 0.5, vt = 2 * 3.5 * mu * (1 + e) * vn;
  const Oblique got = oblique_impact(TangentialLaw::Luding, mu, e, vn, vt);
  const Oblique old = oblique_impact(TangentialLaw::Liggghts, mu, e, vn, vt);
  figure(
      "Coulomb tensile contact (mu = %.1f, e = %.1f): %d of %d contact steps tensile, %d of "
      "them with a tangential force (liggghts law: %d of %d); max |F_t|/(mu F_n) %.12f "
      "(liggghts law %.4f)",
      mu, e, got.tensile_steps, got.contact_steps, got.tensile_with_friction,
      old.tensile_with_friction, old.tensile_steps, got.worst_cap, old.worst_cap);
  ASSERT_GT(got.tensile_steps, 10) << "the damped contact must turn tensile before it ends";
  EXPECT_EQ(got.tensile_with_friction, 0);
  EXPECT_LE(got.worst_cap, 1 + 1e-12);
  EXPECT_GT(old.tensile_with_friction, 0);
  EXPECT_GT(old.worst_cap, 1.01);
}

// ---------------------------------------------------------------------------------------------
// Linear contact k_n = π E_t a*/2 (a* = 2R*, the ESyS-Particle form; a* = a for equal beads):
// a bead pressed by a known force F on a held bead comes to rest at the overlap F/k_n (within
// 0.5 %), for equal and unequal radii.
TEST(LinearContact, StaticOverlapEqualsLoadOverStiffness) {
  struct Case {
    double a0, a1;
  };
  for (const Case c : {Case{kRadius, kRadius}, Case{kRadius, 0.5 * kRadius}}) {
    System s;
    Material m = sphere_material(1e7, 0.3, 0.3, 0.0);
    const int mat = s.edit().add_material(m);
    s.edit_contact().normal = NormalLaw::Linear;
    s.edit_contact().friction = false;
    s.edit_integration().scheme = Scheme::VelocityVerlet;
    s.edit_integration().global_damping = 2000;
    s.edit().domain.lo = Vec3(-5, -5, -5) * kRadius;
    s.edit().domain.hi = Vec3(5, 5, 5) * kRadius;
    s.edit().add_fibre({Vec3(0, 0, 0)}, c.a0, mat);
    s.edit().add_fibre({Vec3(c.a0 + c.a1, 0, 0)}, c.a1, mat);
    s.edit().beads.make_kinematic(0);
    const double F = 1e-2;  // [N], pushing bead 1 towards bead 0
    s.push_force_hook({[F](const HookStep& h) { h.scene.beads.f[1].x() -= F; }});
    s.set_up();
    s.run(200000);
    const double a_star = 2 * c.a0 * c.a1 / (c.a0 + c.a1);
    const double kn = kPi * m.transverse_modulus * a_star / 2;
    const double overlap = c.a0 + c.a1 - (s.scene().beads.x[1] - s.scene().beads.x[0]).norm();
    figure(
        "Linear contact a0 = %.2g m, a1 = %.2g m: static overlap %.6e m vs F/k_n = %.6e "
        "(k_n = %.6e N/m, error %+.2e)",
        c.a0, c.a1, overlap, F / kn, kn, overlap * kn / F - 1);
    EXPECT_NEAR(overlap * kn / F, 1.0, 0.005);
  }
}

// ---------------------------------------------------------------------------------------------
// force = −∇energy for the normal contact laws (no friction, no damping): random overlapping
// beads and a wall, analytic force against a central difference of the contact energy
// (contact_normal + wall), relative to the largest force, tolerance 1e-5.
TEST(ContactGradient, ForceIsMinusGradientOfEnergy) {
  for (NormalLaw law : {NormalLaw::Hertz, NormalLaw::Linear}) {
    System s;
    const int mat = s.edit().add_material(sphere_material(1e7, 0.3, 1.0, 0.0));
    s.edit_contact().normal = law;
    s.edit_contact().friction = false;
    s.edit_integration().dt = 1e-8;
    s.edit().domain.lo = Vec3(-1, -1, -1) * 1e-2;
    s.edit().domain.hi = Vec3(1, 1, 1) * 1e-2;
    std::mt19937 rng(20240611);
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 40; ++k) {
      const double a = kRadius * (0.7 + 0.6 * u(rng));
      s.edit().add_fibre({Vec3(6e-3 * u(rng), 6e-3 * u(rng), 0.8 * kRadius + 4e-3 * u(rng))}, a,
                         mat);
    }
    PlaneWall w;
    w.material = mat;
    w.normal = Vec3(0.05, -0.05, 1).normalized();
    s.edit().walls.push_back(w);
    s.set_up();
    s.compute_forces();
    const std::vector<Vec3> force = s.scene().beads.f;
    double fmax = 0;
    for (const Vec3& f : force) fmax = std::max(fmax, f.norm());
    int contacts = 0;
    for (size_t n = 0; n < s.neighbors().size(); ++n)
      if ((s.scene().beads.x[s.neighbors().i[n]] - s.scene().beads.x[s.neighbors().j[n]]).norm() <
          s.scene().beads.radius[s.neighbors().i[n]] + s.scene().beads.radius[s.neighbors().j[n]])
        ++contacts;
    ASSERT_GT(contacts, 10);
    ASSERT_GT(fmax, 0);
    const double h = 1e-9;
    auto energy = [&] {
      const Energies E = s.energies();
      return E.contact_normal + E.wall;
    };
    double worst = 0;
    for (size_t i = 0; i < s.scene().beads.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const double x0 = s.scene().beads.x[i][k];
        s.drive().beads.x[i][k] = x0 + h;
        const double up = energy();
        s.drive().beads.x[i][k] = x0 - h;
        const double down = energy();
        s.drive().beads.x[i][k] = x0;
        const double fd = -(up - down) / (2 * h);
        worst = std::max(worst, std::fabs(fd - force[i][k]) / fmax);
      }
    figure("Contact gradient %s: %d bead contacts + wall, max |F - (-dU/dx)| / max|F| = %.2e",
           law == NormalLaw::Hertz ? "Hertz" : "linear", contacts, worst);
    EXPECT_LT(worst, 1e-5);
  }
}

// ---------------------------------------------------------------------------------------------
// The tangential history of every contact survives the periodic spatial sort of the beads: a
// frictional settling bed (150 spheres falling on a wall, periodic in x and y) sorted every 100
// steps follows the unsorted run; positions after 2000 steps equal within 1e-9 of a radius (the
// sort changes only the order in which forces are summed). Before the fix this differed by
// ~1e-2 radii: the history was handed to the wrong pairs after the permutation, and without its
// sign when a pair's (i, j) order flipped.
TEST(ContactHistory, SurvivesSpatialSorting) {
  auto bed = [](int sort_every) {
    System s;
    const int mat = s.edit().add_material(sphere_material(5e6, 0.45, 0.3, 0.5));
    s.edit_contact().normal = NormalLaw::Hertz;
    s.edit_contact().friction = true;
    s.edit_integration().scheme = Scheme::VelocityVerlet;
    s.edit_integration().dt = 2e-5;
    s.edit_integration().sort_every = sort_every;
    s.edit().gravity = Vec3(0, 0, -kG);
    s.edit().domain.lo = Vec3(0, 0, 0);
    s.edit().domain.hi = Vec3(12.5e-3, 12.5e-3, 30e-3);
    s.edit().domain.periodic[0] = s.edit().domain.periodic[1] = true;
    std::mt19937_64 rng(10007);
    std::uniform_real_distribution<double> jitter(-0.1e-3, 0.1e-3);
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i)
          s.edit().add_fibre({Vec3((i + 0.5) * 2.5e-3 + jitter(rng),
                                   (j + 0.5) * 2.5e-3 + jitter(rng), 1.25e-3 + k * 2.5e-3)},
                             kRadius, mat);
    PlaneWall w;
    w.material = mat;
    s.edit().walls.push_back(w);
    s.set_up();
    s.run(2000);
    std::vector<Vec3> x(s.scene().beads.size());
    for (size_t k = 0; k < s.scene().beads.size(); ++k)
      x[s.scene().beads.gid[k]] = s.scene().beads.x[k];
    return std::make_pair(x, s.scene().book.last_sort_step);
  };
  const auto [unsorted, never] = bed(0);
  const auto [sorted, last_sort] = bed(100);
  ASSERT_EQ(never, 0);
  ASSERT_GT(last_sort, 1000) << "the beads must have been sorted during the run";
  double err = 0;
  for (size_t k = 0; k < sorted.size(); ++k) err = std::max(err, (sorted[k] - unsorted[k]).norm());
  figure(
      "Contact history across spatial sorting: max position difference after 2000 steps "
      "%.2e radii (sorted every 100 steps vs never)",
      err / kRadius);
  EXPECT_LT(err / kRadius, 1e-9);
}
