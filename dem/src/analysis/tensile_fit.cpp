#include "fibredem/analysis/tensile_fit.hpp"
#include <algorithm>

namespace fibredem {

// The fit window: the initial, linear part of the curve is taken to end at a quarter of the
// strain at peak stress; at least 3 points, so that a curve with few points before the peak still
// gets a least-squares line rather than none.
constexpr double kFitStrain = 0.25;
constexpr size_t kFitPoints = 3;

TensileFit fit_tensile(const std::vector<double>& e, const std::vector<double>& sig) {
  TensileFit r;
  const size_t ip = std::max_element(sig.begin(), sig.end()) - sig.begin();
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  size_t k = 0;
  for (; k < e.size() && (k < kFitPoints || e[k] <= kFitStrain * e[ip]); ++k) {
    n += 1;
    sx += e[k];
    sy += sig[k];
    sxx += e[k] * e[k];
    sxy += e[k] * sig[k];
  }
  const double det = n * sxx - sx * sx;
  r.modulus = det > 0 ? (n * sxy - sx * sy) / det : 0;
  r.intercept = n > 0 ? (sy - r.modulus * sx) / n : 0;
  r.fit_strain = k > 0 ? e[k - 1] : 0;
  r.strength = sig[ip];
  r.strain_at_failure = e[ip];
  r.elastic_strain = r.modulus > 0 ? (r.strength - r.intercept) / r.modulus : 0;
  r.inelastic_strain = r.strain_at_failure - r.elastic_strain;
  return r;
}

}  // namespace fibredem
