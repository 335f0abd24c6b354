// Work–precision sweeps (docs/accuracy.md; not a ctest): error against CPU time over the time
// step, integrator, damping and mass scaling for three validation problems:
//   static  — cantilever tip load against Timoshenko, δ = PL³/3EI + PL/κGA (test_beam.cpp);
//   freq    — first bending period, ω₁ = (β₁L)² sqrt(EI/ρAL⁴), β₁L = 1.8751 (test_beam.cpp);
//   hertz   — undamped sphere-on-wall Hertz impact, peak overlap δ_max = (15mv²/16Y*√R)^{2/5}
//             (Johnson 1985, §11.4; test_contact.cpp).
// Prints CSV on stdout: "run" rows (one per setting: CPU time and final error, and for the
// static problem the CPU time to reach and stay within 1 % and 0.1 %) and, for the static
// problem, "trace" rows (error against CPU time during the relaxation).
// Usage: work_precision > results.csv; tests/benchmarks/work_precision_plot.py results.csv
#include "../validation/beam_fixture.hpp"
#include <cstdio>
#include <limits>
#include <ctime>
#include <string>

using namespace fibredem;
using fibredem::testing::Beam;
using fibredem::testing::make_cantilever;

namespace {

double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

const char* scheme_name(Scheme s) { return s == Scheme::SymplecticEuler ? "euler" : "verlet"; }

// One setting of the sweep. Viscous damping α is given as a multiple of the first bending
// frequency of the (mass-scaled) beam, so that its damping ratio ζ = α/2ω₁ does not depend on
// the mass scale; local damping is dimensionless.
struct Setting {
  Scheme scheme = Scheme::SymplecticEuler;
  double safety = 0.25;
  std::string damping = "none";  // none, viscous, local
  double level = 0;              // α/ω₁ (viscous) or α_l (local)
  double mass_scale = 1;
  int bonds = 20;
};

void configure(Beam& b, const Setting& c) {
  b.s.edit_integration().scheme = c.scheme;
  b.s.edit_integration().safety = c.safety;
  b.s.set_check_every(0);
  b.s.edit().scale_mass(c.mass_scale);
  const double omega1 = fibredem::testing::first_bending_frequency(b) / std::sqrt(c.mass_scale);
  b.s.edit_integration().global_damping = c.damping == "viscous" ? c.level * omega1 : 0;
  b.s.edit_integration().local_damping = c.damping == "local" ? c.level : 0;
  b.s.set_up();
}

// t1, t01: CPU time to reach and stay within 1 % and 0.1 % (static problem; else 0).
void print_run(const char* problem, const Setting& c, double dt, double cpu, double err,
               double t1 = 0, double t01 = 0) {
  std::printf("run,%s,%s,%g,%s,%g,%g,%d,%.6g,%.6g,%.6g,%.6g,%.6g\n", problem, scheme_name(c.scheme),
              c.safety, c.damping.c_str(), c.level, c.mass_scale, c.bonds, dt, cpu, err, t1, t01);
}

// Tip load P = 1 µN relaxed from straight; the error |δ/δ_T − 1| every 200 steps until the
// largest bead speed is below 1e-10 m/s or 1 ms (× sqrt(mass scale)) of simulated time passed.
void static_deflection(const Setting& c, int id) {
  Beam b = make_cantilever(c.bonds);
  const double P = 1e-6;
  const int tip = b.tip;
  b.s.push_force_hook({[tip, P](const HookStep& h) { h.scene.beads.f[tip].z() -= P; }});
  configure(b, c);
  const double exact = P * std::pow(b.L, 3) / (3 * b.E * b.I()) + P * b.L / (b.kappa * b.G * b.A());
  double t_above[2] = {0, 0}, err = 1, cpu = 0;  // last CPU time with error above 1 %, 0.1 %
  const double start = cpu_seconds(), t_end = 1e-3 * std::sqrt(c.mass_scale);
  while (b.s.scene().time < t_end) {
    b.s.run(200);
    cpu = cpu_seconds() - start;
    err = std::fabs(-b.s.scene().beads.x[tip].z() / exact - 1);
    if (err > 1e-2) t_above[0] = cpu;
    if (err > 1e-3) t_above[1] = cpu;
    std::printf("trace,%d,%.6g,%.6g\n", id, cpu, err);
    double vmax = 0;
    for (const Vec3& v : b.s.scene().beads.v) vmax = std::max(vmax, v.norm());
    if (vmax < 1e-10) break;
  }
  const double inf = std::numeric_limits<double>::infinity();
  print_run("static", c, b.s.dt(), cpu, err, err <= 1e-2 ? t_above[0] : inf,
            err <= 1e-3 ? t_above[1] : inf);
}

// Released from the static shape under the tip load, timed over six periods by the upward zero
// crossings of the tip (linearly interpolated); the error is |T/T₁ − 1|.
void bending_frequency(const Setting& c, const std::vector<Vec3>& x0, const std::vector<Quat>& q0) {
  Beam b = make_cantilever(c.bonds);
  b.s.edit().beads.x = x0;
  b.s.edit().beads.q = q0;
  configure(b, c);
  const double period = 2 * kPi / fibredem::testing::first_bending_frequency(b);  // unscaled
  const double start = cpu_seconds();
  std::vector<double> up;
  double prev = b.s.scene().beads.x[b.tip].z(), prev_t = 0;
  while (b.s.scene().time < 6.2 * period * std::sqrt(c.mass_scale)) {
    b.s.step_once();
    const double z = b.s.scene().beads.x[b.tip].z();
    if (prev < 0 && z >= 0)
      up.push_back(prev_t + (b.s.scene().time - prev_t) * (-prev) / (z - prev));
    prev = z;
    prev_t = b.s.scene().time;
  }
  const double cpu = cpu_seconds() - start;
  const double measured = up.size() > 1 ? (up.back() - up.front()) / (up.size() - 1) : 0;
  print_run("freq", c, b.s.dt(), cpu, std::fabs(measured / period - 1));
}

// A 1 mm sphere (ρ = 2500 kg/m³, E = 10 MPa, ν = 0.3, e = 1) hits a wall of its material at
// 1 m/s (Y* = E/2(1−ν²), R* = a, m* = m) with dt = t_c / steps_per_contact; t_c = 2.9432 δ_max/v.
// The "safety" column holds dt over the critical (Rayleigh) step; 50 impacts per CPU time.
void hertz_impact(Scheme scheme, double steps_per_contact) {
  const double a = 1e-3, rho = 2500, E = 1e7, nu = 0.3, v0 = 1;
  const double m = 4.0 / 3.0 * kPi * a * a * a * rho, Y = E / (2 * (1 - nu * nu));
  const double dmax = std::pow(15 * m * v0 * v0 / (16 * Y * std::sqrt(a)), 0.4);
  const double tc = 2 * 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) * dmax / v0;
  Setting c;
  c.scheme = scheme;
  c.bonds = 0;
  double peak = 0, cpu = 0, dt = tc / steps_per_contact, dt_auto = 0;
  for (int rep = 0; rep < 50; ++rep) {
    System s;
    Material mat;
    mat.density = rho;
    mat.youngs_modulus = mat.transverse_modulus = E;
    mat.poisson_ratio = nu;
    mat.shear_modulus = E / (2 * (1 + nu));
    mat.restitution = 1;
    s.edit().add_material(mat);
    s.edit_contact().normal = NormalLaw::Hertz;
    s.edit_contact().friction = false;
    s.edit().domain.lo = Vec3::Constant(-4 * a);
    s.edit().domain.hi = Vec3::Constant(4 * a);
    s.edit().add_fibre({Vec3(0, 0, a + v0 * dt)}, a, 0);  // touches after one step
    s.edit().beads.v[0] = Vec3(0, 0, -v0);
    s.edit().walls.emplace_back();
    s.edit_integration().scheme = scheme;
    s.set_check_every(0);
    s.set_up();
    dt_auto = s.dt();
    s.edit_integration().dt = dt;
    const double start = cpu_seconds();
    peak = 0;
    while (s.scene().beads.v[0].z() < 0 || s.scene().beads.x[0].z() < a) {
      s.step_once();
      peak = std::max(peak, a - s.scene().beads.x[0].z());
    }
    cpu += cpu_seconds() - start;
  }
  c.safety = dt / dt_auto * 0.25;
  print_run("hertz", c, dt, cpu / 50, std::fabs(peak / dmax - 1));
}

}  // namespace

