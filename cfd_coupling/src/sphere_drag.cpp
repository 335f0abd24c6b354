// Sphere drag laws; equations (S1)-(S8) and references in docs/coupling.md, "Drag laws".
#include "fibrecfd/sphere_drag.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fibrecfd {
namespace {

constexpr double kPi = 3.14159265358979323846;

void check_inputs(const char* law, double a, const Vec3& w, double rho, double mu, double eps) {
  auto fail = [law](const std::string& what) {
    throw std::invalid_argument(std::string(law) + " drag: " + what);
  };
  if (!(a > 0.0) || !std::isfinite(a)) fail("radius must be > 0, got " + std::to_string(a));
  if (!(rho > 0.0) || !std::isfinite(rho)) fail("density must be > 0, got " + std::to_string(rho));
  if (!(mu > 0.0) || !std::isfinite(mu)) fail("viscosity must be > 0, got " + std::to_string(mu));
  if (!(eps > 0.0 && eps <= 1.0))
    fail("void fraction must lie in (0, 1], got " + std::to_string(eps));
  if (!w.allFinite()) fail("relative velocity is not finite");
}

SphereDrag make(double beta, const Vec3& w, double re) { return {beta * w, beta, re}; }

}  // namespace

const std::vector<SphereDragEntry>& sphere_drag_laws() {
  static const std::vector<SphereDragEntry> all = {
      {SphereDragLaw::SchillerNaumann, "SchillerNaumann", "dilute", false, schiller_naumann_drag},
      {SphereDragLaw::DiFelice, "DiFelice", "dense, at the local void fraction", true,
       di_felice_drag},
      {SphereDragLaw::KochHill, "KochHill", "dense, at the local void fraction", true,
       koch_hill_drag},
      {SphereDragLaw::Stokes, "Stokes", "creeping flow", false, stokes_drag}};
  return all;
}

const SphereDragEntry& sphere_drag_law(SphereDragLaw law) {
  for (const SphereDragEntry& e : sphere_drag_laws())
    if (e.law == law) return e;
  throw std::invalid_argument("sphere drag: unknown law");
}

std::string_view name(SphereDragLaw law) { return sphere_drag_law(law).name; }

SphereDragLaw sphere_drag_law_from_name(std::string_view n) {
  std::string valid;
  for (const SphereDragEntry& e : sphere_drag_laws()) {
    if (n == e.name) return e.law;
    valid += (valid.empty() ? "" : ", ") + e.name;
  }
  throw std::invalid_argument("unknown sphere drag law '" + std::string(n) + "'; valid: " + valid);
}

double schiller_naumann_cd(double re) {
  // (S2) Schiller & Naumann (1935). The jump at Re = 1000 is 0.39 %.
  return re < 1000.0 ? 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44;
}

double dallavalle_cd(double re) {
  const double s = 0.63 + 4.8 / std::sqrt(re);  // (S3) Dallavalle's Cd0, as in Di Felice (1994)
  return s * s;
}

double di_felice_chi(double re) {
  if (re == 0.0) return 3.7;  // limit of the expression below as log10 Re -> -inf
  const double x = 1.5 - std::log10(re);
  return 3.7 - 0.65 * std::exp(-0.5 * x * x);  // (S4) Di Felice (1994)
}

double koch_hill_f0(double phi) {
  // (S7) Koch & Hill (2001); phi ln phi -> 0 as phi -> 0 (exact limit).
  if (phi < 0.4) {
    const double phi_log_phi = phi > 0.0 ? phi * std::log(phi) : 0.0;
    return (1.0 + 3.0 * std::sqrt(phi / 2.0) + 135.0 / 64.0 * phi_log_phi + 16.14 * phi) /
           (1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi);
  }
  const double e = 1.0 - phi;
  return 10.0 * phi / (e * e * e);
}

double koch_hill_f3(double phi) {
  return 0.0673 + 0.212 * phi + 0.0232 / std::pow(1.0 - phi, 5);  // (S8) Koch & Hill (2001)
}

SphereDrag stokes_drag(double a, const Vec3& w, double rho, double mu, double eps) {
  check_inputs("Stokes", a, w, rho, mu, eps);
  return make(6.0 * kPi * mu * a, w, 2.0 * a * rho * w.norm() / mu);  // (S1) Stokes (1851)
}

SphereDrag schiller_naumann_drag(double a, const Vec3& w, double rho, double mu, double eps) {
  check_inputs("SchillerNaumann", a, w, rho, mu, eps);
  const double u = w.norm();
  const double re = 2.0 * a * rho * u / mu;
  // beta = 1/2 Cd rho pi a^2 |w|, written so that Re = 0 needs no division.
  const double beta = re < 1000.0 ? 6.0 * kPi * mu * a * (1.0 + 0.15 * std::pow(re, 0.687))
                                  : 0.5 * 0.44 * rho * kPi * a * a * u;
  return make(beta, w, re);
}

SphereDrag di_felice_drag(double a, const Vec3& w, double rho, double mu, double eps) {
  check_inputs("DiFelice", a, w, rho, mu, eps);
  const double u = w.norm();
  const double k = 2.0 * a * rho * eps / mu;  // Re = k |w|
  const double re = k * u;
  const double s = 0.63 * std::sqrt(u) + 4.8 / std::sqrt(k);  // s^2 = Cd0(Re) |w|
  const double chi = di_felice_chi(re);
  // (S5) Di Felice (1994): F = F0(eps w) eps^-chi, F0(U) = 1/2 Cd0 rho pi a^2 |U| U.
  const double beta = 0.5 * rho * kPi * a * a * std::pow(eps, 2.0 - chi) * s * s;
  return make(beta, w, re);
}

SphereDrag koch_hill_drag(double a, const Vec3& w, double rho, double mu, double eps) {
  check_inputs("KochHill", a, w, rho, mu, eps);
  const double phi = 1.0 - eps;
  const double d = 2.0 * a;
  const double re = d * rho * eps * w.norm() / mu;
  // (S6) as CFDEM's KochHillDrag: F = eps (F0 + F3 Re/2), beta = V 18 mu eps F / d^2. The 1/2
  // converts the diameter-based Re to Koch & Hill's radius-based one.
  const double beta =
      3.0 * kPi * mu * d * eps * eps * (koch_hill_f0(phi) + 0.5 * koch_hill_f3(phi) * re);
  return make(beta, w, re);
}

SphereDrag sphere_drag(SphereDragLaw law, double a, const Vec3& w, double rho, double mu,
                       double eps) {
  return sphere_drag_law(law).drag(a, w, rho, mu, eps);
}

}  // namespace fibrecfd
