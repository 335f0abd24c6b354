// Void-fraction kernel: volume conservation, interpolation, transpose consistency, overfill.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "fibrecfd/void_fraction.hpp"

namespace {

using fibrecfd::Vec3;
using fibrecfd::VoidFractionGrid;

const Vec3 kLo(-1e-3, 0.0, 2e-3);
const Vec3 kHi(3e-3, 3e-3, 4.5e-3);

// Random positions, a third of them within a kernel width of a face so the support crosses it.
std::vector<Vec3> random_positions(std::size_t n, double h, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x(n);
  for (std::size_t b = 0; b < n; ++b)
    for (int a = 0; a < 3; ++a) {
      const double len = kHi[a] - kLo[a];
      const double near = std::min(h, len);
      if (b % 3 == 0)
        x[b][a] = u(rng) < 0.5 ? kLo[a] + near * u(rng) : kHi[a] - near * u(rng);
      else
        x[b][a] = kLo[a] + len * u(rng);
    }
  return x;
}

}  // namespace

// Total solid volume equals the sum of bead volumes to 1e-12 relative (round-off), for periodic,
// mixed and closed boundaries, and for a kernel wider than a periodic axis (support wraps twice).
TEST(VoidFraction, VolumeConservedAtBoundaries) {
  const std::array<std::array<bool, 3>, 3> flags{
      {{true, true, true}, {true, false, true}, {false, false, false}}};
  for (const auto& periodic : flags)
    for (std::array<int, 3> cells : {std::array<int, 3>{8, 6, 5}, std::array<int, 3>{2, 1, 3}}) {
      VoidFractionGrid g(kLo, kHi, cells, periodic);
      const auto x = random_positions(3000, g.kernel_half_width(), 7);
      std::mt19937_64 rng(11);
      std::uniform_real_distribution<double> v(1e-13, 5e-12);
      double total = 0.0;
      for (const auto& p : x) {
        const double vol = v(rng);
        total += vol;
        g.add_bead(p, vol);
      }
      EXPECT_LT(std::abs(g.total_solid_volume() - total) / total, 1e-12);
      double from_eps = 0.0;
      for (std::size_t c = 0; c < g.cell_count(); ++c)
        from_eps += (1.0 - g.void_fraction(c)) * g.cell_volume();
      EXPECT_LT(std::abs(from_eps - total) / total, 1e-12);
    }
}

// A bead outside a periodic box is wrapped: same weights as its image. Exact to 1e-14.
TEST(VoidFraction, PeriodicImagesAreEquivalent) {
  VoidFractionGrid g(kLo, kHi, {8, 6, 5}, {true, true, true});
  const Vec3 x(0.1e-3, 2.95e-3, 2.05e-3);
  const Vec3 image = x + (kHi - kLo).cwiseProduct(Vec3(2.0, -1.0, 1.0));
  const auto a = g.weights(x), b = g.weights(image);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].cell, b[i].cell);
    EXPECT_NEAR(a[i].weight, b[i].weight, 1e-14);
  }
}

// Interpolating a constant field returns the constant (weights sum to 1); tolerance 1e-14 relative.
TEST(VoidFraction, InterpolationOfConstantIsConstant) {
  for (const auto periodic :
       {std::array<bool, 3>{true, true, true}, std::array<bool, 3>{false, true, false}}) {
    VoidFractionGrid g(kLo, kHi, {8, 6, 5}, periodic, 1.1e-3);
    const std::vector<double> f(g.cell_count(), 3.7);
    const std::vector<Vec3> fv(g.cell_count(), Vec3(1.0, -2.0, 0.5));
    for (const auto& p : random_positions(500, g.kernel_half_width(), 3)) {
      EXPECT_NEAR(g.interpolate(f, p), 3.7, 3.7e-14);
      EXPECT_LT((g.interpolate(fv, p) - Vec3(1.0, -2.0, 0.5)).norm(), 1e-14 * 2.3);
    }
  }
}