int main() {
  std::printf(
      "kind,problem,scheme,safety,damping,level,mass_scale,bonds,dt,cpu_s,error,"
      "cpu_to_1pct,cpu_to_0.1pct\n");  // "safety": dt / critical step
  std::printf("trace,id,cpu_s,error\n");
  int id = 0;
  for (int bonds : {20, 40})
    for (Scheme scheme : {Scheme::SymplecticEuler, Scheme::VelocityVerlet})
      for (double safety : {0.25, 0.5, 0.9})
        for (double f : {1.0, 100.0})
          for (const auto& [kind, level] :
               std::vector<std::pair<std::string, double>>{{"viscous", 0.5},
                                                           {"viscous", 1},
                                                           {"viscous", 2},
                                                           {"viscous", 4},
                                                           {"local", 0.2},
                                                           {"local", 0.5},
                                                           {"local", 0.8}}) {
            if (bonds == 40 && (f != 1 || scheme != Scheme::SymplecticEuler)) continue;
            Setting c{scheme, safety, kind, level, f, bonds};
            static_deflection(c, id++);
          }
  for (int bonds : {20, 40}) {
    // The static shape under the tip load, as the release state of the frequency runs.
    Beam pre = make_cantilever(bonds);
    const int tip = pre.tip;
    pre.s.push_force_hook({[tip](const HookStep& h) { h.scene.beads.f[tip].z() -= 1e-6; }});
    configure(pre, Setting{Scheme::SymplecticEuler, 0.25, "viscous", 1.5, 1, bonds});
    fibredem::testing::relax(pre.s, 1e-10, 2000000);
    for (Scheme scheme : {Scheme::SymplecticEuler, Scheme::VelocityVerlet})
      for (double safety : {0.1, 0.25, 0.5, 0.9})
        for (const auto& [kind, level] : std::vector<std::pair<std::string, double>>{
                 {"none", 0}, {"viscous", 0.1}, {"local", 0.01}})
          bending_frequency(Setting{scheme, safety, kind, level, 1, bonds}, pre.s.scene().beads.x,
                            pre.s.scene().beads.q);
    bending_frequency(Setting{Scheme::SymplecticEuler, 0.25, "none", 0, 4, bonds},
                      pre.s.scene().beads.x, pre.s.scene().beads.q);
  }
  for (Scheme scheme : {Scheme::SymplecticEuler, Scheme::VelocityVerlet})
    for (double n : {5, 10, 20, 50, 100, 200, 500, 1000, 2000}) hertz_impact(scheme, n);
}
