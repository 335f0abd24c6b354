// A brick grid of nx × ny subdomains over the box in x and y, one layer in z (a sheet is thin in
// z): rank ix + nx iy owns the beads whose centres lie in brick (ix, iy).
#pragma once
#include "fibredem/types.hpp"
#include "regions.hpp"
#include <algorithm>
#include <cmath>

namespace fibredem::parallel {

struct BrickGrid {
  int nx = 1, ny = 1;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Ones();

  // The factorisation ranks = nx ny whose bricks have the least boundary between them
  // (nx L_y + ny L_x), as LAMMPS' processors * * 1; a count given (> 0) is kept (it must
  // divide the ranks: Decomposition::conflict).
  static BrickGrid of(const Vec3& box_lo, const Vec3& box_hi, int ranks, int given_x = 0,
                      int given_y = 0) {
    BrickGrid g;
    g.lo = box_lo;
    g.hi = box_hi;
    const Vec3 L = box_hi - box_lo;
    double best = kInfinity;
    for (int nx = 1; nx <= ranks; ++nx) {
      if (ranks % nx || (given_x > 0 && nx != given_x)) continue;
      const int ny = ranks / nx;
      if (given_y > 0 && ny != given_y) continue;
      const double cut = (nx - 1) * L.y() + (ny - 1) * L.x();
      if (cut < best) {
        best = cut;
        g.nx = nx;
        g.ny = ny;
      }
    }
    return g;
  }

  // Brick (i_x, i_y) is rank i_x + n_x i_y's box; the outer boxes reach beyond a non-periodic
  // side (a periodic one wraps the beads into the box).
  Regions regions(const bool periodic[2]) const {
    Regions r;
    r.lo = lo;
    r.hi = hi;
    r.periodic[0] = periodic[0];
    r.periodic[1] = periodic[1];
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        auto edge = [&](int k, int i, int n) {
          if (i == 0 && !periodic[k]) return -kInfinity;
          if (i == n && !periodic[k]) return kInfinity;
          return lo[k] + (hi[k] - lo[k]) * i / n;
        };
        r.box.push_back(
            {edge(0, ix, nx), edge(0, ix + 1, nx), edge(1, iy, ny), edge(1, iy + 1, ny)});
      }
    r.index();
    return r;
  }
};

}  // namespace fibredem::parallel
