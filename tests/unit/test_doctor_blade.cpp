// The generated doctor blade (docs/creping.md): the sharp wedge's six vertices, and a rounded tip
// whose vertices lie on the arc tangent to the face and the back, whose ends touch them, and
// whose lowest point lies blade_tip_lift above the sharp tip (within a facet's sag); a radius too
// large for the face is refused.
#include "fibredem/state/doctor_blade.hpp"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>

using namespace fibredem;

namespace {

Vec3 ray(double a) { return Vec3(-std::cos(a), 0, std::sin(a)); }

}  // namespace

TEST(DoctorBlade, SharpWedgeAndRoundedTip) {
  const double H = 1e-3, r = 20e-6, deg = kPi / 180;
  for (double pocket : {74 * deg, 90 * deg, 100 * deg}) {
    const Vec3 tip(2e-3, 0, -3e-6);
    const MeshWall sharp = doctor_blade_mesh({tip, pocket, H, 0}, -1e-3, 2e-3, 0);
    ASSERT_EQ(sharp.vertices.size(), 6u);
    ASSERT_EQ(sharp.faces.size(), 6u);
    EXPECT_EQ(sharp.centre, tip);
    EXPECT_LT(sharp.vertices[0].norm() - 1e-3, 1e-15);  // the tip at y0 − tip.y = −1 mm
    EXPECT_LT((sharp.vertices[2] - Vec3(0, -1e-3, 0) - H / std::sin(pocket) * ray(pocket)).norm(),
              1e-15);
    EXPECT_EQ(blade_tip_lift(pocket, 0), 0.0);

    const MeshWall round = doctor_blade_mesh({tip, pocket, H, r}, -1e-3, 2e-3, 0);
    const Vec3 face = ray(pocket), back = ray(pocket + kBladeWedge);
    const Vec3 c = r / std::sin(kBladeWedge / 2) * (face + back).normalized();
    const size_t arc = round.vertices.size() / 2 - 2;  // the arc's points, each at y0 and y1
    ASSERT_EQ(arc, 16u);                               // 15 facets of 10° over 150°
    double lowest = kInfinity;
    for (size_t k = 0; k < arc; ++k) {
      const Vec3 p = round.vertices[2 * k] - Vec3(0, -1e-3, 0);
      EXPECT_NEAR((p - c).norm(), r, 1e-12 * r) << k;
      lowest = std::min(lowest, p.z());
    }
    const Vec3 first = round.vertices[0] - Vec3(0, -1e-3, 0);
    const Vec3 last = round.vertices[2 * (arc - 1)] - Vec3(0, -1e-3, 0);
    EXPECT_LT(first.cross(face).norm(), 1e-12 * r);  // on the face's line, and on the back's
    EXPECT_LT(last.cross(back).norm(), 1e-12 * r);
    EXPECT_NEAR(first.norm(), r / std::tan(kBladeWedge / 2), 1e-12 * r);
    const double lift = blade_tip_lift(pocket, r), sag = r * (1 - std::cos(5 * deg));
    EXPECT_GE(lowest, lift - 1e-12 * r);
    EXPECT_LE(lowest, lift + sag);
    EXPECT_EQ(round.faces.size(), 2 * (arc - 1) + 6);
    // A radius whose arc would meet the face beyond its top (r / tan 15° ≥ H / sin α): refused.
    EXPECT_THROW(doctor_blade_mesh({tip, pocket, H, 0.3 * H}, -1e-3, 2e-3, 0), Error);
  }
}
