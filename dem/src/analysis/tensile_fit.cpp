#include "fibredem/analysis/tensile_fit.hpp"
#include <algorithm>
#include <fmt/format.h>

namespace fibredem {

// The fit window: the initial, linear part of the curve is taken to end at a quarter of the
// strain at peak stress; at least 3 points, so that a curve with few points before the peak still
// gets a least-squares line rather than none. A curve with fewer than 3 points up to its peak
// measures no modulus: the window would reach past the peak, into the failure.
constexpr double kFitStrain = 0.25;
constexpr size_t kFitPoints = 3;

TensileFit fit_tensile(const std::vector<double>& e, const std::vector<double>& sig) {
  TensileFit r;
  if (e.empty() || e.size() != sig.size()) {
    r.unmeasured = "the curve has no point";
    return r;
  }
  const size_t ip = std::max_element(sig.begin(), sig.end()) - sig.begin();
  if (ip == 0) {
    r.unmeasured = fmt::format(
        "the peak stress is at the first point (strain {:.4g}, stress {:.4g} Pa): the "
        "stress never rose above its value at the start",
        e[0], sig[0]);
    return r;
  }
  if (ip + 1 < kFitPoints) {
    r.unmeasured = fmt::format(
        "only {} points up to the peak stress (at strain {:.4g}); the modulus fit needs {}", ip + 1,
        e[ip], kFitPoints);
    return r;
  }
  if (sig[ip] <= 0) {
    r.unmeasured = fmt::format("the stress never rose above zero (at most {:.4g} Pa)", sig[ip]);
    return r;
  }
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  size_t k = 0;
  for (; k <= ip && (k < kFitPoints || e[k] <= kFitStrain * e[ip]); ++k) {
    n += 1;
    sx += e[k];
    sy += sig[k];
    sxx += e[k] * e[k];
    sxy += e[k] * sig[k];
  }
  const double det = n * sxx - sx * sx;
  if (!(det > 0)) {
    r.unmeasured = "the points of the fit window all lie at one strain";
    return r;
  }
  const double slope = (n * sxy - sx * sy) / det;
  if (!(slope > 0)) {
    r.unmeasured = fmt::format(
        "the line fitted up to strain {:.4g} has a slope of {:.4g} Pa, not a positive modulus",
        e[k - 1], slope);
    return r;
  }
  r.modulus = slope;
  r.intercept = (sy - slope * sx) / n;
  r.fit_strain = e[k - 1];
  r.strength = sig[ip];
  r.strain_at_failure = e[ip];
  r.elastic_strain = (r.strength - r.intercept) / r.modulus;
  r.inelastic_strain = r.strain_at_failure - r.elastic_strain;
  return r;
}

}  // namespace fibredem
