// Scenes of fibres and spheres in a box periodic in x and y, for the threads and MPI tests.
#pragma once
#include "fibredem/integrate/system.hpp"
#include <random>

namespace fibredem::testing {

// An empty box of `size`, periodic in x and y, with one material: E = 30 GPa, G = 11.5 GPa (the
// defaults), E_t = 1.1 GPa and the given friction.
inline System periodic_box(const Vec3& size, double friction) {
  System s;
  Material m;
  m.transverse_modulus = 1.1e9;
  m.friction = friction;
  s.edit().add_material(m);
  s.edit().domain.lo = Vec3::Zero();
  s.edit().domain.hi = size;
  s.edit().domain.periodic[0] = s.edit().domain.periodic[1] = true;
  return s;
}

// Three layers of `per_layer` straight fibres of 20 beads of radius a (ℓ = 2a, centred at random
// along their length from `rng`, evenly across), along x and y in turn, in a box side × side ×
// 10 a; each layer 0.1 a into the one below and 0.05 a into the floor and into a platen moving
// down at 1 m/s; friction 0.3, linear contacts, gravity. Not set up.
inline System crossed_layers(int per_layer, double side, double a, std::mt19937& rng) {
  System s = periodic_box(Vec3(side, side, 10 * a), 0.3);
  const int layers = 3;
  const double pitch = side / per_layer, gap = 1.9 * a, z0 = 0.95 * a;
  std::uniform_real_distribution<double> along(0, side);
  for (int layer = 0; layer < layers; ++layer)
    for (int f = 0; f < per_layer; ++f) {
      const double centre = along(rng), across = (f + 0.5) * pitch, z = z0 + layer * gap;
      std::vector<Vec3> beads;
      for (int k = 0; k < 20; ++k) {
        const double p = centre + (k - 9.5) * 2 * a;
        beads.push_back(layer % 2 ? Vec3(across, p, z) : Vec3(p, across, z));
      }
      s.edit().add_fibre(beads, a, 0);
    }
  PlaneWall floor, platen;
  floor.name = "floor";
  platen.name = "platen";
  platen.point = Vec3(0, 0, 2 * z0 + (layers - 1) * gap);
  platen.normal = Vec3(0, 0, -1);
  platen.velocity = Vec3(0, 0, -1);
  s.edit().walls = {floor, platen};
  s.edit().gravity = Vec3(0, 0, -9.81);
  s.edit_contact().normal = NormalLaw::Linear;
  return s;
}

}  // namespace fibredem::testing
