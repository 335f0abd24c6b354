// Furnish → one fibre: length distributions, curl, kinks, twist, orientation (docs/forming.md,
// "Fibre generation"; thesis §4.1–4.2: curl, kinks and twist are the beads' relative positions
// and orientations in the bonds' reference state).
#include "fibredem/generate/furnish.hpp"
#include "fibredem/state/bead_spacing.hpp"
#include "fibredem/integrate/system.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

double Random::uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

// Marsaglia & Bray (1964) polar method; the second value of each pair is kept for the next call.
double Random::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2 * uniform() - 1;
    v = 2 * uniform() - 1;
    s = u * u + v * v;
  } while (s >= 1 || s == 0);
  const double f = std::sqrt(-2 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

double GeneratedFibre::spacing() const {
  return centres.size() > 1 ? (centres[1] - centres[0]).norm() : 0.0;
}

double GeneratedFibre::contour_length() const {
  return spacing() * static_cast<double>(centres.size() - 1);
}

double GeneratedFibre::volume() const { return kPi * radius * radius * contour_length(); }

namespace {

void check(bool ok, const Furnish& f, const std::string& what) {
  if (!ok) throw Error(fmt::format("furnish '{}': {}", f.name, what));
}

void validate(const Furnish& f, double spacing) {
  const LengthDistribution& d = f.length;
  check(f.width > 0, f, fmt::format("width {:.4g} m must be > 0", f.width));
  check(within_bead_spacing(spacing, f.width / 2), f,
        fmt::format("bead_spacing {:.4g} m must be in (0, width = 2a = {:.4g} m]", spacing,
                    f.width));
  check(f.shape_factor >= 0.5 && f.shape_factor <= 1, f,
        fmt::format("shape_factor {:.4g} must be in [0.5, 1]", f.shape_factor));
  check(f.kinks >= 0, f, fmt::format("kinks {} must be ≥ 0", f.kinks));
  check(f.kink_angle >= 0 && f.kink_angle < kPi, f,
        fmt::format("kink_angle {:.4g} rad must be in [0, π)", f.kink_angle));
  check(std::isfinite(f.twist), f, "twist must be finite");
  check(f.anisotropy > 0 && std::isfinite(f.anisotropy), f,
        fmt::format("anisotropy {:.4g} must be > 0 (1 = isotropic)", f.anisotropy));
  check(f.inclination_sd >= 0, f,
        fmt::format("inclination_sd {:.4g} rad must be ≥ 0", f.inclination_sd));
  check(d.max >= std::max(d.min, spacing), f,
        fmt::format("length range [{:.4g}, {:.4g}] m is empty (the shortest fibre is 2 beads, "
                    "{:.4g} m)",
                    d.min, d.max, spacing));
  switch (d.kind) {
    case LengthDistribution::Kind::Fixed:
      check(d.mean >= std::max(d.min, spacing) && d.mean <= d.max, f,
            fmt::format("length {:.4g} m must be in [{:.4g}, {:.4g}] m", d.mean,
                        std::max(d.min, spacing), d.max));
      break;
    case LengthDistribution::Kind::Normal:
    case LengthDistribution::Kind::LogNormal:
      check(d.mean > 0 && d.sd >= 0, f,
            fmt::format("length mean {:.4g} m must be > 0 and sd {:.4g} m ≥ 0", d.mean, d.sd));
      break;
    case LengthDistribution::Kind::Table:
      check(!d.lengths.empty() && d.lengths.size() == d.weights.size(), f,
            "the length table needs as many weights as lengths, at least one");
      check(std::all_of(d.weights.begin(), d.weights.end(), [](double w) { return w >= 0; }) &&
                std::any_of(d.weights.begin(), d.weights.end(), [](double w) { return w > 0; }),
            f, "length table weights must be ≥ 0 with at least one > 0");
      break;
  }
}

// One draw of L, before truncation. Log-normal from the mean m and standard deviation s of L:
// σ² = ln(1 + s²/m²), μ = ln m − σ²/2, L = exp(μ + σZ).
double draw_untruncated(const LengthDistribution& d, Random& random) {
  switch (d.kind) {
    case LengthDistribution::Kind::Fixed:
      return d.mean;
    case LengthDistribution::Kind::Normal:
      return d.mean + d.sd * random.normal();
    case LengthDistribution::Kind::LogNormal: {
      const double s2 = std::log1p(d.sd * d.sd / (d.mean * d.mean));
      return std::exp(std::log(d.mean) - s2 / 2 + std::sqrt(s2) * random.normal());
    }
    case LengthDistribution::Kind::Table: {
      double total = 0;
      for (double w : d.weights) total += w;
      double u = random.uniform() * total;
      for (size_t k = 0; k < d.weights.size(); ++k)
        if ((u -= d.weights[k]) < 0) return d.lengths[k];
      return d.lengths.back();
    }
  }
  return d.mean;
}

// Truncation to [max(min, ℓ), max] by rejection.
double draw_length(const Furnish& f, double spacing, Random& random) {
  const double lo = std::max(f.length.min, spacing), hi = f.length.max;
  for (int k = 0; k < 1000000; ++k) {
    const double L = draw_untruncated(f.length, random);
    if (L >= lo && L <= hi) return L;
  }
  throw Error(
      fmt::format("furnish '{}': almost none of the length distribution lies in "
                  "[{:.4g}, {:.4g}] m",
                  f.name, lo, hi));
}

// Turning angle β between consecutive segments of a circular arc of m chords whose shape
// factor is S: |Σ_i e^{iψ_i}| / m = sin(mβ/2) / (m sin(β/2)) = S, decreasing on β ∈ [0, 2π/m].
double arc_turning_angle(double S, int m) {
  if (m < 2 || S >= 1) return 0;
  double lo = 0, hi = 2 * kPi / m;
  for (int it = 0; it < 100; ++it) {
    const double b = 0.5 * (lo + hi);
    (std::sin(m * b / 2) / (m * std::sin(b / 2)) > S ? lo : hi) = b;
  }
  return 0.5 * (lo + hi);
}

// In-plane angle φ with ⟨cos²φ⟩/⟨sin²φ⟩ = R: the direction (R cos ψ, sin ψ), ψ uniform, i.e. an
// isotropic set stretched by R along x — the axial wrapped Cauchy distribution with
// ρ = (R − 1)/(R + 1) (Mardia & Jupp 2000); ⟨cos²φ⟩ = R/(R + 1).
double draw_in_plane_angle(double R, Random& random) {
  const double psi = 2 * kPi * random.uniform();
  return std::atan2(std::sin(psi), R * std::cos(psi));
}

// Beads of one fibre more than `gap` bonds apart closer than 2a (minimum image). Bead j' lies
// within |j' − j| ℓ of bead j, so after a distance d the next ⌊(d − 2a)/ℓ⌋ beads are skipped.
bool self_overlaps(const std::vector<Vec3>& x, double a, double spacing, size_t gap,
                   const Domain& domain) {
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = i + gap + 1; j < x.size();) {
      const double d = domain.minimum_image(x[j] - x[i]).norm();
      if (d < 2 * a) return true;
      j += 1 + static_cast<size_t>((d - 2 * a) / spacing * (1 - 1e-12));
    }
  return false;
}

// Bead frames of a planar curve whose segment i points at angle psi[i] in the local xy plane,
// turned into the world by R: body x along the bead's tangent, carried from bead to bead by the
// minimal rotation (for a planar curve, about the plane's normal z), then turned about the
// tangent by twist × arc length: q_k = R · Rz(tangent angle of bead k) · Rx(τ k ℓ).
std::vector<Quat> bead_frames(const std::vector<double>& psi, const Mat3& R, double twist,
                              double spacing) {
  const size_t m = psi.size();
  std::vector<Quat> q(m + 1);
  const Quat world(R);
  for (size_t k = 0; k <= m; ++k) {
    const double tangent = k == 0 ? psi[0] : k == m ? psi[m - 1] : 0.5 * (psi[k - 1] + psi[k]);
    q[k] = (world * Eigen::AngleAxisd(tangent, Vec3::UnitZ()) *
            Eigen::AngleAxisd(twist * spacing * static_cast<double>(k), Vec3::UnitX()))
               .normalized();
  }
  return q;
}

}  // namespace

