// Forming's `generate` stage: fibres drawn from the furnish mix until the basis weight (or count)
// is met, then random sequential placement free of overlaps in the slab, periodic in x and y
// (thesis §4.2: fibres placed at random in a 3D space whose height sets the consistency).
#include "fibredem/generate/furnish.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

Domain FormingSpec::domain() const {
  Domain d;
  d.lo = Vec3(0, 0, z0);
  d.hi = Vec3(size_x, size_y, z1);
  d.periodic[0] = d.periodic[1] = true;
  return d;
}

namespace {

// Cell grid of the placed beads (linked lists: head per cell, next per bead); cells are at least
// the largest contact distance wide, so a bead's overlaps lie in its own and adjacent cells.
class BeadGrid {
 public:
  BeadGrid(const Domain& domain, double min_cell, size_t expected_beads) : domain_(domain) {
    const Vec3 L = domain.length();
    const double cell =
        std::max(min_cell, std::cbrt(L.prod() / static_cast<double>(expected_beads)));
    for (int k = 0; k < 3; ++k) {
      n_[k] = std::max(1, static_cast<int>(L[k] / cell));
      width_[k] = L[k] / n_[k];
    }
    head_.assign(static_cast<size_t>(n_[0]) * n_[1] * n_[2], -1);
  }

  // True if a bead of radius r at x (wrapped) keeps ≥ r + r_j from every placed bead j.
  bool free(const Vec3& x, double r) const {
    int c[3], lo[3], hi[3];
    cell_of(x, c);
    for (int k = 0; k < 3; ++k) {
      const bool all = domain_.periodic[k] && n_[k] < 3;  // every cell is adjacent
      lo[k] = all ? 0 : domain_.periodic[k] ? c[k] - 1 : std::max(0, c[k] - 1);
      hi[k] = all ? n_[k] - 1 : domain_.periodic[k] ? c[k] + 1 : std::min(n_[k] - 1, c[k] + 1);
    }
    for (int i = lo[0]; i <= hi[0]; ++i)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int k = lo[2]; k <= hi[2]; ++k)
          for (int b = head_[index(i, j, k)]; b >= 0; b = next_[b]) {
            const double d = r + radius_[b];
            if (domain_.minimum_image(x - x_[b]).squaredNorm() < d * d) return false;
          }
    return true;
  }

  void insert(const Vec3& x, double r) {
    int c[3];
    cell_of(x, c);
    const int cell = index(c[0], c[1], c[2]);
    x_.push_back(x);
    radius_.push_back(r);
    next_.push_back(head_[cell]);
    head_[cell] = static_cast<int>(x_.size()) - 1;
  }

 private:
  void cell_of(const Vec3& x, int c[3]) const {
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<int>(std::floor((x[k] - domain_.lo[k]) / width_[k])), 0,
                        n_[k] - 1);
  }
  int index(int i, int j, int k) const {
    auto wrap = [](int c, int n) { return ((c % n) + n) % n; };
    return (wrap(i, n_[0]) * n_[1] + wrap(j, n_[1])) * n_[2] + k;
  }

  Domain domain_;
  int n_[3];
  double width_[3];
  std::vector<int> head_, next_;
  std::vector<Vec3> x_;
  std::vector<double> radius_;
};

double fibre_mass(const GeneratedFibre& f, const std::vector<Material>& materials) {
  return materials[f.material].density * f.volume();
}

void validate(const FormingSpec& spec, const std::vector<Material>& materials) {
  if (!(spec.size_x > 0 && spec.size_y > 0))
    throw Error(
        fmt::format("sample size {:.4g} m × {:.4g} m must be > 0", spec.size_x, spec.size_y));
  if (!(spec.z1 > spec.z0))
    throw Error(fmt::format("slab z1 = {:.4g} m must be above z0 = {:.4g} m", spec.z1, spec.z0));
  if ((spec.basis_weight > 0) == (spec.fibre_count > 0) || spec.basis_weight < 0 ||
      spec.fibre_count < 0)
    throw Error("give exactly one of basis_weight (> 0) and fibre_count (> 0)");
  if (spec.furnishes.empty()) throw Error("the forming spec has no furnish");
  if (spec.max_tries < 1) throw Error("max_tries must be ≥ 1");
  double total = 0;
  for (const Furnish& f : spec.furnishes) {
    if (f.material < 0 || f.material >= static_cast<int>(materials.size()))
      throw Error(fmt::format("furnish '{}': material {} does not exist", f.name, f.material));
    if (!(materials[f.material].density > 0))
      throw Error(fmt::format("furnish '{}': material '{}' needs a density > 0", f.name,
                              materials[f.material].name));
    if (!(f.fraction >= 0)) throw Error(fmt::format("furnish '{}': fraction must be ≥ 0", f.name));
    total += f.fraction;
  }
  if (!(total > 0)) throw Error("the furnish fractions sum to 0");
}

