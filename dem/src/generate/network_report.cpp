// Structure figures of a network, from a scene or from generated fibres (docs/forming.md).
#include "fibredem/generate/network_report.hpp"
#include "fibredem/integrate/system.hpp"
#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

namespace fibredem {

namespace {

// One unbroken chain of beads, its centres unwrapped along it.
struct Chain {
  std::vector<Vec3> x;
  double radius = 0, mass = 0, solid_volume = 0;
};

std::vector<Chain> chains_of(const System& s) {
  const Beads& b = s.scene().beads;
  std::vector<int> order;
  for (size_t k = 0; k < b.size(); ++k)
    if (b.fibre[k] >= 0) order.push_back(static_cast<int>(k));
  std::sort(order.begin(), order.end(), [&](int p, int q) {
    return std::tie(b.chain[p], b.position_in_fibre[p]) <
           std::tie(b.chain[q], b.position_in_fibre[q]);
  });
  std::vector<Chain> chains;
  for (size_t n = 0; n < order.size(); ++n) {
    const int k = order[n];
    if (n == 0 || b.chain[k] != b.chain[order[n - 1]]) {
      chains.emplace_back();
      chains.back().x.push_back(b.x[k]);
      chains.back().radius = b.radius[k];
    } else {
      const Vec3 prev = chains.back().x.back();
      chains.back().x.push_back(prev + s.scene().domain.minimum_image(b.x[k] - b.x[order[n - 1]]));
    }
    chains.back().mass += b.mass[k];
    chains.back().solid_volume += b.mass[k] / s.scene().materials[b.material[k]].density;
  }
  return chains;
}

std::vector<Chain> chains_of(const std::vector<GeneratedFibre>& fibres,
                             const std::vector<Material>& materials) {
  std::vector<Chain> chains(fibres.size());
  for (size_t n = 0; n < fibres.size(); ++n) {
    const GeneratedFibre& f = fibres[n];
    chains[n].x = f.centres;
    chains[n].radius = f.radius;
    chains[n].solid_volume = f.volume();
    chains[n].mass = materials[f.material].density * chains[n].solid_volume;
  }
  return chains;
}

double profile_thickness(const std::vector<Chain>& chains, const Domain& domain, int cells) {
  double bottom = kInfinity, radius = 0;
  size_t beads = 0;
  for (const Chain& c : chains) {
    radius += c.radius * static_cast<double>(c.x.size());
    beads += c.x.size();
    for (const Vec3& x : c.x) bottom = std::min(bottom, x.z() - c.radius);
  }
  if (beads == 0) return 0;
  const Vec3 L = domain.length();
  if (cells <= 0)  // columns of about ten mean fibre widths
    cells = std::max(1, static_cast<int>(std::lround(std::min(L.x(), L.y()) /
                                                     (20 * radius / static_cast<double>(beads)))));
  std::vector<double> top(static_cast<size_t>(cells) * cells, bottom);
  for (const Chain& c : chains)
    for (Vec3 x : c.x) {
      domain.wrap(x);
      int col[2];
      for (int k = 0; k < 2; ++k)
        col[k] = std::clamp(static_cast<int>((x[k] - domain.lo[k]) / L[k] * cells), 0, cells - 1);
      double& t = top[static_cast<size_t>(col[0]) * cells + col[1]];
      t = std::max(t, x.z() + c.radius);
    }
  return std::accumulate(top.begin(), top.end(), 0.0) / static_cast<double>(top.size()) - bottom;
}

NetworkReport summarise(const std::vector<Chain>& chains, const Domain& domain, int cells) {
  NetworkReport r;
  r.fibres = static_cast<int>(chains.size());
  std::vector<double> contours;
  double shape = 0, weight = 0, mass = 0, solid = 0;
  int shaped = 0;
  for (const Chain& c : chains) {
    r.beads += static_cast<int64_t>(c.x.size());
    mass += c.mass;
    solid += c.solid_volume;
    double contour = 0;
    for (size_t k = 0; k + 1 < c.x.size(); ++k) {
      const Vec3 d = c.x[k + 1] - c.x[k];
      contour += d.norm();
      // Segment projected on xy, weighted by its projected length w: Σ d_i d_j / w.
      const double w = std::hypot(d.x(), d.y());
      if (w == 0) continue;
      r.a_xx += d.x() * d.x() / w;
      r.a_xy += d.x() * d.y() / w;
      r.a_yy += d.y() * d.y() / w;
      weight += w;
    }
    contours.push_back(contour);
    if (contour > 0) {
      shape += (c.x.back() - c.x.front()).norm() / contour;
      ++shaped;
    }
  }
  if (r.fibres == 0) return r;
  const double n = r.fibres;
  r.length_mean = std::accumulate(contours.begin(), contours.end(), 0.0) / n;
  double squares = 0;
  for (double c : contours) squares += (c - r.length_mean) * (c - r.length_mean);
  r.length_sd = n > 1 ? std::sqrt(squares / (n - 1)) : 0;
  r.shape_factor_mean = shaped > 0 ? shape / shaped : 0;
  if (weight > 0) {
    r.a_xx /= weight;
    r.a_xy /= weight;
    r.a_yy /= weight;
    const double half = std::hypot(0.5 * (r.a_xx - r.a_yy), r.a_xy), mid = 0.5 * (r.a_xx + r.a_yy);
    r.anisotropy = mid - half > 0 ? (mid + half) / (mid - half) : kInfinity;
    r.principal_angle = 0.5 * std::atan2(2 * r.a_xy, r.a_xx - r.a_yy);
  }
  r.basis_weight = mass / (domain.length().x() * domain.length().y());
  r.thickness = profile_thickness(chains, domain, cells);
  if (r.thickness > 0) {
    r.density = r.basis_weight / r.thickness;
    r.relative_density = r.density * solid / mass;
  }
  return r;
}

}  // namespace

double thickness_from_height_profile(const System& system, int cells) {
  return thickness_from_height_profile(system, system.scene().domain, cells);
}

double thickness_from_height_profile(const System& system, const Domain& box, int cells) {
  return profile_thickness(chains_of(system), box, cells);
}

NetworkReport report_network(const System& system, int height_cells) {
  const Scene& s = system.scene();
  NetworkReport r = summarise(chains_of(system), s.domain, height_cells);
  int64_t contacts = 0, bonds = 0;
  const NeighborList& pairs = system.neighbors();
  for (size_t n = 0; n < pairs.size(); ++n) {
    const int i = pairs.i[n], j = pairs.j[n];
    if (s.beads.fibre[i] != s.beads.fibre[j] && s.overlap(i, j) > 0) ++contacts;
  }
  for (size_t k = 0; k < s.bonds.size(); ++k) bonds += !s.bond_types[s.bonds.type[k]].fibre_bond;
  const double per_fibre = r.fibres > 0 ? 2.0 / r.fibres : 0;
  r.contacts_per_fibre = per_fibre * static_cast<double>(contacts);
  r.bonds_per_fibre = per_fibre * static_cast<double>(bonds);
  return r;
}

NetworkReport report_network(const std::vector<GeneratedFibre>& fibres,
                             const std::vector<Material>& materials, const Domain& domain,
                             int height_cells) {
  return summarise(chains_of(fibres, materials), domain, height_cells);
}

}  // namespace fibredem
