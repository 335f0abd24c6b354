#include "fibredem/case/case_file.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

std::vector<Vec3> resample_polyline(const std::vector<Vec3>& polyline, double spacing) {
  std::vector<double> s{0.0};  // arc length at each vertex
  for (size_t k = 1; k < polyline.size(); ++k)
    s.push_back(s.back() + (polyline[k] - polyline[k - 1]).norm());
  const double L = s.back();
  if (!(L > 0)) throw Error("the polyline has no length");
  if (!std::isfinite(L)) throw Error("the polyline's length overflows");
  const double segments = std::ceil(L / spacing * (1 - 1e-12));
  if (!(segments < kMaxCaseBeads))
    throw Error(
        fmt::format("{:.3g} beads at a spacing of {:.3g} m over {:.3g} m: more than the "
                    "{:.0e} a case file may list (generate larger scenes)",
                    segments + 1, spacing, L, kMaxCaseBeads));
  const int n = std::max(1, static_cast<int>(segments));
  std::vector<Vec3> beads;
  size_t seg = 1;
  for (int i = 0; i <= n; ++i) {
    const double at = L * i / n;
    while (seg + 1 < polyline.size() && s[seg] < at) ++seg;
    const double len = s[seg] - s[seg - 1];
    const double u = len > 0 ? std::clamp((at - s[seg - 1]) / len, 0.0, 1.0) : 0.0;
    beads.push_back(polyline[seg - 1] + u * (polyline[seg] - polyline[seg - 1]));
  }
  return beads;
}

}  // namespace fibredem
