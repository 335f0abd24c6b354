// The dense-mat branch of the segment drag in the embedded flow (docs/coupling.md, (G9)-(G10)):
// the permeability of fixed random mats of straight fibres against the correlations of fibrous
// media, its independence of the grid that measures the mat, and the dilute limit (a fibre alone
// sees no mat).
#include "fibredem/interactions/embedded_flow.hpp"
#include "fibredem/interactions/mat_fraction.hpp"
#include "fibredem/integrate/system.hpp"
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <random>

using namespace fibredem;

namespace {

constexpr double kA = 10e-6;    // [m], fibre radius
constexpr double kBox = 1e-3;   // [m], the periodic cube
constexpr double kMu = 1.8e-5;  // [Pa s], air
constexpr double kU = 7.5e-3;   // [m/s], superficial: Re = 2 a rho U / mu = 0.01

enum class Orientation { Planar, Isotropic };

// Straight fibres of length `length` (beads at spacing <= 2a) at uniform random centres and
// orientations (in the x-y plane, or isotropic) in a cube periodic on every axis, added until the
// beads' volume reaches `phi` of the cube; overlaps are allowed (no contacts).
System random_mat(double phi, double length, Orientation o, unsigned seed,
                  double thickness = kBox) {
  System s;
  Material m;
  m.density = 1500;
  const int mat = s.edit().add_material(m);
  s.edit().domain.lo = Vec3::Zero();
  s.edit().domain.hi = Vec3::Constant(kBox);
  for (bool& p : s.edit().domain.periodic) p = true;
  s.edit().domain.periodic[2] = thickness == kBox;  // a thinner sheet: closed in z
  s.edit_contact().normal = NormalLaw::None;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const int segments = static_cast<int>(std::ceil(length / (2 * kA)));
  double volume = 0;
  while (volume < phi * kBox * kBox * thickness) {
    const Vec3 c(kBox * u(rng), kBox * u(rng), 0.5 * (kBox - thickness) + thickness * u(rng));
    const double azimuth = 2 * M_PI * u(rng);
    const double cos_polar = o == Orientation::Planar ? 0 : 2 * u(rng) - 1;
    const double sin_polar = std::sqrt(1 - cos_polar * cos_polar);
    const Vec3 t(sin_polar * std::cos(azimuth), sin_polar * std::sin(azimuth), cos_polar);
    std::vector<Vec3> beads;
    for (int k = 0; k <= segments; ++k)
      beads.push_back(c + (k * length / segments - length / 2) * t);
    const int first = static_cast<int>(s.scene().beads.size());
    s.edit().add_fibre(beads, kA, mat);
    for (size_t i = first; i < s.scene().beads.size(); ++i)
      volume += s.scene().beads.mass[i] / m.density;
  }
  return s;
}

double solid_fraction(const System& s) {
  double v = 0;
  for (double mass : s.scene().beads.mass) v += mass / 1500;
  return v / std::pow(kBox, 3);
}

// k = μ U / G [m²] for the superficial velocity U along `dir` through the fixed mat, G = Σ F·dir / V
// the drag per volume of the embedded flow.
double permeability(const System& s, const Vec3& dir, EmbeddedFlow flow) {
  flow.velocity = kU * dir;
  flow.viscosity = kMu;
  flow.buoyancy = false;
  Scene scene = s.scene();
  for (Vec3& f : scene.beads.f) f.setZero();
  const std::function<const Scene&()> whole = [&scene]() -> const Scene& { return scene; };
  embedded_flow_hook(scene, flow).apply({scene, 0.0, scene.beads.size(), whole});
  double drag = 0;
  for (const Vec3& f : scene.beads.f) drag += f.dot(dir);
  return kMu * kU / (drag / std::pow(kBox, 3));
}

// Drummond & Tahir (1984), square arrays: k / a² along and across the fibres.
double drummond_tahir_parallel(double phi) {
  return (-std::log(phi) - 1.476 + 2 * phi - phi * phi / 2) / (4 * phi);
}
double drummond_tahir_transverse(double phi) {
  return (-std::log(phi) - 1.476 + 2 * phi - 1.774 * phi * phi + 4.076 * std::pow(phi, 3)) /
         (8 * phi);
}
// Davies (1952), filter media (random planar fibres, flow across them, 0.006 < φ < 0.3):
// Δp = μ U H 64 φ^1.5 (1 + 56 φ³) / d².
double davies(double phi) { return 1 / (16 * std::pow(phi, 1.5) * (1 + 56 * std::pow(phi, 3))); }
// Jackson & James (1986), isotropic 3-D networks.
double jackson_james(double phi) { return 3 / (20 * phi) * (-std::log(phi) - 0.931); }
// A planar random mat along its plane: half its fibres' resistance along, half across them
// (Jackson & James' orientation average), with Drummond & Tahir's arrays.
double planar_in_plane(double phi) {
  return 2 / (1 / drummond_tahir_parallel(phi) + 1 / drummond_tahir_transverse(phi));
}

}  // namespace