// averaged(): a constant stays constant at closed and periodic boundaries (the weights of each
// centre are normalised), a periodic grid keeps the field's sum (its weights are the same at every
// centre), and one cell's value spreads as the product of the per-axis kernels at that centre:
// the kernel of a point at the cell's centre, read back at the others (1e-14). averaged_transpose()
// is its transpose, sum g·A(f) = sum A^T(g)·f, and keeps a source's sum on closed axes too
// (1e-13 relative).
TEST(VoidFraction, AveragedKeepsConstantsAndSumsAndIsTheKernel) {
  for (const auto periodic :
       {std::array<bool, 3>{true, true, true}, std::array<bool, 3>{false, true, false}}) {
    VoidFractionGrid g(kLo, kHi, {8, 6, 5}, periodic, 0.4e-3);
    const Vec3 c(1.0, -2.0, 0.5);
    for (const Vec3& v : g.averaged(std::vector<Vec3>(g.cell_count(), c), 1.3e-3))
      EXPECT_LT((v - c).norm(), 1e-14 * c.norm());
    std::vector<Vec3> one(g.cell_count(), Vec3::Zero());
    const std::size_t at = g.index({2, 3, 1});
    one[at] = Vec3(1.0, 0.0, 0.0);
    const std::vector<Vec3> a = g.averaged(one, 1.3e-3);
    const VoidFractionGrid wide(kLo, kHi, {8, 6, 5}, periodic, 1.3e-3);
    std::vector<double> kernel(g.cell_count(), 0.0);
    wide.spread(g.cell_centre({2, 3, 1}), 1.0, kernel);
    double sum = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      sum += a[k].x();
      if (periodic[0] && periodic[2]) EXPECT_NEAR(a[k].x(), kernel[k], 1e-14);
    }
    if (periodic[0] && periodic[2]) EXPECT_NEAR(sum, 1.0, 1e-14);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Vec3> f(g.cell_count()), h(g.cell_count());
    for (std::size_t k = 0; k < f.size(); ++k) {
      f[k] = Vec3(u(rng), u(rng), u(rng));
      h[k] = Vec3(u(rng), u(rng), u(rng));
    }
    const std::vector<Vec3> af = g.averaged(f, 1.3e-3), ath = g.averaged_transpose(h, 1.3e-3);
    double left = 0, right = 0, scale = 0;
    Vec3 total = Vec3::Zero(), kept = Vec3::Zero();
    for (std::size_t k = 0; k < f.size(); ++k) {
      left += h[k].dot(af[k]);
      right += ath[k].dot(f[k]);
      scale += h[k].norm() * f[k].norm();
      total += h[k];
      kept += ath[k];
    }
    EXPECT_NEAR(left, right, 1e-13 * scale);
    EXPECT_LT((kept - total).norm(), 1e-13 * static_cast<double>(h.size()));
  }
  VoidFractionGrid g(kLo, kHi, {8, 6, 5}, {true, true, true}, 0.4e-3);
  EXPECT_THROW(g.averaged(std::vector<Vec3>(g.cell_count()), 0.2e-3), std::invalid_argument);
  EXPECT_THROW(g.averaged(std::vector<Vec3>(3), 1e-3), std::invalid_argument);
}

// Transpose consistency: interpolate(g, x) = sum_c g_c w_c(x), and
// sum_c g_c spread(x, q)_c = q interpolate(g, x). Tolerance 1e-12 relative.
TEST(VoidFraction, SpreadIsTransposeOfInterpolate) {
  VoidFractionGrid g(kLo, kHi, {8, 6, 5}, {true, false, true});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> field(g.cell_count());
  for (double& v : field) v = u(rng);
  for (const auto& x : random_positions(200, g.kernel_half_width(), 9)) {
    double by_weights = 0.0;
    for (const auto& kw : g.weights(x)) by_weights += field[kw.cell] * kw.weight;
    const double interp = g.interpolate(field, x);
    EXPECT_NEAR(by_weights, interp, 1e-12 * std::max(1.0, std::abs(interp)));

    const double q = 2.5e-6;
    std::vector<double> src(g.cell_count(), 0.0);
    g.spread(x, q, src);
    double pairing = 0.0;
    for (std::size_t c = 0; c < src.size(); ++c) pairing += field[c] * src[c];
    EXPECT_NEAR(pairing, q * interp, 1e-12 * q * std::max(1.0, std::abs(interp)));
  }
}

