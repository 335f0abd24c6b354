// The regions of a decomposition: one box in x and y per rank (any z), tiling the box's x–y
// extent; a bead belongs to the rank whose box holds its centre (beyond a non-periodic side: the
// nearest box's).
#pragma once
#include "fibredem/types.hpp"
#include <algorithm>
#include <array>
#include <cmath>

namespace fibredem::parallel {

struct Regions {
  std::vector<std::array<double, 4>> box;     // per rank: x_lo, x_hi, y_lo, y_hi [m]
  Vec3 lo = Vec3::Zero(), hi = Vec3::Ones();  // the simulation box
  bool periodic[2] = {false, false};

  // The rank whose box holds x (or is nearest to it).
  int owner(const Vec3& x) const {
    int best = 0;
    double nearest = kInfinity;
    for (size_t r = 0; r < box.size(); ++r) {
      const auto& b = box[r];
      const bool in_x = x.x() >= b[0] && x.x() < b[1], in_y = x.y() >= b[2] && x.y() < b[3];
      if (in_x && in_y) return static_cast<int>(r);
      const double d = distance(static_cast<int>(r), x, false);
      if (d < nearest) {
        nearest = d;
        best = static_cast<int>(r);
      }
    }
    return best;
  }

  // The in-plane distance of x from rank r's box, through the periodic sides if `wrap`.
  double distance(int r, const Vec3& x, bool wrap = true) const {
    double d2 = 0;
    for (int k = 0; k < 2; ++k) {
      const double l = box[r][2 * k], h = box[r][2 * k + 1], L = hi[k] - lo[k];
      double gap = std::max({0.0, l - x[k], x[k] - h});
      if (wrap && periodic[k])
        for (double shift : {-L, L})
          gap = std::min(gap, std::max({0.0, l - (x[k] + shift), x[k] + shift - h}));
      d2 += gap * gap;
    }
    return std::sqrt(d2);
  }
};

}  // namespace fibredem::parallel
