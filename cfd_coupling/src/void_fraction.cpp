// Void-fraction kernel; equations (V1)-(V5) in docs/coupling.md, "Void fraction".
#include "fibrecfd/void_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fibrecfd {

VoidFractionGrid::VoidFractionGrid(const Vec3& lo, const Vec3& hi, std::array<int, 3> cells,
                                   std::array<bool, 3> periodic, double kernel_half_width)
    : VoidFractionGrid(lo, hi, cells, periodic, Vec3::Constant(kernel_half_width)) {}

VoidFractionGrid::VoidFractionGrid(const Vec3& lo, const Vec3& hi, std::array<int, 3> cells,
                                   std::array<bool, 3> periodic, const Vec3& kernel_half_widths)
    : lo_(lo), hi_(hi), n_(cells), periodic_(periodic), h_(kernel_half_widths) {
  for (int a = 0; a < 3; ++a) {
    if (!(hi[a] > lo[a]) || !std::isfinite(hi[a] - lo[a]))
      throw std::invalid_argument("VoidFractionGrid: hi must exceed lo on axis " +
                                  std::to_string(a));
    if (cells[a] < 1)
      throw std::invalid_argument("VoidFractionGrid: need at least one cell on axis " +
                                  std::to_string(a) + ", got " + std::to_string(cells[a]));
    dx_[a] = (hi[a] - lo[a]) / cells[a];
  }
  for (int a = 0; a < 3; ++a)
    if (!(h_[a] > 0.5 * dx_[a]) || !std::isfinite(h_[a]))
      throw std::invalid_argument("VoidFractionGrid: kernel half-width " + std::to_string(h_[a]) +
                                  " m on axis " + std::to_string(a) +
                                  " must exceed half its cell edge (" +
                                  std::to_string(0.5 * dx_[a]) + " m)");
  cell_volume_ = dx_.prod();
  solid_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], 0.0);
}

VoidFractionGrid::VoidFractionGrid(const Vec3& lo, const Vec3& hi, std::array<int, 3> cells,
                                   std::array<bool, 3> periodic)
    : VoidFractionGrid(
          lo, hi, cells, periodic,
          kDefaultWidthFactor *
              ((hi - lo).array() / Eigen::Array3d(cells[0], cells[1], cells[2])).maxCoeff()) {}

void VoidFractionGrid::clear() { std::fill(solid_.begin(), solid_.end(), 0.0); }

VoidFractionGrid::Axis1D VoidFractionGrid::axis_weights(int a, double x) const {
  return axis_weights(a, x, h_[a]);
}

VoidFractionGrid::Axis1D VoidFractionGrid::axis_weights(int a, double x, double h) const {
  const double len = hi_[a] - lo_[a];
  if (periodic_[a]) {
    x -= len * std::floor((x - lo_[a]) / len);
  } else if (!(x >= lo_[a] && x <= hi_[a])) {
    throw std::out_of_range("VoidFractionGrid: position " + std::to_string(x) + " on closed axis " +
                            std::to_string(a) + " lies outside [" + std::to_string(lo_[a]) + ", " +
                            std::to_string(hi_[a]) + "]");
  }
  const double s = (x - lo_[a]) / dx_[a] - 0.5;  // continuous cell index; centres at integers
  const double r = h / dx_[a];                   // half-width in cells
  const int first = static_cast<int>(std::ceil(s - r));
  const int last = static_cast<int>(std::floor(s + r));
  const int n = n_[a];
  Axis1D out;
  std::vector<double> folded;  // periodic support longer than the axis: images share cells
  if (periodic_[a] && last - first + 1 > n) folded.assign(n, 0.0);
  double sum = 0.0;
  for (int i = first; i <= last; ++i) {
    const double q = (i - s) / r;
    if (std::abs(q) >= 1.0) continue;
    int c = i;
    if (periodic_[a]) {
      c = ((i % n) + n) % n;
    } else if (i < 0 || i >= n) {
      continue;  // (V1): closed boundary, renormalised over the cells inside
    }
    const double k = (1.0 - q * q) * (1.0 - q * q) * (1.0 - q * q);  // triweight K(q)
    sum += k;
    if (!folded.empty()) {
      folded[c] += k;
    } else {
      out.idx.push_back(c);
      out.w.push_back(k);
    }
  }
  if (!folded.empty())
    for (int c = 0; c < n; ++c)
      if (folded[c] > 0.0) {
        out.idx.push_back(c);
        out.w.push_back(folded[c]);
      }
  for (double& w : out.w) w /= sum;  // sum > 0: some centre lies within dx/2 < h
  return out;
}

