// Plane walls with prescribed velocity (or held still), frictional, using the contact law of the
// scene with the wall's material. The force the beads exert on each wall is recorded.
#pragma once
#include "fibredem/types.hpp"

namespace fibredem {

// An embossing pattern on a wall: bumps on a square lattice of `pitch`, or ridges along y every
// `pitch` in x, each of profile h(r) = H (1 − (r/R)²)² for r < R (smooth, C¹), protruding from
// the plane toward the domain. r is the in-plane distance to the nearest lattice point (bumps)
// or ridge line (ridges), measured from the pattern origin `point` (periodic with the pitch).
struct WallPattern {
  enum class Kind { None, Bumps, Ridges };
  Kind kind = Kind::None;
  double height = 0;  // H [m]
  double radius = 0;  // R [m]
  double pitch = 0;   // [m]
  // Protrusion h and its gradient (∂h/∂x, ∂h/∂y) at in-plane offset (dx, dy) from the origin.
  double protrusion(double dx, double dy, double& hx, double& hy) const;
};

struct PlaneWall {
  std::string name;
  Vec3 point = Vec3::Zero();     // a point of the plane, now [m] (moves with `velocity`)
  Vec3 normal = Vec3::UnitZ();   // unit normal pointing into the domain
  Vec3 velocity = Vec3::Zero();  // prescribed velocity [m/s]; stages may change it
  int material = 0;
  Vec3 force = Vec3::Zero();  // total force of the beads on the wall, last step [N]
  std::vector<Vec3> shear;    // tangential history per bead (friction only)
  WallPattern pattern;        // flat unless an embossing pattern is set (normal must be ±z)
};

}  // namespace fibredem
