// The regions of a decomposition: one box in x and y per rank (any z), tiling the box's x–y
// extent; a bead belongs to the rank whose box holds its centre (beyond a non-periodic side: the
// nearest box's). A grid of bins over the box's x–y extent lists the boxes reaching into each bin
// (index()), so that a bead's owner and the ranks within a cut-off of it are found from the
// boxes near it, not from every rank's.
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

  // Builds the bins from `box` (about four per rank); call it after the boxes change.
  void index() {
    const double ranks = static_cast<double>(std::max<size_t>(1, box.size()));
    const double L[2] = {hi[0] - lo[0], hi[1] - lo[1]};
    // Square-ish bins: n_x n_y ≈ 4 P with n_x / n_y ≈ L_x / L_y.
    const double across = std::sqrt(4 * ranks * L[0] / L[1]);
    bins_[0] = std::max(1, static_cast<int>(std::lround(across)));
    bins_[1] = std::max(1, static_cast<int>(std::lround(4 * ranks / bins_[0])));
    start_.assign(static_cast<size_t>(bins_[0]) * bins_[1] + 1, 0);
    listed_.clear();
    std::vector<std::vector<int>> in(start_.size() - 1);
    for (size_t r = 0; r < box.size(); ++r) {
      int first[2], last[2];
      for (int k = 0; k < 2; ++k) {
        first[k] = bin(k, box[r][2 * k]);
        last[k] = bin(k, std::nextafter(box[r][2 * k + 1], -kInfinity));  // the upper side is open
      }
      for (int j = first[1]; j <= last[1]; ++j)
        for (int i = first[0]; i <= last[0]; ++i)
          in[static_cast<size_t>(i + bins_[0] * j)].push_back(static_cast<int>(r));
    }
    for (size_t b = 0; b < in.size(); ++b) {
      listed_.insert(listed_.end(), in[b].begin(), in[b].end());
      start_[b + 1] = listed_.size();
    }
  }

  // The rank whose box holds x (or is nearest to it).
  int owner(const Vec3& x) const {
    if (!start_.empty()) {
      const size_t b = static_cast<size_t>(bin(0, x.x()) + bins_[0] * bin(1, x.y()));
      for (size_t k = start_[b]; k < start_[b + 1]; ++k)
        if (holds(listed_[k], x)) return listed_[k];
    }
    int best = 0;  // not indexed, or beyond a closed side in no box: the nearest
    double nearest = kInfinity;
    for (size_t r = 0; r < box.size(); ++r) {
      if (holds(static_cast<int>(r), x)) return static_cast<int>(r);
      const double d = distance(static_cast<int>(r), x, false);
      if (d < nearest) {
        nearest = d;
        best = static_cast<int>(r);
      }
    }
    return best;
  }

  // The ranks but `self` whose boxes lie within `cutoff` of x (through the periodic sides), in
  // increasing order, into `out` (cleared first).
  void near(const Vec3& x, double cutoff, int self, std::vector<int>& out) const {
    out.clear();
    if (start_.empty()) {
      for (size_t r = 0; r < box.size(); ++r)
        if (static_cast<int>(r) != self && distance(static_cast<int>(r), x) < cutoff)
          out.push_back(static_cast<int>(r));
      return;
    }
    // The bins of the square of half-side `cutoff` about x, wrapped on periodic sides.
    int from[2], to[2];
    for (int k = 0; k < 2; ++k) {
      const int n = bins_[k];
      from[k] = unclamped_bin(k, x[k] - cutoff);
      to[k] = unclamped_bin(k, x[k] + cutoff);
      if (!periodic[k]) {
        from[k] = std::clamp(from[k], 0, n - 1);
        to[k] = std::clamp(to[k], 0, n - 1);
      } else if (to[k] - from[k] + 1 >= n) {
        from[k] = 0;
        to[k] = n - 1;
      }
    }
    auto wrapped = [](int i, int n) { return ((i % n) + n) % n; };
    for (int j = from[1]; j <= to[1]; ++j)
      for (int i = from[0]; i <= to[0]; ++i) {
        const size_t b =
            static_cast<size_t>(wrapped(i, bins_[0]) + bins_[0] * wrapped(j, bins_[1]));
        for (size_t k = start_[b]; k < start_[b + 1]; ++k) out.push_back(listed_[k]);
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    out.erase(std::remove_if(out.begin(), out.end(),
                             [&](int r) { return r == self || distance(r, x) >= cutoff; }),
              out.end());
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

 private:
  bool holds(int r, const Vec3& x) const {
    const auto& b = box[r];
    return x.x() >= b[0] && x.x() < b[1] && x.y() >= b[2] && x.y() < b[3];
  }
  // The bin along axis k that holds coordinate c, counted on beyond the box (within ±2 bin
  // counts of it, so that an infinite box side stays an int), and clamped into it.
  int unclamped_bin(int k, double c) const {
    const double f = std::floor((c - lo[k]) / ((hi[k] - lo[k]) / bins_[k]));
    if (std::isnan(f)) return 0;  // a non-finite bead: the stability check names it
    return static_cast<int>(std::clamp(f, -2.0 * bins_[k], 3.0 * bins_[k]));
  }
  int bin(int k, double c) const { return std::clamp(unclamped_bin(k, c), 0, bins_[k] - 1); }
  int bins_[2] = {1, 1};
  std::vector<size_t> start_;  // bin b lists listed_[start_[b]] … listed_[start_[b + 1] − 1]
  std::vector<int> listed_;
};

}  // namespace fibredem::parallel
