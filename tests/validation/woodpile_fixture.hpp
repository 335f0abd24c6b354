// A woodpile of crossed, bowed fibres on a wall under a top platen, for the bonded-network
// compression tests (bond sub-steps, the bond handover).
#pragma once
#include "fibredem/analysis/sample_geometry.hpp"
#include "fibredem/generate/fibre_bonding.hpp"
#include "fibredem/integrate/system.hpp"
#include "network_fixture.hpp"
#include <random>

namespace fibredem::testing {

// Four layers of three 20-bead fibres (a = 10 µm) in a periodic 0.4 mm box, along x and y in
// turn, each bowed by 5 µm and laid at random offsets; softwood of restitution 0.3, linear
// contacts with friction 0.3, damping 5000 /s as the quasi-static stages use. `bond`: bonded where they cross (gap ≤ 3 µm, E = 10 GPa as cases/demo's
// bond stage). Then a top platen on its highest bead and masses × 100.
struct Woodpile {
  System s;
  int top = -1;
  double h0 = 0, area = 0;
};

inline Woodpile woodpile(int substeps, bool bond = true) {
  const double a = 10e-6;
  Woodpile w;
  System& s = w.s;
  s.edit().add_material(softwood(0.3, 0.3));
  s.edit().domain.lo = Vec3(0, 0, -0.05e-3);
  s.edit().domain.hi = Vec3(0.4e-3, 0.4e-3, 0.4e-3);
  s.edit().domain.periodic[0] = s.edit().domain.periodic[1] = true;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int layer = 0; layer < 4; ++layer)
    for (int f = 0; f < 3; ++f) {
      const Vec3 along = layer % 2 ? Vec3::UnitY() : Vec3::UnitX();
      const Vec3 across = layer % 2 ? Vec3::UnitX() : Vec3::UnitY();
      const double offset = (f + 0.5 * u(rng)) * 0.4e-3 / 3, start = 0.4e-3 * u(rng);
      std::vector<Vec3> c;
      for (int k = 0; k < 20; ++k) {
        const double bow = 5e-6 * std::sin(kPi * k / 19);
        c.push_back((start + 1.99 * a * k) * along + offset * across +
                    Vec3(0, 0, a * 1.001 + layer * 2.2 * a + bow));
      }
      s.edit().add_fibre(c, a, 0);
    }
  PlaneWall floor;
  s.edit().walls = {floor};
  s.edit_contact().normal = NormalLaw::Linear;
  s.edit_contact().friction = true;
  s.edit_integration().global_damping = 5000;
  s.edit_integration().bond_substeps = substeps;
  s.set_up();
  if (bond) {
    BondingCriterion within;
    within.kind = BondingCriterion::Kind::WithinGap;
    within.gap = 3e-6;
    FibreBondSpec spec;
    spec.youngs_modulus = 10e9;
    spec.shear_modulus = 3.8e9;
    create_fibre_bonds(s, within, spec);
  }
  const SampleGeometry g = sample_geometry(s);
  w.h0 = g.top;
  w.area = g.area;
  w.top = add_top_platen(s, g.top, 0, 0);
  s.edit().scale_mass(100);
  s.set_up();
  return w;
}

}  // namespace fibredem::testing
