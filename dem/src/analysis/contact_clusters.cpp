#include "fibredem/analysis/contact_clusters.hpp"
#include "fibredem/generate/fibre_bonding.hpp"
#include <numeric>
#include <set>

namespace fibredem {

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void join(int a, int b) { parent[find(a)] = find(b); }
};

}  // namespace

ClusterStats contact_clusters(size_t n, const std::vector<std::pair<int, int>>& edges,
                              const std::vector<double>& energy, const std::vector<char>& bottom,
                              const std::vector<char>& top) {
  UnionFind uf(n);
  for (auto [a, b] : edges) uf.join(a, b);
  std::vector<int> size(n, 0);
  std::vector<char> at_bottom(n, 0), at_top(n, 0);
  for (size_t k = 0; k < n; ++k) {
    const int r = uf.find(static_cast<int>(k));
    ++size[r];
    at_bottom[r] |= bottom[k];
    at_top[r] |= top[k];
  }
  ClusterStats st;
  for (size_t k = 0; k < n; ++k)
    if (uf.find(static_cast<int>(k)) == static_cast<int>(k) && size[k] >= 2) {
      ++st.clusters;
      if (at_bottom[k] && at_top[k]) ++st.bridging;
    }
  for (size_t e = 0; e < edges.size(); ++e) {
    st.contact_energy += energy[e];
    const int r = uf.find(edges[e].first);
    if (at_bottom[r] && at_top[r]) st.bridging_energy += energy[e];
  }
  st.contacts = edges.size();
  return st;
}

ClusterStats contact_clusters(const System& s, int bottom, int top) {
  const Beads& b = s.scene().beads;
  std::vector<std::pair<int, int>> edges;
  std::vector<double> energy;
  for (size_t n = 0; n < s.neighbors().size(); ++n) {
    const int i = s.neighbors().i[n], j = s.neighbors().j[n];
    if (b.fibre[i] == b.fibre[j]) continue;
    const double delta = s.scene().overlap(i, j);
    if (delta <= 0) continue;
    edges.emplace_back(i, j);
    energy.push_back(contact_elastic(s, i, j, delta).energy);
  }
  auto touching = [&](int w) {
    std::vector<char> flag(b.size(), 0);
    if (w < 0) return flag;
    const PlaneWall& wall = s.scene().walls[w];
    const Vec3 p = wall.point;
    for (size_t k = 0; k < b.size(); ++k) flag[k] = (b.x[k] - p).dot(wall.normal) < b.radius[k];
    return flag;
  };
  ClusterStats st = contact_clusters(b.size(), edges, energy, touching(bottom), touching(top));
  std::set<int> fibres(b.fibre.begin(), b.fibre.end());
  st.contacts_per_fibre = fibres.empty() ? 0 : 2.0 * st.contacts / fibres.size();
  return st;
}

bool joined_by_bonds(const System& s, const std::vector<int>& from, const std::vector<int>& to) {
  const Bonds& bonds = s.scene().bonds;
  UnionFind uf(s.scene().beads.size());
  for (size_t k = 0; k < bonds.size(); ++k) uf.join(bonds.i[k], bonds.j[k]);
  std::vector<char> reached(s.scene().beads.size(), 0);
  for (int i : from) reached[uf.find(i)] = 1;
  for (int j : to)
    if (reached[uf.find(j)]) return true;
  return false;
}

}  // namespace fibredem
