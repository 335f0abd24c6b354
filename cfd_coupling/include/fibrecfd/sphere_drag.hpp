// Per-bead sphere drag laws (docs/coupling.md, "Drag laws"). SI units throughout.
//
// Every law returns the force on a sphere of radius a from the relative velocity w = u_fluid - v
// together with its secant coefficient beta (force = beta * w), which a semi-implicit coupling
// treats implicitly. No law clamps its inputs: a void fraction outside (0, 1], a non-positive
// radius, density or viscosity, or a non-finite velocity throws std::invalid_argument.
#pragma once
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace fibrecfd {

using Vec3 = Eigen::Vector3d;

struct SphereDrag {
  Vec3 force;   // [N], drag on the particle
  double beta;  // [kg/s], force = beta * (u_fluid - v); the w -> 0 limit when w = 0
  double re;    // [-], the particle Reynolds number the law used (see each law)
};

enum class SphereDragLaw { Stokes, SchillerNaumann, DiFelice, KochHill };

// A law as registered: its name as written in case files, its meaning, whether it is a
// dense-suspension law (a function of the void fraction, whose force the DEM divides by ε:
// fibredem/interactions/fluid_drag.hpp) and its function (below).
struct SphereDragEntry {
  SphereDragLaw law;
  std::string name, meaning;
  bool dense;
  SphereDrag (*drag)(double radius, const Vec3& w, double rho, double mu, double eps);
};
// Every law, the one list that their names, the dispatch of sphere_drag() and the DEM's choices
// (the deposit stage's sphere_drag key) come from; the first is the DEM's default.
const std::vector<SphereDragEntry>& sphere_drag_laws();
const SphereDragEntry& sphere_drag_law(SphereDragLaw law);

// Names as written in case files: "SchillerNaumann", "DiFelice", "KochHill", "Stokes".
std::string_view name(SphereDragLaw law);
// Throws std::invalid_argument listing the valid names when `name` is unknown.
SphereDragLaw sphere_drag_law_from_name(std::string_view name);

// F = 6 pi mu a w. Re = 2 a rho |w| / mu.
SphereDrag stokes_drag(double radius, const Vec3& w, double rho, double mu, double eps = 1.0);
// Schiller & Naumann (1935): Cd = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above;
// F = 1/2 Cd rho pi a^2 |w| w, Re = 2 a rho |w| / mu. Dilute law: eps is checked, not used.
SphereDrag schiller_naumann_drag(double radius, const Vec3& w, double rho, double mu,
                                 double eps = 1.0);
// Di Felice (1994): F = F0(eps w) eps^-chi with F0(U) = 1/2 Cd0 rho pi a^2 |U| U,
// Cd0 = (0.63 + 4.8 Re^-1/2)^2 (Dallavalle), Re = 2 a rho eps |w| / mu,
// chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2). So F = 1/2 Cd0 rho pi a^2 eps^(2-chi) |w| w.
SphereDrag di_felice_drag(double radius, const Vec3& w, double rho, double mu, double eps);
// Koch & Hill (2001) as in CFDEM's KochHillDrag (model A): phi = 1 - eps, Re = 2 a rho eps |w| /
// mu, F = 3 pi mu (2a) eps^2 (F0(phi) + F3(phi) Re / 2) w.
SphereDrag koch_hill_drag(double radius, const Vec3& w, double rho, double mu, double eps);

SphereDrag sphere_drag(SphereDragLaw law, double radius, const Vec3& w, double rho, double mu,
                       double eps);

// The drag coefficients on their own, for tests and plots.
double schiller_naumann_cd(double re);  // Re > 0
double dallavalle_cd(double re);        // Re > 0
double di_felice_chi(double re);        // Re >= 0; 3.7 at Re = 0
double koch_hill_f0(double phi);        // 0 <= phi < 1
double koch_hill_f3(double phi);        // 0 <= phi < 1

}  // namespace fibrecfd
