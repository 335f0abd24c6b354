#include "fibredem/interactions/grid_coupling.hpp"
#include "fibredem/interactions/mat_fraction.hpp"
#include <algorithm>
#include <cmath>
#include <array>
#include <fmt/format.h>
#include <stdexcept>

namespace fibredem {

namespace {

fibrecfd::VoidFractionGrid make_grid(const Scene& s, const FluidGrid& g, double width_factor) {
  const char* axis = "xyz";
  for (int a = 0; a < 3; ++a) {
    const double tol = 1e-9 * (g.hi[a] - g.lo[a]);
    if (s.domain.periodic[a] != g.periodic[a])
      throw Error(fmt::format("coupling: the DEM domain is {} in {} but the fluid mesh is {}",
                              s.domain.periodic[a] ? "periodic" : "closed", axis[a],
                              g.periodic[a] ? "cyclic" : "closed"));
    if (g.periodic[a] &&
        (std::abs(s.domain.lo[a] - g.lo[a]) > tol || std::abs(s.domain.hi[a] - g.hi[a]) > tol))
      throw Error(
          fmt::format("coupling: periodic in {}, the DEM domain [{}, {}] m must equal the "
                      "fluid mesh [{}, {}] m",
                      axis[a], s.domain.lo[a], s.domain.hi[a], g.lo[a], g.hi[a]));
    if (s.domain.lo[a] < g.lo[a] - tol || s.domain.hi[a] > g.hi[a] + tol)
      throw Error(
          fmt::format("coupling: the DEM domain [{}, {}] m in {} reaches outside the "
                      "fluid mesh [{}, {}] m",
                      s.domain.lo[a], s.domain.hi[a], axis[a], g.lo[a], g.hi[a]));
  }
  const Vec3 lo(g.lo[0], g.lo[1], g.lo[2]), hi(g.hi[0], g.hi[1], g.hi[2]);
  const double edge =
      ((hi - lo).array() / Eigen::Array3d(g.cells[0], g.cells[1], g.cells[2])).maxCoeff();
  return fibrecfd::VoidFractionGrid(lo, hi, g.cells, g.periodic, width_factor * edge);
}

}  // namespace

GridCoupling::GridCoupling(const Scene& s, const FluidGrid& grid, const FluidDrag& drag,
                           double kernel_width_factor, const Vec3& mat_cell)
    : grid_(make_grid(s, grid, kernel_width_factor)),
      drag_(drag),
      u_(grid.size(), Vec3::Zero()),
      eps_(grid.size(), 1.0),
      mat_cell_(mat_cell) {}

void GridCoupling::set_fluid_velocity(std::vector<double> u, const Scene& s) {
  if (u.size() != 3 * u_.size())
    throw Error(
        fmt::format("coupling: {} fluid velocity values for {} cells", u.size(), u_.size()));
  for (size_t c = 0; c < u_.size(); ++c) u_[c] = Vec3(u[3 * c], u[3 * c + 1], u[3 * c + 2]);
  sites_.clear();
  std::fill(bond_slot_.begin(), bond_slot_.end(), -1);
  std::fill(bead_slot_.begin(), bead_slot_.end(), -1);
  if (drag_.uses_void_fraction()) {
    fill_solid_volume(s, grid_);
    eps_ = grid_.void_fractions();
  }
  if (drag_.mat()) {
    mat_phi_ = mat_solid_fraction(s, mat_cell_);
    set_mat_velocity(s);
  }
  drag_.for_each_site(s, [this](const FluidDrag::Site& x, int, int) { site(x); });
  if (drag_.rotation()) {
    fill_spin();
    bead_spin_.assign(1 + *std::max_element(s.beads.gid.begin(), s.beads.gid.end()), Vec3::Zero());
    for (size_t i = 0; i < s.beads.size(); ++i)
      bead_spin_[s.beads.gid[i]] = grid_.interpolate(spin_, s.beads.x[i]);
  }
}

GridCoupling::Site& GridCoupling::site(const FluidDrag::Site& x) {
  std::vector<int>& slots = x.key >= 0 ? bond_slot_ : bead_slot_;
  const auto id = static_cast<size_t>(x.key >= 0 ? x.key : -1 - x.key);
  if (id >= slots.size()) slots.resize(id + 1, -1);
  if (slots[id] < 0) {
    slots[id] = static_cast<int>(sites_.size());
    sites_.push_back({x.point, fluid_at(x), Vec3::Zero(), 0.0, in_mat(x)});
  }
  return sites_[slots[id]];
}

// (G12): the superficial velocity εu averaged over a volume that holds many fibres.
void GridCoupling::set_mat_velocity(const Scene& s) {
  mat_u_.clear();
  mat_width_ = 0;
  const Mat m = mat(s);
  if (m.spacing == 0) return;
  if (!drag_.uses_void_fraction()) fill_solid_volume(s, grid_);  // else filled for eps_ already
  std::vector<Vec3> superficial(u_.size());
  for (size_t c = 0; c < u_.size(); ++c) superficial[c] = grid_.void_fraction(c) * u_[c];
  mat_width_ = std::max(kMatAverageSpacings * m.spacing, 0.51 * grid_.cell_size().maxCoeff());
  mat_u_ = grid_.averaged(superficial, mat_width_);
}

bool GridCoupling::in_mat(const FluidDrag::Site& x) const {
  const auto g = static_cast<size_t>(x.key);
  return !mat_u_.empty() && x.key >= 0 && g < mat_phi_.size() && mat_phi_[g] >= kInMat;
}

FluidDrag::Local GridCoupling::fluid_at(const FluidDrag::Site& x) const {
  FluidDrag::Local at{grid_.interpolate(u_, x.point)};
  if (x.key < 0 && drag_.uses_void_fraction()) at.eps = grid_.interpolate(eps_, x.point);
  if (x.key >= 0 && drag_.mat()) {  // a bond that appeared during the step has no φ_o yet
    const auto g = static_cast<size_t>(x.key);
    const double phi = g < mat_phi_.size() ? mat_phi_[g] : 0.0;
    at.mat = drag_.mat_resistance(phi);
    if (in_mat(x)) at.u = grid_.interpolate(mat_u_, x.point) / (1 - phi);
  }
  return at;
}

// Ω = ½ ∇×u by central differences (one-sided at closed boundaries).
void GridCoupling::fill_spin() {
  const Vec3 dx = grid_.cell_size();
  const std::array<int, 3>& n = grid_.cell_counts();
  spin_.assign(u_.size(), Vec3::Zero());
  for (size_t c = 0; c < u_.size(); ++c) {
    const fibrecfd::GridCell g = grid_.cell(c);
    Eigen::Matrix3d grad;  // grad(i, a) = ∂u_i/∂x_a
    for (int a = 0; a < 3; ++a) {
      std::array<int, 3> lo{g.i, g.j, g.k}, hi = lo;
      if (grid_.periodic(a)) {
        lo[a] = (lo[a] - 1 + n[a]) % n[a];
        hi[a] = (hi[a] + 1) % n[a];
      } else {
        lo[a] = std::max(lo[a] - 1, 0);
        hi[a] = std::min(hi[a] + 1, n[a] - 1);
      }
      const int span = grid_.periodic(a) ? 2 : hi[a] - lo[a];
      const Vec3 du =
          u_[grid_.index({hi[0], hi[1], hi[2]})] - u_[grid_.index({lo[0], lo[1], lo[2]})];
      grad.col(a) = span > 0 ? Vec3(du / (span * dx[a])) : Vec3::Zero();
    }
    spin_[c] =
        0.5 * Vec3(grad(2, 1) - grad(1, 2), grad(0, 2) - grad(2, 0), grad(1, 0) - grad(0, 1));
  }
}

GridCoupling::Mat GridCoupling::mat(const Scene& s) const {
  double phi = 0, radius = 0;
  int n = 0;
  for (size_t k = 0; k < s.bonds.size(); ++k) {
    const auto g = static_cast<size_t>(s.bonds.gid[k]);
    if (g >= mat_phi_.size() || mat_phi_[g] < kInMat) continue;
    phi += mat_phi_[g];
    radius += s.beads.radius[s.bonds.i[k]];
    ++n;
  }
  if (n == 0) return {};
  phi /= n;
  return {phi, radius / n * std::sqrt(M_PI / phi)};
}

void GridCoupling::apply(Scene& s, double dt) {
  drag_sum_.setZero();
  drag_.apply(
      s, s.beads.size(), [this](const FluidDrag::Site& x) { return site(x).fluid; },
      [this, dt](const FluidDrag::Site& x, const Vec3& f, double beta, double) {
    Site& y = site(x);
    y.impulse += f * dt;
    y.beta_dt += beta * dt;
    drag_sum_ += f;
      });
  drag_.apply_rotation(s, [this, &s](size_t i) { return bead_spin_[s.beads.gid[i]]; });
}

ExchangeFields GridCoupling::exchange(const Scene& s, double interval, const Exchange& what) {
  const size_t n = grid_.cell_count();
  const double per_volume = 1.0 / grid_.cell_volume();
  ExchangeFields out;
  out.void_fraction.assign(n, 1.0);
  if (what.voidfraction) {
    fill_solid_volume(s, grid_);
    out.void_fraction = grid_.void_fractions();
  }
  std::vector<double> k_sl(n, 0.0);
  std::vector<Vec3> source(n, Vec3::Zero()), mat_source;
  if (what.momentum) {
    for (const Site& x : sites_) {
      grid_.spread(x.point, x.beta_dt * per_volume / interval, k_sl);  // (C4)
      if (x.averaged && mat_source.empty()) mat_source.assign(n, Vec3::Zero());
      grid_.spread(x.point, Vec3(-x.impulse * per_volume / interval),
                   x.averaged ? mat_source : source);  // (C3); (G12): then averaged back
    }
    if (!mat_source.empty()) {
      mat_source = grid_.averaged_transpose(mat_source, mat_width_);
      for (size_t c = 0; c < n; ++c) source[c] += mat_source[c];
    }
  }
  out.drag_coefficient = std::move(k_sl);
  out.drag_source.resize(3 * n);
  out.velocity_used.resize(3 * n);
  for (size_t c = 0; c < n; ++c)
    for (int a = 0; a < 3; ++a) {
      out.drag_source[3 * c + a] = source[c][a];
      out.velocity_used[3 * c + a] = u_[c][a];
    }
  return out;
}

}  // namespace fibredem
