// A brick grid of nx × ny subdomains over the box in x and y, one layer in z (a sheet is thin in
// z): rank ix + nx iy owns the beads whose centres lie in brick (ix, iy).
#pragma once
#include "fibredem/types.hpp"
#include <algorithm>
#include <cmath>

namespace fibredem::parallel {

struct BrickGrid {
  int nx = 1, ny = 1;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Ones();

  // The factorisation ranks = nx ny whose bricks have the least boundary between them
  // (nx L_y + ny L_x), as LAMMPS' processors * * 1.
  static BrickGrid of(const Vec3& box_lo, const Vec3& box_hi, int ranks) {
    BrickGrid g;
    g.lo = box_lo;
    g.hi = box_hi;
    const Vec3 L = box_hi - box_lo;
    double best = kInfinity;
    for (int nx = 1; nx <= ranks; ++nx) {
      if (ranks % nx) continue;
      const int ny = ranks / nx;
      const double cut = (nx - 1) * L.y() + (ny - 1) * L.x();
      if (cut < best) {
        best = cut;
        g.nx = nx;
        g.ny = ny;
      }
    }
    return g;
  }

  // The rank owning a bead centred at x (inside the box; beyond a non-periodic side, the edge
  // brick's).
  int owner(const Vec3& x) const {
    auto cell = [](double c, double l, double h, int n) {
      return std::clamp(static_cast<int>(std::floor((c - l) / (h - l) * n)), 0, n - 1);
    };
    return cell(x.x(), lo.x(), hi.x(), nx) + nx * cell(x.y(), lo.y(), hi.y(), ny);
  }
};

}  // namespace fibredem::parallel