// φ_o is the other fibres' solid fraction only: zero along a fibre alone (its drag is then the
// slender body's to the bit); for two fibres, fibre A's φ_o is what fibre B alone spreads there
// (tolerance 1e-10 absolute for φ_o up to 0.02: φ_o is a difference of sums, resolved to 1e-9 of
// the whole solid fraction there).
TEST(MatDrag, AFibreSeesOnlyTheOthers) {
  System two = random_mat(1e-9, 0.5e-3, Orientation::Isotropic, 3);  // stops after one fibre
  ASSERT_EQ(two.scene().beads.fibre.back(), 0);
  fibrecfd::VoidFractionGrid grid(Vec3::Zero(), Vec3::Constant(kBox), {20, 20, 20},
                                  {true, true, true});
  fill_solid_volume(two.scene(), grid);
  for (double phi : mat_solid_fraction(two.scene(), grid)) EXPECT_EQ(phi, 0.0);
  EmbeddedFlow with, without;
  without.mat = false;
  EXPECT_EQ(permeability(two, Vec3::UnitZ(), with), permeability(two, Vec3::UnitZ(), without));

  std::vector<Vec3> b;  // fibre B: across A's middle, 30 µm above it
  const Vec3 mid = two.scene().beads.x[12] + Vec3(0, 0, 30e-6);
  for (int k = -12; k <= 12; ++k) b.push_back(mid + k * 2 * kA * Vec3(1, 1, 0).normalized());
  two.edit().add_fibre(b, kA, 0);
  fill_solid_volume(two.scene(), grid);
  const std::vector<double> phi = mat_solid_fraction(two.scene(), grid);
  fibrecfd::VoidFractionGrid only_b = grid;
  only_b.clear();
  const Scene& sc = two.scene();
  for (size_t i = 0; i < sc.beads.size(); ++i)
    if (sc.beads.fibre[i] == 1) only_b.add_bead(sc.beads.x[i], sc.beads.mass[i] / 1500);
  const std::vector<double> eps_b = only_b.void_fractions();
  int near = 0;
  for (size_t k = 0; k < sc.bonds.size(); ++k) {
    if (sc.beads.fibre[sc.bonds.i[k]] != 0) continue;
    const Vec3 x = 0.5 * (sc.beads.x[sc.bonds.i[k]] + sc.beads.x[sc.bonds.j[k]]);
    const double expected = 1 - only_b.interpolate(eps_b, x);
    EXPECT_NEAR(phi[sc.bonds.gid[k]], expected, 1e-10) << k;
    near += expected > 1e-3;
  }
  EXPECT_GT(near, 5);  // B is close enough to matter
}