GeneratedFibre make_fibre(const Furnish& f, int furnish_index, const Domain& domain,
                          Random& random) {
  const double a = f.width / 2, spacing = f.bead_spacing > 0 ? f.bead_spacing : 2 * a;
  validate(f, spacing);
  const double slab = domain.length().z() - 2 * a;
  check(slab >= 0, f,
        fmt::format("the slab ({:.4g} m high) is thinner than the fibre width",
                    domain.length().z()));
  const double L = draw_length(f, spacing, random);
  const int m = std::max(1, static_cast<int>(std::lround(L / spacing)));  // segments
  const double beta = arc_turning_angle(f.shape_factor, m);
  const int kinks = std::min(f.kinks, m - 1);
  // Beads within 2a along a straight fibre (and always those ≤ 2 bonds apart) may touch.
  const size_t gap =
      std::max<size_t>(2, static_cast<size_t>(std::ceil(2 * a / spacing * (1 - 1e-12))));

  std::vector<double> psi(m);
  std::vector<int> interior(m - 1);
  for (int k = 0; k < m - 1; ++k) interior[k] = k + 1;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    // Planar curve in the local xy plane: a circular arc (curl, on a random side) with kinks
    // of ±kink_angle at distinct random interior beads; then its chord is turned onto x.
    const double side = random.uniform() < 0.5 ? -1 : 1;
    for (int i = 0; i < m; ++i) psi[i] = side * beta * (i - 0.5 * (m - 1));
    for (int k = 0; k < kinks; ++k) {
      std::swap(interior[k], interior[k + static_cast<int>(random.uniform() * (m - 1 - k))]);
      const double turn = (random.uniform() < 0.5 ? -1 : 1) * f.kink_angle;
      for (int i = interior[k]; i < m; ++i) psi[i] += turn;
    }
    Vec3 chord = Vec3::Zero();
    for (int i = 0; i < m; ++i) chord += Vec3(std::cos(psi[i]), std::sin(psi[i]), 0);
    const double gamma = std::atan2(chord.y(), chord.x());
    for (double& p : psi) p -= gamma;

    // Chord direction d at in-plane angle φ and inclination θ; the curl plane holds d and the
    // horizontal h ⟂ d, so an uninclined fibre lies flat.
    const double phi = draw_in_plane_angle(f.anisotropy, random);
    double theta;
    do theta = f.inclination_sd * random.normal();
    while (std::fabs(theta) >= kPi / 2);
    const Vec3 d(std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), std::sin(theta));
    const Vec3 h(-std::sin(phi), std::cos(phi), 0);
    Mat3 R;
    R << d, h, d.cross(h);

    GeneratedFibre fibre;
    fibre.radius = a;
    fibre.material = f.material;
    fibre.furnish = furnish_index;
    fibre.centres.assign(m + 1, Vec3::Zero());
    for (int i = 0; i < m; ++i)
      fibre.centres[i + 1] =
          fibre.centres[i] + spacing * (R * Vec3(std::cos(psi[i]), std::sin(psi[i]), 0));
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& c : fibre.centres) centroid += c / static_cast<double>(m + 1);
    double zmin = kInfinity, zmax = -kInfinity;
    for (Vec3& c : fibre.centres) {
      c -= centroid;
      zmin = std::min(zmin, c.z());
      zmax = std::max(zmax, c.z());
    }
    if (zmax - zmin > slab || self_overlaps(fibre.centres, a, spacing, gap, domain)) continue;
    fibre.orientations = bead_frames(psi, R, f.twist, spacing);
    return fibre;
  }
  throw Error(
      fmt::format("furnish '{}': a fibre {:.4g} m long could not be shaped to fit a slab "
                  "{:.4g} m high without crossing itself (or its periodic image) in "
                  "1000 tries; check kinks, kink_angle, inclination_sd and the sample "
                  "size",
                  f.name, m * spacing, domain.length().z()));
}

