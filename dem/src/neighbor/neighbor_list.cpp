#include "fibredem/neighbor/neighbor_list.hpp"
#include "fibredem/state/beads.hpp"
#include "parallel/threads.hpp"
#include <algorithm>
#include <cmath>

namespace fibredem {

namespace {

// Cell grid over the box; beads outside a non-periodic extent go to the edge cells.
struct CellGrid {
  int n[3];
  Vec3 lo, size, length;
  bool periodic[3];
  // The factor a cell grows by while there are too many: ≈ 2^(1/3), so that each growth halves
  // the number of cells of a 3D grid (1.26³ = 2.0004).
  static constexpr double kCellGrowth = 1.26;
  CellGrid(const Domain& d, double min_cell, size_t beads, double occupied) {
    lo = d.lo;
    // Cap the number of cells at ~2 per bead (in the occupied share of the box) so sparse scenes
    // in big boxes stay cheap.
    const double max_cells = std::max<double>(27.0, 2.0 * static_cast<double>(beads) / occupied);
    double cell = min_cell;
    const Vec3 L = length = d.length();
    while ((L[0] / cell) * (L[1] / cell) * (L[2] / cell) > max_cells) cell *= kCellGrowth;
    for (int k = 0; k < 3; ++k) {
      n[k] = std::max(1, static_cast<int>(std::floor(L[k] / cell)));
      size[k] = L[k] / n[k];
      periodic[k] = d.periodic[k];
    }
  }
  // The cell of coordinate x along k; in a periodic direction x moves by whole box lengths into
  // the image that cell lies in (so a bead and its cell agree however far it has drifted).
  int coord(double& x, int k) const {
    int c = static_cast<int>(std::floor((x - lo[k]) / size[k]));
    if (periodic[k]) {
      const int image = c >= 0 ? c / n[k] : -((n[k] - 1 - c) / n[k]);
      x -= image * length[k];
      c -= image * n[k];
    }
    return std::clamp(c, 0, n[k] - 1);
  }
  int cells() const { return n[0] * n[1] * n[2]; }
};

}  // namespace

void NeighborList::build(const Beads& beads, const Domain& domain, const ContactExclusion& excluded,
                         bool keep_history, std::vector<int>* cell_order, int threads,
                         double occupied) {
  const size_t N = beads.size();
  // Active history by the pair's lower bead index (the list names the current beads; a sort may
  // have swapped i and j), oriented from the lower to the higher: first[a]..first[a+1] in `carried`.
  struct Carried {
    int32_t other;
    Vec3 shear;
  };
  std::vector<int> first;
  std::vector<Carried> carried;
  if (keep_history) {
    first.assign(N + 1, 0);
    for (size_t k = 0; k < i.size(); ++k)
      if (shear[k].squaredNorm() > 0) ++first[std::min(i[k], j[k]) + 1];
    for (size_t a = 0; a < N; ++a) first[a + 1] += first[a];
    carried.resize(first[N]);
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (size_t k = 0; k < i.size(); ++k)
      if (shear[k].squaredNorm() > 0) {
        const bool flip = i[k] > j[k];
        carried[fill[std::min(i[k], j[k])]++] = {std::max(i[k], j[k]),
                                                 flip ? Vec3(-shear[k]) : shear[k]};
      }
  }

  double amax = 0;
  for (double a : beads.radius) amax = std::max(amax, a);
  const CellGrid grid(domain, 2 * amax + skin, N, occupied);

  // Counting sort of beads by cell: head[c]..head[c+1] in `sorted`, their positions (in the image
  // of their cell) and radii in cell order in `at`, contiguous for the search.
  std::vector<int> cell_of(N), head(grid.cells() + 1, 0), sorted(N);
  std::vector<Eigen::Vector4d> image(N), at(N);
  for (size_t b = 0; b < N; ++b) {
    Vec3 x = beads.x[b];
    cell_of[b] =
        (grid.coord(x[2], 2) * grid.n[1] + grid.coord(x[1], 1)) * grid.n[0] + grid.coord(x[0], 0);
    image[b] << x, beads.radius[b];
    ++head[cell_of[b] + 1];
  }
  for (int c = 0; c < grid.cells(); ++c) head[c + 1] += head[c];
  {
    std::vector<int> fill(head.begin(), head.end() - 1);
    for (size_t b = 0; b < N; ++b) {
      const int p = fill[cell_of[b]]++;
      sorted[p] = static_cast<int>(b);
      at[p] = image[b];
    }
  }
  if (cell_order) *cell_order = sorted;

  // Neighbour cells of each cell (deduplicated, so boxes of 1–2 cells are counted once).
  int offsets[3][3], count[3];
  for (int k = 0; k < 3; ++k) {
    count[k] = std::min(3, grid.n[k]);
    for (int d = 0; d < count[k]; ++d) offsets[k][d] = d - 1;
    if (grid.n[k] == 2) {
      offsets[k][0] = 0;
      offsets[k][1] = 1;
    }
    if (grid.n[k] == 1) offsets[k][0] = 0;
  }
  // With at least 3 cells in every direction each pair of cells is visited once: the 13 forward
  // neighbours and the cell itself (its later beads), each across the periodic boundary shifted
  // by the box length. Smaller grids use the full, deduplicated stencil, the minimum image and
  // keep the pairs with b > a.
  const bool half = grid.n[0] >= 3 && grid.n[1] >= 3 && grid.n[2] >= 3;
  struct Neighbour {
    int cell;
    Eigen::Vector4d shift;  // added to the neighbour cell's positions (radius: 0)
    bool operator<(const Neighbour& o) const { return cell < o.cell; }
    bool operator==(const Neighbour& o) const { return cell == o.cell; }
  };
  // The pairs of the cells [first, last) in cell order, appended to I, J.
  auto search = [&](int first, int last, std::vector<int32_t>& I, std::vector<int32_t>& J)
                    FIBREDEM_LOOP_BODY {
    std::vector<Neighbour> stencil;
    std::vector<int> near;
    int cc[3] = {first % grid.n[0], (first / grid.n[0]) % grid.n[1],
                 first / (grid.n[0] * grid.n[1])};
    auto next = [&] {  // cc of the next cell, x fastest
      if (++cc[0] < grid.n[0]) return;
      cc[0] = 0;
      if (++cc[1] < grid.n[1]) return;
      cc[1] = 0;
      ++cc[2];
    };
    for (int c = first; c < last; ++c, next()) {
      if (head[c] == head[c + 1]) continue;
      stencil.clear();
      for (int dz = 0; dz < count[2]; ++dz)
        for (int dy = 0; dy < count[1]; ++dy)
          for (int dx = 0; dx < count[0]; ++dx) {
            if (half && (dz * 3 + dy) * 3 + dx < 13) continue;  // backward: the other cell's
            int o[3] = {cc[0] + offsets[0][dx], cc[1] + offsets[1][dy], cc[2] + offsets[2][dz]};
            Eigen::Vector4d shift = Eigen::Vector4d::Zero();
            bool inside = true;
            for (int k = 0; k < 3; ++k) {
              if (grid.n[k] <= 2) {
                o[k] = (cc[k] + (o[k] - cc[k]) + grid.n[k]) % grid.n[k];
                continue;
              }
              if (o[k] < 0 || o[k] >= grid.n[k]) {
                if (!grid.periodic[k]) inside = false;
                shift[k] = o[k] < 0 ? -grid.length[k] : grid.length[k];
                o[k] = (o[k] + grid.n[k]) % grid.n[k];
              }
            }
            if (inside) stencil.push_back({(o[2] * grid.n[1] + o[1]) * grid.n[0] + o[0], shift});
          }
      std::sort(stencil.begin(), stencil.end());
      stencil.erase(std::unique(stencil.begin(), stencil.end()), stencil.end());
      size_t candidates = 0;
      for (const Neighbour& nb : stencil) candidates += head[nb.cell + 1] - head[nb.cell];
      if (near.size() < candidates) near.resize(candidates);
      for (int p = head[c]; p < head[c + 1]; ++p) {
        const int a = sorted[p];
        const Eigen::Vector4d xa(at[p][0], at[p][1], at[p][2], -at[p][3] - skin);
        // The candidates within the cut-off go to `near` without a branch on the distance (most
        // are beyond it, in no predictable pattern).
        int count = 0;
        for (const Neighbour& nb : stencil)
          for (int s = half && nb.cell == c ? p + 1 : head[nb.cell]; s < head[nb.cell + 1]; ++s) {
            Eigen::Vector4d d = at[s] + nb.shift - xa;  // (x_b − x_a, cut)
            if (!half) d.head<3>() = domain.minimum_image(d.head<3>());
            near[count] = s;
            count += d.head<3>().squaredNorm() <= d[3] * d[3] && (half || sorted[s] > a);
          }
        for (int k = 0; k < count; ++k) {
          const int b = sorted[near[k]];
          if (excluded(beads, a, b)) continue;
          I.push_back(std::min(a, b));
          J.push_back(std::max(a, b));
        }
      }
    }
  };
  // Thread t searches the cells holding beads N t / T .. N (t + 1) / T (in cell order); the
  // lists are joined in thread order, so the list is the serial one whatever the threads.
  i.clear();
  j.clear();
  std::vector<std::vector<int32_t>> more_i(std::max(0, threads - 1)), more_j(more_i.size());
  parallel::for_threads(parallel::threads_for(N, threads), [&](int t, int T) {
    auto first_cell = [&](int u) {
      if (u == T) return grid.cells();
      return static_cast<int>(
          std::lower_bound(head.begin(), head.end(), static_cast<int>(N * u / T)) - head.begin());
    };
    search(t == 0 ? 0 : first_cell(t), first_cell(t + 1), t == 0 ? i : more_i[t - 1],
           t == 0 ? j : more_j[t - 1]);
  });
  for (size_t t = 0; t < more_i.size(); ++t) {
    i.insert(i.end(), more_i[t].begin(), more_i[t].end());
    j.insert(j.end(), more_j[t].begin(), more_j[t].end());
  }

  if (keep_history) {
    shear.assign(i.size(), Vec3::Zero());
    if (!carried.empty())
      parallel::for_chunks(i.size(), threads,
                           [&](int, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
        for (size_t k = begin; k < end; ++k)  // i[k] < j[k]
          for (int c = first[i[k]]; c < first[i[k] + 1]; ++c)
            if (carried[c].other == j[k]) {
              shear[k] = carried[c].shear;
              break;
            }
      });
  } else {
    shear.clear();
  }
  x_ref = beads.x;
  ++builds;
}

}  // namespace fibredem
