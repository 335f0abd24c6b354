// The creping doctor blade as a mesh wall (docs/creping.md): a 30° wedge across the CD width whose
// face rises from the tip at the pocket angle to the Yankee surface and whose back lies 30°
// further round, the tip sharp or rounded by a circular arc tangent to both (a worn or honed
// blade's tip radius).
#pragma once
#include "fibredem/state/mesh_wall.hpp"

namespace fibredem {

struct DoctorBlade {
  Vec3 tip;               // where the planes of the face and the back meet [m]
  double pocket;          // angle between the face and the surface ahead of the tip [rad]
  double height;          // of the face's top above the tip [m]
  double tip_radius = 0;  // [m]; 0: a sharp tip
};

// The wedge's opening angle.
inline constexpr double kBladeWedge = kPi / 6;

// The blade's mesh across y0 ≤ y ≤ y1 (x along MD, z up, y along CD), its centre at the tip. A
// rounded tip is an arc of facets of at most 10° each between the points where it touches the face
// and the back, r / tan(θ/2) from the tip; an Error when that is beyond the face's top.
MeshWall doctor_blade_mesh(const DoctorBlade& b, double y0, double y1, int material);

// How far the lowest point of the tip lies above `tip`: 0 for a sharp tip, r (cos ψ / sin(θ/2) − 1)
// for a rounded one, θ the wedge angle and ψ the angle of the wedge's bisector from the vertical,
// so that a blade touching the surface z0 has its tip at z0 minus this.
double blade_tip_lift(double pocket, double tip_radius);

}  // namespace fibredem
