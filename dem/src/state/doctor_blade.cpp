#include "fibredem/state/doctor_blade.hpp"
#include <cmath>
#include <fmt/format.h>

namespace fibredem {

namespace {

// In the x–z plane: the unit vector at angle a from −x toward +z, (−cos a, 0, sin a).
Vec3 ray(double a) { return Vec3(-std::cos(a), 0, std::sin(a)); }

}  // namespace

double blade_tip_lift(double pocket, double r) {
  if (r <= 0) return 0;
  const Vec3 m = (ray(pocket) + ray(pocket + kBladeWedge)).normalized();  // into the wedge
  // The arc's centre lies r / sin(θ/2) along the bisector; its lowest point r below the centre.
  return r * (m.z() / std::sin(0.5 * kBladeWedge) - 1);
}

MeshWall doctor_blade_mesh(const DoctorBlade& b, double y0, double y1, int material) {
  MeshWall m;
  m.name = "blade";
  m.material = material;
  m.centre = b.tip;
  const Vec3 face = ray(b.pocket), back = ray(b.pocket + kBladeWedge);
  const double along = b.height / std::sin(b.pocket);
  const double half = 0.5 * kBladeWedge, r = b.tip_radius, touch = r / std::tan(half);
  if (touch >= along)
    throw Error(fmt::format(
        "the doctor blade's tip_radius {:.4g} m leaves no blade face: its arc meets the face "
        "{:.4g} m up it, beyond the face's length {:.4g} m (blade height {:.4g} m)",
        r, touch, along, b.height));
  // The tip's profile in the x–z plane, from the face to the back: the tip itself, or the arc
  // from where it touches the face round the outside of the wedge to where it touches the back.
  std::vector<Vec3> tip;
  if (r > 0) {
    const Vec3 bisector = (face + back).normalized();
    const Vec3 c = b.tip + r / std::sin(half) * bisector;
    const Vec3 from = (b.tip + touch * face - c) / r;  // the face's outer normal
    const double sweep = kPi - kBladeWedge;
    const int n = static_cast<int>(std::ceil(sweep / (kPi / 18) - 1e-9));  // facets of ≤ 10°
    // R_y(a) turns `from` toward −bisector for a of the sign of (from × −bisector)_y.
    const double sign = from.cross(-bisector).y() > 0 ? 1 : -1;
    for (int k = 0; k <= n; ++k) {
      const double a = sign * sweep * k / n;
      tip.push_back(c + r * Vec3(from.x() * std::cos(a) + from.z() * std::sin(a), 0,
                                 -from.x() * std::sin(a) + from.z() * std::cos(a)));
    }
  } else {
    tip = {b.tip};
  }
  // Vertices: the tip's points, the face's top, the back's top, each at y0 and y1.
  const auto add = [&](const Vec3& p) {
    m.vertices.push_back(Vec3(p.x(), y0, p.z()) - b.tip);
    m.vertices.push_back(Vec3(p.x(), y1, p.z()) - b.tip);
  };
  for (const Vec3& p : tip) add(p);
  add(b.tip + along * face);
  add(b.tip + along * back);
  const int last = 2 * static_cast<int>(tip.size()) - 2, top_face = last + 2, top_back = last + 4;
  m.faces = {{0, 1, top_face + 1},
             {0, top_face + 1, top_face},  // the face
             {last, top_back, top_back + 1},
             {last, top_back + 1, last + 1}};  // the back
  for (int k = 0; k < last; k += 2) {          // the tip's arc
    m.faces.push_back({k, k + 1, k + 3});
    m.faces.push_back({k, k + 3, k + 2});
  }
  m.faces.push_back({top_face, top_face + 1, top_back + 1});  // the top
  m.faces.push_back({top_face, top_back + 1, top_back});
  return m;
}

}  // namespace fibredem