// The permeability of random mats of fibres (a = 10 µm, 0.5 mm and 1 mm long) at Re = 0.01,
// flow across a planar mat against Davies' filter media, along it against Drummond & Tahir's
// arrays averaged over the orientations, an isotropic network against Jackson & James; within
// 30 % each (the spread of these correlations among themselves; a forming user needs the
// vacuum within 20–30 %). The errors of the dilute segment law alone are printed beside.
TEST(MatDrag, PermeabilityOfRandomMatsMatchesFibrousMedia) {
  struct Case {
    Orientation o;
    Vec3 dir;
    double (*reference)(double);
    const char* name;
  };
  const Case cases[] = {{Orientation::Planar, Vec3::UnitZ(), davies, "planar, across (Davies)"},
                        {Orientation::Planar, Vec3::UnitX(), planar_in_plane,
                         "planar, along (Drummond-Tahir)"},
                        {Orientation::Isotropic, Vec3::UnitZ(), jackson_james,
                         "isotropic (Jackson-James)"}};
  EmbeddedFlow mat, dilute;
  dilute.mat = false;
  for (const Case& c : cases)
    for (double length : {0.5e-3, 1e-3})
      for (double target : {0.02, 0.05, 0.1}) {
        const System s = random_mat(target, length, c.o, 7);
        const double phi = solid_fraction(s), k_ref = c.reference(phi) * kA * kA;
        const double error = permeability(s, c.dir, mat) / k_ref - 1;
        const double before = permeability(s, c.dir, dilute) / k_ref - 1;
        std::printf("%-32s L = %.1f mm, phi = %.4f: k/a^2 = %.3f, error %+.3f (dilute law %+.3f)\n",
                    c.name, length * 1e3, phi, (1 + error) * k_ref / (kA * kA), error, before);
        EXPECT_LT(std::abs(error), 0.30) << c.name << " phi " << phi << " L " << length;
      }
}

// The same mat measured on grids of half and twice the default cell edges, in x and y and in z:
// the permeability within 5 % (φ = 0.05, planar, flow across).
TEST(MatDrag, PermeabilityIndependentOfTheMatGrid) {
  const System s = random_mat(0.05, 0.5e-3, Orientation::Planar, 11);
  const double k0 = permeability(s, Vec3::UnitZ(), EmbeddedFlow{});
  for (auto [cell, cell_z] : {std::pair{0.05e-3, 25e-6}, std::pair{0.2e-3, 25e-6},
                              std::pair{0.1e-3, 12.5e-6}, std::pair{0.1e-3, 50e-6}}) {
    EmbeddedFlow f;
    f.mat_cell = cell;
    f.mat_cell_z = cell_z;
    const double k = permeability(s, Vec3::UnitZ(), f);
    std::printf("mat cells %.3f mm in x, y and %.4f mm in z: k / k(default) = %.4f\n", cell * 1e3,
                cell_z * 1e3, k / k0);
    EXPECT_NEAR(k / k0, 1.0, 0.05) << cell << " " << cell_z;
  }
}

// A sheet 0.15 mm thick (φ = 0.1, planar, flow across it) in a box closed in z: its permeability
// μ U H / Δp, Δp the drag per area, against Davies' within 30 % with the default mat grid (cells
// of 0.1 mm in x and y, 25 µm in z), and within 5 % of a grid twice as fine in z. Printed for
// coarser cells in z: a kernel as thick as the sheet dilutes its solid fraction with the empty
// space above and below.
TEST(MatDrag, ThinSheet) {
  const double thickness = 0.15e-3;
  const System s = random_mat(0.1, 0.5e-3, Orientation::Planar, 5, thickness);
  double volume = 0;
  for (double mass : s.scene().beads.mass) volume += mass / 1500;
  const double phi = volume / (kBox * kBox * thickness);
  const auto sheet = [&](double cell_z) {
    EmbeddedFlow f;
    f.mat_cell_z = cell_z;
    const double k = permeability(s, Vec3::UnitZ(), f) * thickness / kBox;
    std::printf("sheet %.2f mm, phi %.4f, mat cell z %.4f mm: k/a^2 = %.3f (Davies %.3f)\n",
                thickness * 1e3, phi, cell_z * 1e3, k / (kA * kA), davies(phi));
    return k;
  };
  for (double coarse : {0.1e-3, 0.05e-3}) sheet(coarse);
  const double k = sheet(EmbeddedFlow{}.mat_cell_z), finer = sheet(EmbeddedFlow{}.mat_cell_z / 2);
  EXPECT_LT(std::abs(k / (davies(phi) * kA * kA) - 1), 0.30);
  EXPECT_NEAR(k / finer, 1.0, 0.05);
}