// The overlap of two stencils is the solid fraction at y of a unit volume added at x, and at x of
// one at y, on periodic and closed axes with a support that wraps (8 cells of h = 1.5 edges in
// x); zero beyond twice the half-width. Tolerance 1e-12 (a cell's volume added: fractions O(1)).
TEST(VoidFraction, OverlapIsTheSolidFractionOfAUnitVolume) {
  VoidFractionGrid g(kLo, kHi, {8, 3, 5}, {true, false, true});
  const auto xs = random_positions(40, g.kernel_half_width(), 11);
  for (std::size_t n = 0; n + 1 < xs.size(); n += 2) {
    const Vec3 &x = xs[n], &y = xs[n + 1];
    g.clear();
    g.add_bead(x, g.cell_volume());
    const double at_y = 1.0 - g.interpolate(g.void_fractions(), y);
    const double o = g.overlap(g.stencil(x), g.stencil(y));
    EXPECT_NEAR(o * g.cell_volume(), at_y, 1e-12);
    EXPECT_NEAR(o, g.overlap(g.stencil(y), g.stencil(x)), 1e-12 * std::abs(o));
  }
  VoidFractionGrid wide(kLo, kHi, {40, 40, 40}, {false, false, false});
  const Vec3 c = 0.5 * (kLo + kHi), d(2.01 * wide.kernel_half_width(), 0, 0);
  EXPECT_EQ(wide.overlap(wide.stencil(c), wide.stencil(c + d)), 0.0);
}

// Weights are smooth in the position: a 1e-9 m step across a cell face changes no weight by more
// than 1e-5 (kernel slope ~ 1/h per metre, h ~ 1e-3 m).
TEST(VoidFraction, WeightsAreContinuous) {
  VoidFractionGrid g(kLo, kHi, {8, 6, 5}, {false, false, false});
  const double face_x = kLo.x() + 3.0 * g.cell_size().x();
  auto dense = [&](const Vec3& x) {
    std::vector<double> w(g.cell_count(), 0.0);
    for (const auto& kw : g.weights(x)) w[kw.cell] = kw.weight;
    return w;
  };
  for (double y : {0.0, 1.3e-3, 3e-3}) {
    const auto a = dense(Vec3(face_x - 1e-9, y, 3e-3));
    const auto b = dense(Vec3(face_x + 1e-9, y, 3e-3));
    for (std::size_t c = 0; c < a.size(); ++c) EXPECT_NEAR(a[c], b[c], 1e-5);
  }
}

// Overfill is reported, not clamped: a bead of 3 cell volumes makes eps < 0 in its cell.
TEST(VoidFraction, OverfillIsReportedNotClamped) {
  VoidFractionGrid g(kLo, kHi, {8, 6, 5}, {true, true, true});
  EXPECT_EQ(g.overfill().count, 0u);
  const fibrecfd::GridCell target{2, 3, 1};
  g.add_bead(g.cell_centre(target), 3.0 * g.cell_volume());
  const auto r = g.overfill();
  EXPECT_GE(r.count, 1u);
  EXPECT_EQ(r.worst.i, target.i);
  EXPECT_EQ(r.worst.j, target.j);
  EXPECT_EQ(r.worst.k, target.k);
  EXPECT_GT(r.worst_solid_fraction, 1.0);
  EXPECT_LT(g.void_fraction(target), 0.0);
  EXPECT_NEAR(g.void_fraction(target), 1.0 - r.worst_solid_fraction, 1e-15);
  g.clear();
  EXPECT_EQ(g.overfill().count, 0u);
  EXPECT_EQ(g.total_solid_volume(), 0.0);
}

TEST(VoidFraction, InvalidInputsThrow) {
  VoidFractionGrid g(kLo, kHi, {8, 6, 5}, {true, false, true});
  EXPECT_THROW(g.add_bead(Vec3(0.0, 3.1e-3, 3e-3), 1e-12), std::out_of_range);  // closed y
  EXPECT_NO_THROW(g.add_bead(Vec3(9e-3, 1e-3, -3e-3), 1e-12));                  // periodic x, z
  EXPECT_THROW(g.add_bead(Vec3(0.0, 1e-3, 3e-3), -1.0), std::invalid_argument);
  EXPECT_THROW(VoidFractionGrid(kLo, kHi, {8, 6, 5}, {true, true, true}, 0.2e-3),
               std::invalid_argument);  // h <= dx/2 = 0.25 mm
  EXPECT_THROW(VoidFractionGrid(kHi, kLo, {8, 6, 5}, {true, true, true}), std::invalid_argument);
  EXPECT_THROW(VoidFractionGrid(kLo, kHi, {8, 0, 5}, {true, true, true}), std::invalid_argument);
}
