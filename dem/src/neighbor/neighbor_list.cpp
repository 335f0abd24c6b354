#include "fibredem/neighbor_list.hpp"
#include "fibredem/beads.hpp"
#include "parallel/threads.hpp"
#include <algorithm>
#include <cmath>

namespace fibredem {

namespace {

uint64_t pair_key(int64_t a, int64_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) ^ static_cast<uint64_t>(b);
}

// Cell grid over the box; beads outside a non-periodic extent go to the edge cells.
struct CellGrid {
  int n[3];
  Vec3 lo, size;
  bool periodic[3];
  CellGrid(const Domain& d, double min_cell, size_t beads) {
    lo = d.lo;
    // Cap the number of cells at ~2 per bead so sparse scenes in big boxes stay cheap.
    const double max_cells = std::max<double>(27.0, 2.0 * static_cast<double>(beads));
    double cell = min_cell;
    const Vec3 L = d.length();
    while ((L[0] / cell) * (L[1] / cell) * (L[2] / cell) > max_cells) cell *= 1.26;
    for (int k = 0; k < 3; ++k) {
      n[k] = std::max(1, static_cast<int>(std::floor(L[k] / cell)));
      size[k] = L[k] / n[k];
      periodic[k] = d.periodic[k];
    }
  }
  int coord(double x, int k) const {
    int c = static_cast<int>(std::floor((x - lo[k]) / size[k]));
    if (periodic[k]) {
      c %= n[k];
      if (c < 0) c += n[k];
    }
    return std::clamp(c, 0, n[k] - 1);
  }
  int cells() const { return n[0] * n[1] * n[2]; }
};

}  // namespace

void NeighborList::build(const Beads& beads, const Domain& domain,
                         const ContactExclusion& excluded, bool keep_history,
                         std::vector<int>* cell_order, int threads) {
  const size_t N = beads.size();
  // Active history, keyed by the pair's global ids and oriented from the lower to the higher
  // id (a sort may swap i and j); sorted for binary search.
  std::vector<std::pair<uint64_t, Vec3>> history;
  if (keep_history) {
    for (size_t k = 0; k < i.size(); ++k)
      if (shear[k].squaredNorm() > 0) {
        const bool flip = beads.gid[i[k]] > beads.gid[j[k]];
        history.emplace_back(pair_key(beads.gid[i[k]], beads.gid[j[k]]), flip ? Vec3(-shear[k]) : shear[k]);
      }
    std::sort(history.begin(), history.end(),
              [](const auto& p, const auto& q) { return p.first < q.first; });
  }

  double amax = 0;
  for (double a : beads.radius) amax = std::max(amax, a);
  const CellGrid grid(domain, 2 * amax + skin, N);

  // Counting sort of beads by cell: head[c]..head[c+1] in `sorted`.
  std::vector<int> cell_of(N), head(grid.cells() + 1, 0), sorted(N);
  for (size_t b = 0; b < N; ++b) {
    const Vec3& x = beads.x[b];
    cell_of[b] = (grid.coord(x[2], 2) * grid.n[1] + grid.coord(x[1], 1)) * grid.n[0] +
                 grid.coord(x[0], 0);
    ++head[cell_of[b] + 1];
  }
  for (int c = 0; c < grid.cells(); ++c) head[c + 1] += head[c];
  {
    std::vector<int> fill(head.begin(), head.end() - 1);
    for (size_t b = 0; b < N; ++b) sorted[fill[cell_of[b]]++] = static_cast<int>(b);
  }
  if (cell_order) *cell_order = sorted;

  // Neighbour cells of each cell (deduplicated, so boxes of 1–2 cells are counted once).
  int offsets[3][3], count[3];
  for (int k = 0; k < 3; ++k) {
    count[k] = std::min(3, grid.n[k]);
    for (int d = 0; d < count[k]; ++d) offsets[k][d] = d - 1;
    if (grid.n[k] == 2) { offsets[k][0] = 0; offsets[k][1] = 1; }
    if (grid.n[k] == 1) offsets[k][0] = 0;
  }
  // With at least 3 cells in every direction each pair of cells is visited once: the 13 forward
  // neighbours and the cell itself (its later beads). Smaller grids use the full, deduplicated
  // stencil and keep the pairs with b > a.
  const bool half = grid.n[0] >= 3 && grid.n[1] >= 3 && grid.n[2] >= 3;
  // The pairs of the cells [first, last) in cell order, appended to I, J.
  auto search = [&](int first, int last, std::vector<int32_t>& I, std::vector<int32_t>& J) FIBREDEM_LOOP_BODY {
    std::vector<int> stencil;
    int cc[3] = {first % grid.n[0], (first / grid.n[0]) % grid.n[1], first / (grid.n[0] * grid.n[1])};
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
            bool inside = true;
            for (int k = 0; k < 3; ++k) {
              if (grid.n[k] <= 2) { o[k] = (cc[k] + (o[k] - cc[k]) + grid.n[k]) % grid.n[k]; continue; }
              if (o[k] < 0 || o[k] >= grid.n[k]) {
                if (!grid.periodic[k]) inside = false;
                o[k] = (o[k] + grid.n[k]) % grid.n[k];
              }
            }
            if (inside) stencil.push_back((o[2] * grid.n[1] + o[1]) * grid.n[0] + o[0]);
          }
      std::sort(stencil.begin(), stencil.end());
      stencil.erase(std::unique(stencil.begin(), stencil.end()), stencil.end());
      for (int p = head[c]; p < head[c + 1]; ++p) {
        const int a = sorted[p];
        for (int nc : stencil)
          for (int s = half && nc == c ? p + 1 : head[nc]; s < head[nc + 1]; ++s) {
            const int b = sorted[s];
            if (!half && b <= a) continue;
            const double cut = beads.radius[a] + beads.radius[b] + skin;
            if (domain.minimum_image(beads.x[b] - beads.x[a]).squaredNorm() > cut * cut) continue;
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
      return static_cast<int>(std::lower_bound(head.begin(), head.end(), static_cast<int>(N * u / T)) - head.begin());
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
    if (!history.empty())
      parallel::for_chunks(i.size(), threads, [&](int, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
        for (size_t k = begin; k < end; ++k) {
          const uint64_t key = pair_key(beads.gid[i[k]], beads.gid[j[k]]);
          auto it = std::lower_bound(history.begin(), history.end(), key,
                                     [](const auto& p, uint64_t v) { return p.first < v; });
          if (it != history.end() && it->first == key)
            shear[k] = beads.gid[i[k]] > beads.gid[j[k]] ? Vec3(-it->second) : it->second;
        }
      });
  } else {
    shear.clear();
  }
  x_ref = beads.x;
  ++builds;
}

}  // namespace fibredem
