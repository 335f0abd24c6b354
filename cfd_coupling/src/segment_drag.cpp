// Slender-segment drag; equations (G1)-(G8) and references in docs/coupling.md, "Drag laws".
#include "fibrecfd/segment_drag.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fibrecfd {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The message is built only when the check fails (these run per bond and step).
template <class Message>
void require(bool ok, Message&& what) {
  if (!ok) throw std::invalid_argument("segment drag: " + std::string(what()));
}

void check_aspect_ratio(double p) {
  require(p >= 2.0 && std::isfinite(p), [&] {
    return "fibre aspect ratio p = L/(2a) must be >= 2 (range of the Tirado-Garcia de la Torre "
           "end corrections), got " +
           std::to_string(p);
  });
}

}  // namespace

// (G2) Tirado & Garcia de la Torre (1979); fits as tabulated by Tirado, Martinez & Garcia de la
// Torre (1984).
double tirado_gamma_t(double p) { return -0.207 + 0.980 / p - 0.133 / (p * p); }
double tirado_gamma_n(double p) { return 0.839 + 0.185 / p + 0.233 / (p * p); }

SlenderResistance slender_body_resistance(double mu, double p) {
  require(mu > 0.0 && std::isfinite(mu),
          [&] { return "viscosity must be > 0, got " + std::to_string(mu); });
  check_aspect_ratio(p);
  const double lp = std::log(p);
  return {2.0 * kPi * mu / (lp + tirado_gamma_t(p)),  // (G1) Batchelor (1970), Cox (1970)
          4.0 * kPi * mu / (lp + tirado_gamma_n(p))};
}

double segment_normal_cd(double re_n, double p) {
  check_aspect_ratio(p);
  require(re_n > 0.0,
          [&] { return "normal Reynolds number must be > 0, got " + std::to_string(re_n); });
  const double stokes = 8.0 * kPi / (re_n * (std::log(p) + tirado_gamma_n(p)));
  const double white = 1.0 + 10.0 * std::pow(re_n, -2.0 / 3.0);  // White (1991), 1 < Re < 2e5
  return std::max(stokes, white);                                // (G4)
}

double segment_normal_blend_reynolds(double p) {
  check_aspect_ratio(p);
  // Root of Re * (Cd_stokes - Cd_white) = 8 pi / c - Re - 10 Re^(1/3), strictly decreasing in Re.
  const double s = 8.0 * kPi / (std::log(p) + tirado_gamma_n(p));
  double lo = 0.0, hi = s;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (s - mid - 10.0 * std::cbrt(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double segment_axial_blend_reynolds(double p) {
  check_aspect_ratio(p);
  const double c = 0.332 * (std::log(p) + tirado_gamma_t(p));
  return p / (c * c);  // (G6)
}

SegmentDrag segment_drag(const Vec3& axis, double length, double radius, double fibre_aspect_ratio,
                         const Vec3& w, double rho, double mu) {
  return segment_drag(axis, length, radius, fibre_aspect_ratio,
                      slender_body_resistance(mu, fibre_aspect_ratio), w, rho, mu);
}

SegmentDrag segment_drag(const Vec3& axis, double length, double radius, double fibre_aspect_ratio,
                         const SlenderResistance& sb, const Vec3& w, double rho, double mu) {
  const double axis_norm = axis.norm();
  require(axis_norm > 0.0 && std::isfinite(axis_norm),
          [&] { return "segment axis must be a non-zero vector"; });
  require(length > 0.0 && std::isfinite(length),
          [&] { return "length must be > 0, got " + std::to_string(length); });
  require(radius > 0.0 && std::isfinite(radius),
          [&] { return "radius must be > 0, got " + std::to_string(radius); });
  require(rho > 0.0 && std::isfinite(rho),
          [&] { return "density must be > 0, got " + std::to_string(rho); });
  require(w.allFinite(), [&] { return "relative velocity is not finite"; });
  const double p = fibre_aspect_ratio;

  const Vec3 t = axis / axis_norm;
  const Vec3 w_t = w.dot(t) * t;
  const Vec3 w_n = w - w_t;
  const double ut = w_t.norm(), un = w_n.norm();
  const double re_t = 2.0 * radius * rho * ut / mu;
  const double re_n = 2.0 * radius * rho * un / mu;

  // (G4): per unit length f_n = 1/2 rho |w_n|^2 (2a) Cd_n, so xi_n = rho a |w_n| Cd_n.
  double xi_n = sb.xi_n;
  if (re_n > 0.0)
    xi_n = std::max(xi_n, rho * radius * un * (1.0 + 10.0 / (std::cbrt(re_n) * std::cbrt(re_n))));
  // (G5): laminar skin friction on the lateral surface, f_t = 1/2 rho |w_t|^2 (2 pi a) C_f,
  // C_f = 1.328 / sqrt(Re_L), Re_L = rho |w_t| L / mu = Re_t p (L = 2 a p, the fibre length).
  double xi_t = sb.xi_t;
  if (re_t > 0.0) xi_t = std::max(xi_t, 1.328 * kPi * radius * rho * ut / std::sqrt(re_t * p));

  const Mat3 tt = t * t.transpose();
  SegmentDrag d;
  d.resistance = length * (xi_t * tt + xi_n * (Mat3::Identity() - tt));  // (G3)
  d.force = length * (xi_t * w_t + xi_n * w_n);
  d.xi_t = xi_t;
  d.xi_n = xi_n;
  d.re_t = re_t;
  d.re_n = re_n;
  return d;
}

EndBeadForces split_to_end_beads(const Vec3& f) { return {0.5 * f, 0.5 * f}; }  // (G7)

Vec3 straight_fibre_drag(const Vec3& axis, int n_segments, double fibre_length, double radius,
                         const Vec3& w, double rho, double mu) {
  require(n_segments > 0,
          [&] { return "a fibre needs at least one segment, got " + std::to_string(n_segments); });
  require(fibre_length > 0.0,
          [&] { return "fibre length must be > 0, got " + std::to_string(fibre_length); });
  const double p = fibre_length / (2.0 * radius);
  const double l = fibre_length / n_segments;
  Vec3 total = Vec3::Zero();
  for (int s = 0; s < n_segments; ++s) total += segment_drag(axis, l, radius, p, w, rho, mu).force;
  return total;  // (G8)
}

double sedimentation_velocity_ratio(double p) {
  const SlenderResistance sb = slender_body_resistance(1.0, p);
  return sb.xi_n / sb.xi_t;
}

}  // namespace fibrecfd