template <class F>
void VoidFractionGrid::for_each_weight(const Vec3& position, F&& f) const {
  const Axis1D wx = axis_weights(0, position.x());
  const Axis1D wy = axis_weights(1, position.y());
  const Axis1D wz = axis_weights(2, position.z());
  for (std::size_t c = 0; c < wz.idx.size(); ++c)
    for (std::size_t b = 0; b < wy.idx.size(); ++b) {
      const double wyz = wy.w[b] * wz.w[c];
      const std::size_t row = index({0, wy.idx[b], wz.idx[c]});
      for (std::size_t a = 0; a < wx.idx.size(); ++a) f(row + wx.idx[a], wx.w[a] * wyz);
    }
}

VoidFractionGrid::Stencil VoidFractionGrid::stencil(const Vec3& position) const {
  return {axis_weights(0, position.x()), axis_weights(1, position.y()),
          axis_weights(2, position.z())};
}

double VoidFractionGrid::overlap(const Stencil& x, const Stencil& y) const {
  double product = 1.0 / cell_volume_;
  for (int a = 0; a < 3 && product != 0.0; ++a) {  // separable: a product of per-axis sums
    double sum = 0.0;
    for (std::size_t i = 0; i < x[a].idx.size(); ++i)
      for (std::size_t j = 0; j < y[a].idx.size(); ++j)
        if (x[a].idx[i] == y[a].idx[j]) sum += x[a].w[i] * y[a].w[j];
    product *= sum;
  }
  return product;
}

void VoidFractionGrid::add_bead(const Vec3& position, double volume) {
  if (!(volume >= 0.0) || !std::isfinite(volume))
    throw std::invalid_argument("VoidFractionGrid: bead volume must be >= 0, got " +
                                std::to_string(volume));
  spread(position, volume, solid_);  // (V2)
}

std::vector<KernelWeight> VoidFractionGrid::weights(const Vec3& position) const {
  std::vector<KernelWeight> out;
  for_each_weight(position, [&](std::size_t c, double w) { out.push_back({c, w}); });
  return out;
}

void VoidFractionGrid::spread(const Vec3& position, double amount,
                              std::vector<double>& field) const {
  if (field.size() != solid_.size())
    throw std::invalid_argument("VoidFractionGrid::spread: field has the wrong size");
  for_each_weight(position, [&](std::size_t c, double w) { field[c] += amount * w; });  // (V4)
}

void VoidFractionGrid::spread(const Vec3& position, const Vec3& amount,
                              std::vector<Vec3>& field) const {
  if (field.size() != solid_.size())
    throw std::invalid_argument("VoidFractionGrid::spread: field has the wrong size");
  for_each_weight(position, [&](std::size_t c, double w) { field[c] += w * amount; });
}

double VoidFractionGrid::interpolate(const std::vector<double>& field, const Vec3& position) const {
  if (field.size() != solid_.size())
    throw std::invalid_argument("VoidFractionGrid::interpolate: field has the wrong size");
  double v = 0.0;
  for_each_weight(position, [&](std::size_t c, double w) { v += w * field[c]; });  // (V3)
  return v;
}

Vec3 VoidFractionGrid::interpolate(const std::vector<Vec3>& field, const Vec3& position) const {
  if (field.size() != solid_.size())
    throw std::invalid_argument("VoidFractionGrid::interpolate: field has the wrong size");
  Vec3 v = Vec3::Zero();
  for_each_weight(position, [&](std::size_t c, double w) { v += w * field[c]; });
  return v;
}