std::vector<int> add_to_system(System& system, const std::vector<GeneratedFibre>& fibres) {
  std::vector<int> ids;
  ids.reserve(fibres.size());
  for (const GeneratedFibre& g : fibres) {
    const int first = static_cast<int>(system.scene().beads.size());
    const size_t first_bond = system.scene().bonds.size();
    ids.push_back(system.edit().add_fibre(g.centres, g.radius, g.material));
    for (size_t k = 0; k < g.orientations.size(); ++k)
      system.edit().beads.q[first + k] = g.orientations[k];
    // The fibre's bonds are the last ones; re-add them so Bonds::add takes the twisted frames
    // as their reference state.
    struct Made {
      int i, j, type;
      int64_t gid;
    };
    std::vector<Made> made;
    Bonds& b = system.edit().bonds;
    for (size_t k = first_bond; k < b.size(); ++k)
      made.push_back({b.i[k], b.j[k], b.type[k], b.gid[k]});
    while (b.size() > first_bond) b.remove(b.size() - 1);
    for (const Made& e : made)
      b.add(e.i, e.j, e.gid, e.type,
            system.scene().domain.minimum_image(system.scene().beads.x[e.j] -
                                                system.scene().beads.x[e.i]),
            system.scene().beads.q[e.i], system.scene().beads.q[e.j]);
  }
  return ids;
}

}  // namespace fibredem
