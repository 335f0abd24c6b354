// The simulation box: bounds and periodic directions (minimum-image convention).
#pragma once
#include "fibredem/types.hpp"

namespace fibredem {

struct Domain {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Ones();
  bool periodic[3] = {false, false, false};

  Vec3 length() const { return hi - lo; }

  // Shortest image of a separation vector in the periodic directions (the division only runs
  // for the rare pair that is across the boundary).
  Vec3 minimum_image(Vec3 d) const {
    for (int k = 0; k < 3; ++k)
      if (periodic[k]) {
        const double L = hi[k] - lo[k];
        if (std::fabs(d[k]) > 0.5 * L) d[k] -= L * std::nearbyint(d[k] / L);
      }
    return d;
  }

  // Wraps a position back into the box in the periodic directions.
  void wrap(Vec3& x) const {
    for (int k = 0; k < 3; ++k)
      if (periodic[k]) {
        const double L = hi[k] - lo[k];
        x[k] -= L * std::floor((x[k] - lo[k]) / L);
      }
  }
};

}  // namespace fibredem
