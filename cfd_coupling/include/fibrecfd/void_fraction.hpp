// Void fraction of a uniform Cartesian grid from bead volumes spread with a smooth compact kernel,
// and the transpose (interpolation with the same weights), so that momentum exchanged between a
// bead and the cells is the same on both sides (docs/coupling.md, "Void fraction", (V1)-(V5)).
//
// Kernel: separable triweight W(x) = prod_axes K(d_axis / h), K(r) = (1 - r^2)^3 for |r| < 1,
// evaluated at cell centres and normalised per axis over the cells it reaches, so each bead's
// weights sum to 1 to round-off: volume is conserved exactly at periodic boundaries (the support
// wraps) and at closed ones (weights of cells outside the domain are dropped before normalising).
// Solid fractions above 1 are kept, never clamped, and reported by overfill().
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

namespace fibrecfd {

using Vec3 = Eigen::Vector3d;

struct GridCell {
  int i, j, k;
};

struct KernelWeight {
  std::size_t cell;  // linear index, i + nx (j + ny k)
  double weight;     // [-], the weights of one position sum to 1
};

struct OverfillReport {
  std::size_t count = 0;              // cells whose solid fraction exceeds 1
  GridCell worst{0, 0, 0};            // the cell of largest solid fraction (any, if count == 0)
  double worst_solid_fraction = 0.0;  // [-], its solid volume / cell volume
};

class VoidFractionGrid {
 public:
  static constexpr double kDefaultWidthFactor = 1.5;  // h = 1.5 * largest cell edge

  // Box [lo, hi] [m] split into cells[0] x cells[1] x cells[2]; periodic per axis; kernel
  // half-width h [m] (the support along each axis is |d| < h). Throws std::invalid_argument for
  // hi <= lo, a cell count < 1, or h <= half the largest cell edge (a point could then reach
  // no cell centre).
  VoidFractionGrid(const Vec3& lo, const Vec3& hi, std::array<int, 3> cells,
                   std::array<bool, 3> periodic, double kernel_half_width);
  // Same, with a half-width per axis (a kernel narrower across a sheet than along it); each must
  // exceed half its axis' cell edge.
  VoidFractionGrid(const Vec3& lo, const Vec3& hi, std::array<int, 3> cells,
                   std::array<bool, 3> periodic, const Vec3& kernel_half_widths);
  // Same, with h = kDefaultWidthFactor * largest cell edge.
  VoidFractionGrid(const Vec3& lo, const Vec3& hi, std::array<int, 3> cells,
                   std::array<bool, 3> periodic);

  void clear();  // solid volume := 0 everywhere
  // Adds `volume` [m^3] spread over the cells near `position` (V2). A position outside [lo, hi]
  // on a closed axis throws std::out_of_range; periodic axes wrap it.
  void add_bead(const Vec3& position, double volume);

  // The kernel weights of `position` (V1); duplicates merged, each cell at most once.
  std::vector<KernelWeight> weights(const Vec3& position) const;
  // field[c] += amount * w_c (V4), e.g. a bead's drag reaction into the fluid momentum source.
  void spread(const Vec3& position, double amount, std::vector<double>& field) const;
  void spread(const Vec3& position, const Vec3& amount, std::vector<Vec3>& field) const;
  // sum_c field[c] w_c (V3), the transpose of spread: sum_c g_c spread(x, q)_c = q interpolate(g,
  // x).
  double interpolate(const std::vector<double>& field, const Vec3& position) const;
  Vec3 interpolate(const std::vector<Vec3>& field, const Vec3& position) const;
  // The field averaged about each cell centre with the kernel (V1) of half-width `half_width`
  // [m] (> half of every cell edge, else std::invalid_argument), separably, axis by axis.
  std::vector<Vec3> averaged(const std::vector<Vec3>& field, double half_width) const;
  // Its transpose: sum_c g_c averaged(f, w)_c = sum_c averaged_transpose(g, w)_c f_c, so that a
  // source spread with it keeps its sum (each centre's weights sum to 1).
  std::vector<Vec3> averaged_transpose(const std::vector<Vec3>& field, double half_width) const;

  double solid_volume(std::size_t cell) const { return solid_[cell]; }  // [m^3]
  double total_solid_volume() const;                                    // [m^3]
  // eps = 1 - solid volume / cell volume (V5); negative where overfilled, never clamped.
  double void_fraction(std::size_t cell) const { return 1.0 - solid_[cell] / cell_volume_; }
  double void_fraction(const GridCell& c) const { return void_fraction(index(c)); }
  std::vector<double> void_fractions() const;
  OverfillReport overfill() const;

  std::size_t cell_count() const { return solid_.size(); }
  std::size_t index(const GridCell& c) const;
  GridCell cell(std::size_t index) const;
  Vec3 cell_centre(const GridCell& c) const;
  Vec3 cell_size() const { return dx_; }
  const std::array<int, 3>& cell_counts() const { return n_; }
  bool periodic(int axis) const { return periodic_[axis]; }
  double cell_volume() const { return cell_volume_; }
  double kernel_half_width() const { return h_.maxCoeff(); }  // the largest
  const Vec3& kernel_half_widths() const { return h_; }

  // The weights of one position per axis (V1), W_ijk = w_x,i w_y,j w_z,k: the cells along an
  // axis and their factors.
  struct Axis1D {
    std::vector<int> idx;
    std::vector<double> w;
  };
  using Stencil = std::array<Axis1D, 3>;
  Stencil stencil(const Vec3& position) const;  // throws as add_bead does
  // sum_c W_c(x) W_c(y) / V_c [1/m^3] of the stencils of x and y: the solid fraction at y (V3 of
  // (V5)) of a unit volume added at x (V2), which is also that at x of one at y.
  double overlap(const Stencil& x, const Stencil& y) const;

 private:
  Axis1D axis_weights(int axis, double x) const;
  Axis1D axis_weights(int axis, double x, double half_width) const;
  template <class Pass>
  std::vector<Vec3> separable(const std::vector<Vec3>& field, double half_width, const char* what,
                              Pass&& pass) const;
  template <class F>
  void for_each_weight(const Vec3& position, F&& f) const;

  Vec3 lo_, hi_, dx_;
  std::array<int, 3> n_;
  std::array<bool, 3> periodic_;
  Vec3 h_;
  double cell_volume_;
  std::vector<double> solid_;
};

}  // namespace fibrecfd
