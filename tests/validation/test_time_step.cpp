// Critical time step: the estimate (Gershgorin bound, dt_c = 2/ω_max) against the step at which
// an undamped scene actually blows up, found by bisection; and the stability monitor's error.
#include "fibredem/integrate/system.hpp"
#include <gtest/gtest.h>
#include <random>

using namespace fibredem;

namespace {

// A free chain of beads (bonds only), every mode excited by random velocities.
System chain(double transverse_modulus, bool contacts) {
  System s;
  Material m;
  m.youngs_modulus = 30e9;
  m.shear_modulus = 11.5e9;
  m.transverse_modulus = transverse_modulus;
  m.restitution = 1.0;
  m.friction = 0;
  s.edit().add_material(m);
  const double a = 10e-6;
  if (contacts) {
    // A loose sphere squeezed between two walls (linear contact law), oscillating.
    s.edit().add_fibre({Vec3(0, 0, 0)}, a, 0);
    s.edit().beads.v[0] = Vec3(0, 0, 0.01);
    PlaneWall floor, ceiling;
    floor.point = Vec3(0, 0, -0.99 * a);
    ceiling.point = Vec3(0, 0, 0.99 * a);
    ceiling.normal = -Vec3::UnitZ();
    s.edit().walls = {floor, ceiling};
    s.edit_contact().normal = NormalLaw::Linear;
  } else {
    std::vector<Vec3> c;
    for (int k = 0; k < 10; ++k) c.emplace_back(2 * a * k, 0, 0);
    s.edit().add_fibre(c, a, 0);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (size_t k = 0; k < s.scene().beads.size(); ++k) {
      s.edit().beads.v[k] = 1e-3 * Vec3(u(rng), u(rng), u(rng));
      s.edit().beads.w[k] = 1e2 * Vec3(u(rng), u(rng), u(rng));
    }
    s.edit_contact().normal = NormalLaw::None;
  }
  s.edit().domain.lo = Vec3::Constant(-1e-3);
  s.edit().domain.hi = Vec3::Constant(1e-3);
  s.set_check_every(0);
  return s;
}

bool blows_up(System s, double dt) {
  s.edit_integration().dt = 0;
  s.set_up();
  s.set_dt(dt);
  const double E0 = s.energies().total();
  for (int block = 0; block < 40; ++block) {
    s.run(500);
    const double E = s.energies().total();
    if (!std::isfinite(E) || E > 10 * E0) return true;
  }
  return false;
}

double measured_critical(const System& s, double estimate) {
  double lo = 0.5 * estimate, hi = 8 * estimate;
  if (blows_up(s, lo)) return lo;
  for (int it = 0; it < 14; ++it) {
    const double mid = std::sqrt(lo * hi);
    (blows_up(s, mid) ? hi : lo) = mid;
  }
  return lo;
}

}  // namespace

// The estimate is conservative (≤ the measured step) and not wasteful (≥ 1/3 of it), for a bond
// chain and for linear contacts of E_t = 1, 10 and 100 GPa.
TEST(TimeStep, EstimateBoundsTheMeasuredCriticalStep) {
  struct Case {
    const char* name;
    double Et;
    bool contacts;
  };
  for (const Case c :
       {Case{"bond chain", 30e9, false}, Case{"contact Et=1GPa", 1e9, true},
        Case{"contact Et=10GPa", 10e9, true}, Case{"contact Et=100GPa", 100e9, true}}) {
    System s = chain(c.Et, c.contacts);
    const double estimate = s.estimate_time_step().dt_critical;
    const double measured = measured_critical(s, estimate);
    RecordProperty(std::string(c.name) + " measured/estimate", std::to_string(measured / estimate));
    EXPECT_LE(estimate, measured * 1.001) << c.name;
    EXPECT_GE(estimate, measured / 3) << c.name;
  }
}

TEST(TimeStep, TooLargeStepIsRefusedAtStart) {
  System s = chain(30e9, false);
  const double dtc = s.estimate_time_step().dt_critical;
  s.edit_integration().dt = 2 * dtc;
  try {
    s.set_up();
    FAIL() << "a step above the critical one was accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("exceeds the critical step"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bond"), std::string::npos) << msg;
  }
}

// A run forced past its stable step stops with a clear error before NaN appears.
TEST(TimeStep, InstabilityStopsWithAClearError) {
  System s = chain(30e9, false);
  s.set_up();
  s.set_dt(20 * s.dt());  // bypass the start check
  s.set_check_every(10);
  try {
    s.run(100000);
    FAIL() << "the unstable run did not stop";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unstable at step"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bead"), std::string::npos) << msg;
    EXPECT_NE(msg.find("a safe step is"), std::string::npos) << msg;
  }
  for (const Vec3& x : s.scene().beads.x) EXPECT_TRUE(x.allFinite());
}
