// The regions of an MPI decomposition (dem/src/parallel/regions.hpp, brick_grid.hpp,
// decomposition.hpp): the brick grid's factorisation and given counts, and the binned lookup of a
// bead's owner and of the ranks within a cut-off, against a scan of every rank's box.
#include "fibredem/parallel/decomposition.hpp"
#include "../../dem/src/parallel/brick_grid.hpp"
#include <gtest/gtest.h>
#include <random>

using namespace fibredem;
using parallel::BrickGrid;
using parallel::Regions;

namespace {

// The owner and the ranks within `cutoff` by scanning every box (the definition).
int owner_by_scan(const Regions& r, const Vec3& x) {
  int best = 0;
  double nearest = kInfinity;
  for (size_t k = 0; k < r.box.size(); ++k) {
    const auto& b = r.box[k];
    if (x.x() >= b[0] && x.x() < b[1] && x.y() >= b[2] && x.y() < b[3]) return static_cast<int>(k);
    const double d = r.distance(static_cast<int>(k), x, false);
    if (d < nearest) nearest = d, best = static_cast<int>(k);
  }
  return best;
}
std::vector<int> near_by_scan(const Regions& r, const Vec3& x, double cutoff, int self) {
  std::vector<int> out;
  for (size_t k = 0; k < r.box.size(); ++k)
    if (static_cast<int>(k) != self && r.distance(static_cast<int>(k), x) < cutoff)
      out.push_back(static_cast<int>(k));
  return out;
}

// Boxes cut by recursive bisection at random fractions (as RCB cuts, with uneven sizes).
void bisect(std::array<double, 4> b, int ranks, std::mt19937& rng,
            std::vector<std::array<double, 4>>& out) {
  if (ranks == 1) return out.push_back(b);
  const int left = ranks / 2;
  const double wx = std::min(b[1], 1.0) - std::max(b[0], 0.0),
               wy = std::min(b[3], 2.0) - std::max(b[2], 0.0);
  const int k = wx >= wy ? 0 : 1;
  const double l = std::max(b[2 * k], 0.0), h = std::min(b[2 * k + 1], k ? 2.0 : 1.0);
  const double cut = l + std::uniform_real_distribution<double>(0.1, 0.9)(rng) * (h - l);
  std::array<double, 4> lower = b, upper = b;
  lower[2 * k + 1] = upper[2 * k] = cut;
  bisect(lower, left, rng, out);
  bisect(upper, ranks - left, rng, out);
}

void expect_lookup_as_scan(const Regions& r, std::mt19937& rng, double cutoff) {
  std::uniform_real_distribution<double> ux(-0.02, 1.02), uy(-0.04, 2.04);
  std::vector<int> near;
  for (int n = 0; n < 3000; ++n) {
    Vec3 x(ux(rng), uy(rng), 0);
    for (int k = 0; k < 2; ++k)  // the beads are wrapped on periodic sides
      if (r.periodic[k]) {
        const double L = r.hi[k] - r.lo[k];
        x[k] -= L * std::floor((x[k] - r.lo[k]) / L);
      }
    const double side = r.box[n % r.box.size()][1];
    if (n % 10 == 0 && std::isfinite(side)) x.x() = side;  // on a box side
    ASSERT_EQ(r.owner(x), owner_by_scan(r, x)) << x.transpose();
    const int self = n % static_cast<int>(r.box.size());
    r.near(x, cutoff, self, near);
    ASSERT_EQ(near, near_by_scan(r, x, cutoff, self)) << x.transpose();
  }
}

}  // namespace

TEST(Regions, BrickGridTakesTheLeastBoundaryOrTheGivenCounts) {
  const Vec3 lo(0, 0, 0), hi(1, 2, 0.1);
  const BrickGrid six = BrickGrid::of(lo, hi, 6);  // 2 × 3: boundary 1 L_y + 2 L_x = 4
  EXPECT_EQ(six.nx, 2);
  EXPECT_EQ(six.ny, 3);
  const BrickGrid given = BrickGrid::of(lo, hi, 6, 3);
  EXPECT_EQ(given.nx, 3);
  EXPECT_EQ(given.ny, 2);
  const BrickGrid row = BrickGrid::of(lo, hi, 6, 0, 1);
  EXPECT_EQ(row.nx, 6);
  EXPECT_EQ(row.ny, 1);
}

TEST(Regions, DecompositionRefusesCountsThatDoNotCutTheRanks) {
  Decomposition d;
  EXPECT_EQ(d.conflict(5), "");
  d.bricks_x = 3;
  EXPECT_EQ(d.conflict(6), "");
  EXPECT_EQ(d.conflict(4), "parallel.bricks_x = 3 does not divide the 4 ranks of this run");
  d.bricks_y = 3;
  EXPECT_EQ(d.conflict(6),
            "parallel.bricks_x × parallel.bricks_y = 3 × 3 bricks is not the 6 ranks of this run");
}

// The binned owner and neighbour ranks equal the scan over every box, for brick grids and uneven
// bisections of 1–40 ranks, closed and periodic sides, points on box sides and beyond closed
// ones, cut-offs from a tenth of a bin to several boxes.
TEST(Regions, BinnedLookupEqualsTheScanOfEveryBox) {
  std::mt19937 rng(11);
  for (int ranks : {1, 2, 3, 5, 8, 12, 40})
    for (bool periodic : {false, true})
      for (double cutoff : {0.003, 0.05, 0.4}) {
        SCOPED_TRACE(::testing::Message()
                     << ranks << " ranks, periodic " << periodic << ", cut-off " << cutoff);
        const bool sides[2] = {periodic, periodic};
        const Regions bricks = BrickGrid::of(Vec3(0, 0, 0), Vec3(1, 2, 1), ranks).regions(sides);
        expect_lookup_as_scan(bricks, rng, cutoff);
        Regions cut = bricks;
        cut.box.clear();
        const double far = periodic ? 0 : kInfinity;
        bisect({periodic ? 0 : -far, periodic ? 1 : far, periodic ? 0 : -far, periodic ? 2 : far},
               ranks, rng, cut.box);
        cut.index();
        expect_lookup_as_scan(cut, rng, cutoff);
      }
}