// The density asked for, for the error that says the slab cannot hold it.
std::string too_dense(const FormingSpec& spec, double mass, double volume,
                      const std::string& what) {
  const double slab = spec.size_x * spec.size_y * (spec.z1 - spec.z0);
  return fmt::format(
      "{}: the slab is too dense — the fibres fill {:.3g} % of the slab "
      "({:.4g} m × {:.4g} m × {:.4g} m high), a consistency of {:.4g} kg/m³ "
      "(g/L); raise the slab height z1 − z0 or lower the basis weight or fibre count",
      what, 100 * volume / slab, spec.size_x, spec.size_y, spec.z1 - spec.z0, mass / slab);
}

// Fibres from the mix: each next fibre comes from the furnish furthest below its mass share.
// With a basis weight, fibres are added while the mass M < M_target; the fibre that would
// cross the target is kept only if that leaves M closer to it, so |M − M_target| ≤ m_last / 2.
std::vector<GeneratedFibre> draw_fibres(const FormingSpec& spec,
                                        const std::vector<Material>& materials,
                                        const Domain& domain, Random& random) {
  const double target = spec.basis_weight * spec.size_x * spec.size_y;
  const double slab = spec.size_x * spec.size_y * (spec.z1 - spec.z0);
  double fractions = 0;
  for (const Furnish& f : spec.furnishes) fractions += f.fraction;
  std::vector<double> furnish_mass(spec.furnishes.size(), 0.0);
  std::vector<GeneratedFibre> fibres;
  double mass = 0, volume = 0;
  while (spec.fibre_count > 0 ? static_cast<int>(fibres.size()) < spec.fibre_count
                              : mass < target) {
    size_t pick = 0;
    double deficit = -kInfinity;
    for (size_t k = 0; k < spec.furnishes.size(); ++k) {
      const double d = spec.furnishes[k].fraction / fractions * mass - furnish_mass[k];
      if (spec.furnishes[k].fraction > 0 && d > deficit) {
        deficit = d;
        pick = k;
      }
    }
    GeneratedFibre f = make_fibre(spec.furnishes[pick], static_cast<int>(pick), domain, random);
    const double m = fibre_mass(f, materials);
    if (spec.fibre_count == 0 && mass + m > target && mass + m - target >= target - mass) break;
    mass += m;
    furnish_mass[pick] += m;
    volume += f.volume();
    if (volume > slab) throw Error(too_dense(spec, mass, volume, "the fibres cannot all fit"));
    fibres.push_back(std::move(f));
  }
  if (fibres.empty())
    throw Error(
        fmt::format("basis weight {:.4g} g/m² is less than half the mass of one fibre over "
                    "the {:.4g} m × {:.4g} m sample: no fibre was made",
                    spec.basis_weight * 1e3, spec.size_x, spec.size_y));
  return fibres;
}

}  // namespace

std::vector<GeneratedFibre> generate_network(const FormingSpec& spec,
                                             const std::vector<Material>& materials) {
  validate(spec, materials);
  const Domain domain = spec.domain();
  Random random(spec.seed);
  std::vector<GeneratedFibre> fibres = draw_fibres(spec, materials, domain, random);

  double amax = 0, mass = 0, volume = 0;
  size_t beads = 0;
  for (const GeneratedFibre& f : fibres) {
    amax = std::max(amax, f.radius);
    beads += f.centres.size();
    mass += fibre_mass(f, materials);
    volume += f.volume();
  }
  BeadGrid grid(domain, 2 * amax, beads);
  std::vector<Vec3> wrapped;
  for (size_t n = 0; n < fibres.size(); ++n) {
    GeneratedFibre& f = fibres[n];
    double zmin = kInfinity, zmax = -kInfinity;
    for (const Vec3& c : f.centres) {
      zmin = std::min(zmin, c.z());
      zmax = std::max(zmax, c.z());
    }
    // The centroid (at the origin) goes to a uniform point of the box with every bead inside
    // [z0 + a, z1 − a]; make_fibre guaranteed that this range is not empty.
    const double zlo = domain.lo.z() + f.radius - zmin;
    const double zspan = std::max(0.0, domain.hi.z() - f.radius - zmax - zlo);
    bool placed = false;
    for (int attempt = 0; attempt < spec.max_tries && !placed; ++attempt) {
      const Vec3 shift(spec.size_x * random.uniform(), spec.size_y * random.uniform(),
                       zlo + zspan * random.uniform());
      wrapped.clear();
      placed = true;
      for (const Vec3& c : f.centres) {
        wrapped.push_back(c + shift);
        domain.wrap(wrapped.back());
        if (!grid.free(wrapped.back(), f.radius)) {
          placed = false;
          break;
        }
      }
      if (!placed) continue;
      for (size_t k = 0; k < f.centres.size(); ++k) {
        f.centres[k] += shift;
        grid.insert(wrapped[k], f.radius);
      }
    }
    if (!placed)
      throw Error(too_dense(spec, mass, volume,
                            fmt::format("fibre {} of {} (furnish '{}', {:.4g} m long) found no "
                                        "place without overlap in {} tries",
                                        n + 1, fibres.size(), spec.furnishes[f.furnish].name,
                                        f.contour_length(), spec.max_tries)));
  }
  return fibres;
}

}  // namespace fibredem