template <class Pass>
std::vector<Vec3> VoidFractionGrid::separable(const std::vector<Vec3>& field, double half_width,
                                              const char* what, Pass&& pass) const {
  if (field.size() != solid_.size())
    throw std::invalid_argument(std::string("VoidFractionGrid::") + what +
                                ": field has the wrong size");
  for (int a = 0; a < 3; ++a)
    if (!(half_width > 0.5 * dx_[a]) || !std::isfinite(half_width))
      throw std::invalid_argument(
          std::string("VoidFractionGrid::") + what + ": half-width " + std::to_string(half_width) +
          " m must exceed half the cell edge (" + std::to_string(0.5 * dx_[a]) + " m) on axis " +
          std::to_string(a));
  std::vector<Vec3> in = field, out(field.size());
  for (int a = 0; a < 3; ++a) {  // separable: one pass per axis
    const std::size_t stride = a == 0   ? 1
                               : a == 1 ? n_[0]
                                        : static_cast<std::size_t>(n_[0]) * n_[1];
    std::vector<Axis1D> w(n_[a]);
    for (int i = 0; i < n_[a]; ++i) w[i] = axis_weights(a, lo_[a] + (i + 0.5) * dx_[a], half_width);
    std::fill(out.begin(), out.end(), Vec3::Zero());
    for (std::size_t c = 0; c < in.size(); ++c) {
      const std::size_t i = (c / stride) % n_[a], base = c - i * stride;
      for (std::size_t m = 0; m < w[i].idx.size(); ++m)
        pass(out, in, c, base + w[i].idx[m] * stride, w[i].w[m]);
    }
    in.swap(out);
  }
  return in;
}

std::vector<Vec3> VoidFractionGrid::averaged(const std::vector<Vec3>& field,
                                             double half_width) const {
  return separable(field, half_width, "averaged",
                   [](std::vector<Vec3>& out, const std::vector<Vec3>& in, std::size_t centre,
                      std::size_t cell, double w) { out[centre] += w * in[cell]; });
}

std::vector<Vec3> VoidFractionGrid::averaged_transpose(const std::vector<Vec3>& field,
                                                       double half_width) const {
  return separable(field, half_width, "averaged_transpose",
                   [](std::vector<Vec3>& out, const std::vector<Vec3>& in, std::size_t centre,
                      std::size_t cell, double w) { out[cell] += w * in[centre]; });
}

double VoidFractionGrid::total_solid_volume() const {
  double s = 0.0;
  for (double v : solid_) s += v;
  return s;
}

std::vector<double> VoidFractionGrid::void_fractions() const {
  std::vector<double> eps(solid_.size());
  for (std::size_t c = 0; c < solid_.size(); ++c) eps[c] = void_fraction(c);
  return eps;
}

OverfillReport VoidFractionGrid::overfill() const {
  OverfillReport r;
  std::size_t worst = 0;
  for (std::size_t c = 0; c < solid_.size(); ++c) {
    if (solid_[c] > cell_volume_) ++r.count;
    if (solid_[c] > solid_[worst]) worst = c;
  }
  r.worst = cell(worst);
  r.worst_solid_fraction = solid_[worst] / cell_volume_;
  return r;
}

std::size_t VoidFractionGrid::index(const GridCell& c) const {
  return static_cast<std::size_t>(c.i) +
         static_cast<std::size_t>(n_[0]) *
             (static_cast<std::size_t>(c.j) + static_cast<std::size_t>(n_[1]) * c.k);
}

GridCell VoidFractionGrid::cell(std::size_t idx) const {
  const int i = static_cast<int>(idx % n_[0]);
  const std::size_t rest = idx / n_[0];
  return {i, static_cast<int>(rest % n_[1]), static_cast<int>(rest / n_[1])};
}

Vec3 VoidFractionGrid::cell_centre(const GridCell& c) const {
  return lo_ + Vec3((c.i + 0.5) * dx_.x(), (c.j + 0.5) * dx_.y(), (c.k + 0.5) * dx_.z());
}

}  // namespace fibrecfd
