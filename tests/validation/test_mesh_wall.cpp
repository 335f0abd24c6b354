// Triangle-mesh walls against plane walls and rigid-body kinematics: a sphere rolling down an
// inclined STL plane follows the plane wall's trajectory; a sphere crossing the edges and
// vertices of a flat mesh has one contact and the plane wall's trajectory; a bead sliding over a
// convex edge keeps one contact whose force (friction included) has no jump; a bead in a concave
// corner gets one contact per side, the two plane walls' forces; a rotating mesh carries its
// vertices and its contact points with the rigid motion. Each test states its tolerance and
// prints its figure on a "[ figure ]" line; docs/validation.md quotes them.
#include "fibredem/integrate/system.hpp"
#include "fibredem/io/stl.hpp"
#include "stl_fixture.hpp"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace fibredem;

namespace {

constexpr double kA = 0.5e-3;  // bead radius [m]
constexpr double kG = 9.81;

Material material(double mu) {
  Material m;
  m.name = "sphere";
  m.density = 1000;
  m.transverse_modulus = m.youngs_modulus = 1e7;
  m.poisson_ratio = 0.3;
  m.shear_modulus = m.youngs_modulus / (2 * (1 + m.poisson_ratio));
  m.restitution = 0.5;
  m.friction = mu;
  return m;
}

// A mesh wall of the given world-frame triangles, its centre the mean of the vertices.
MeshWall mesh_of(const TriangleMesh& t) {
  MeshWall m;
  m.name = "mesh";
  for (const Vec3& v : t.vertices) m.centre += v / static_cast<double>(t.vertices.size());
  for (const Vec3& v : t.vertices) m.vertices.push_back(v - m.centre);
  m.faces = t.faces;
  return m;
}

// The square [−L, L]² of the plane z = 0 in n × n cells of two triangles each, then turned by
// `turn` (world frame).
TriangleMesh square(double L, int n, const Mat3& turn = Mat3::Identity()) {
  TriangleMesh t;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      t.vertices.push_back(turn * Vec3(-L + 2 * L * i / n, -L + 2 * L * j / n, 0));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i;
      t.faces.push_back({v, v + 1, v + n + 2});
      t.faces.push_back({v, v + n + 2, v + n + 1});
    }
  return t;
}

// An ASCII STL of the mesh, read back as a case file's [[meshes]] would be.
TriangleMesh through_stl(const TriangleMesh& t, const std::string& name) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  fibredem::testing::write_ascii_stl(path, t.vertices, t.faces);
  return read_stl(path, 1.0);
}

// One bead on a wall: a plane wall (`mesh` false) or the mesh, same material, gravity, box.
System one_bead(const Vec3& x, const Vec3& v, const Vec3& gravity, double mu, bool mesh,
                const PlaneWall& plane, const MeshWall& triangles) {
  System s;
  const int mat = s.edit().add_material(material(mu));
  s.edit().domain.lo = Vec3(-20, -20, -20) * kA;
  s.edit().domain.hi = Vec3(20, 20, 20) * kA;
  s.edit().add_fibre({x}, kA, mat);
  s.edit().beads.v[0] = v;
  s.edit().gravity = gravity;
  if (mesh)
    s.edit().meshes.push_back(triangles);
  else
    s.edit().walls.push_back(plane);
  s.set_up();
  return s;
}

void figure(const std::string& text) { std::printf("[ figure   ] %s\n", text.c_str()); }
std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// A sphere started at rest 0.2 a above a plane of slope tan θ = 0.5 (μ = 0.2: it rolls), and
// started sliding over a flat mesh of 8 × 8 cells across its edges and vertices: the mesh gives
// the plane wall's trajectory within 10⁻⁹ a, with one contact at every step.
TEST(MeshWall, SphereOnAnInclinedStlPlaneFollowsThePlaneWall) {
  const double th = std::atan(0.5);
  const Mat3 turn = Eigen::AngleAxisd(-th, Vec3::UnitY()).toRotationMatrix();
  PlaneWall plane;
  plane.normal = turn * Vec3::UnitZ();
  const MeshWall mesh = mesh_of(through_stl(square(15 * kA, 2, turn), "fibrenet_incline.stl"));
  const Vec3 x0 = 1.2 * kA * plane.normal;
  System p = one_bead(x0, Vec3::Zero(), Vec3(0, 0, -kG), 0.2, false, plane, mesh);
  System m = one_bead(x0, Vec3::Zero(), Vec3(0, 0, -kG), 0.2, true, plane, mesh);
  ASSERT_EQ(m.kernel_description(), "hertz/friction + meshes");
  double worst = 0, worst_force = 0;
  size_t most = 0;
  while (p.scene().time < 0.04) {
    p.step_once();
    m.step_once();
    worst = std::max(worst, (p.scene().beads.x[0] - m.scene().beads.x[0]).norm());
    worst_force =
        std::max(worst_force, (p.scene().walls[0].force - m.scene().meshes[0].force).norm() /
                                  (kG * p.scene().beads.mass[0]));
    most = std::max(most, m.scene().meshes[0].contacts.size());
  }
  const double travelled = (p.scene().beads.x[0] - x0).norm();
  figure("mesh wall: sphere rolling " + g(travelled / kA) +
         " radii down an STL incline: largest distance to the plane wall's trajectory " +
         g(worst / kA) + " a, force difference " + g(worst_force) + " mg");
  EXPECT_GT(travelled, 3 * kA);
  EXPECT_LT(worst, 1e-9 * kA);
  EXPECT_LT(worst_force, 1e-6);
  EXPECT_EQ(most, 1u);
}

TEST(MeshWall, SphereAcrossTheEdgesAndVerticesOfAFlatMeshHasOneContact) {
  PlaneWall plane;
  const MeshWall mesh = mesh_of(square(15 * kA, 8));
  // Along the cells' diagonals, through the vertices, sliding then rolling.
  const Vec3 x0(-12 * kA, -12 * kA, 0.9999 * kA), v0(0.05, 0.05, 0);
  System p = one_bead(x0, v0, Vec3(0, 0, -kG), 0.2, false, plane, mesh);
  System m = one_bead(x0, v0, Vec3(0, 0, -kG), 0.2, true, plane, mesh);
  double worst = 0;
  size_t most = 0, fewest = 1;
  for (int n = 0; n < 40000; ++n) {
    p.step_once();
    m.step_once();
    worst = std::max(worst, (p.scene().beads.x[0] - m.scene().beads.x[0]).norm());
    most = std::max(most, m.scene().meshes[0].contacts.size());
    if (n > 1000) fewest = std::min(fewest, m.scene().meshes[0].contacts.size());
  }
  const double travelled = (p.scene().beads.x[0] - x0).norm();
  figure("mesh wall: sphere crossing " + g(travelled / kA) +
         " radii of a flat 8 x 8 mesh: largest distance to the plane wall's trajectory " +
         g(worst / kA) + " a");
  EXPECT_GT(travelled, 8 * kA);  // across several cells
  EXPECT_LT(worst, 1e-9 * kA);
  EXPECT_EQ(most, 1u);
  EXPECT_EQ(fewest, 1u);
}

// A ridge along y: two faces sloping down by 20° from x = 0. A kinematic bead slides across at
// height 0.98 a above the ridge (μ = 0.3): one contact at every step it touches, no step changes
// the force by more than 1 % of its largest value (a second contact at the edge would change it
// by tens of percent), and past the spring's build-up the friction stays at μ F_n within 1 %
// (a history lost at the edge would drop it there).
TEST(MeshWall, BeadSlidingOverAConvexEdgeKeepsOneContinuousContact) {
  const double s = std::tan(20 * kPi / 180), L = 10 * kA;
  TriangleMesh roof;
  roof.vertices = {Vec3(-L, -L, -s * L), Vec3(0, -L, 0),      Vec3(0, L, 0),
                   Vec3(-L, L, -s * L),  Vec3(L, -L, -s * L), Vec3(L, L, -s * L)};
  roof.faces = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
  PlaneWall unused;
  System m = one_bead(Vec3(-3 * kA, 0, 0.98 * kA), Vec3(0.02, 0, 0), Vec3::Zero(), 0.3, true,
                      unused, mesh_of(roof));
  m.edit().beads.make_kinematic(0);
  m.edit_integration().dt = 5e-6;  // a kinematic bead sets no step
  m.edit_integration().auto_dt = false;
  m.set_up();
  double largest = 0, jump = 0, least_friction = kInfinity, most_friction = 0;
  size_t most = 0;
  Vec3 last = Vec3::Zero();
  int touching = 0;
  while (m.scene().beads.x[0].x() < 3 * kA) {
    m.step_once();
    const MeshWall& w = m.scene().meshes[0];
    most = std::max(most, w.contacts.size());
    if (w.contacts.size() == 0) continue;
    largest = std::max(largest, w.force.norm());
    if (last.norm() > 0) jump = std::max(jump, (w.force - last).norm());
    last = w.force;
    // Sliding at the Coulomb limit once the spring has built up (a few tens of steps).
    const double fn = std::fabs(w.force.dot(w.contacts.normal[0]));
    const double ft = (w.force - w.force.dot(w.contacts.normal[0]) * w.contacts.normal[0]).norm();
    if (++touching > 100 && fn > 0.01 * largest) {
      least_friction = std::min(least_friction, ft / (0.3 * fn));
      most_friction = std::max(most_friction, ft / (0.3 * fn));
    }
  }
  figure("mesh wall: bead sliding over a convex edge: " + g(touching) +
         " steps in contact, largest force change in a step " + g(jump / largest) +
         " of the largest force, friction " + g(least_friction) + " to " + g(most_friction) +
         " of mu F_n");
  EXPECT_GT(touching, 1000);
  EXPECT_EQ(most, 1u);
  EXPECT_LT(jump, 0.01 * largest);
  EXPECT_GT(least_friction, 0.99);  // the history carried across the edge
  EXPECT_LT(most_friction, 1 + 1e-9);
}

// A bead held 0.01 a into the floor and the side of an L-shaped mesh: two contacts, whose force is
// the two plane walls' within 10⁻¹² of it.
TEST(MeshWall, BeadInAConcaveCornerGetsOneContactPerSide) {
  const double L = 10 * kA;
  TriangleMesh corner;
  corner.vertices = {Vec3(0, -L, 0), Vec3(L, -L, 0), Vec3(L, L, 0),
                     Vec3(0, L, 0),  Vec3(0, -L, L), Vec3(0, L, L)};
  corner.faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};
  PlaneWall floor, side;
  side.normal = Vec3::UnitX();
  const Vec3 x(0.99 * kA, 0.3 * kA, 0.99 * kA);
  System m = one_bead(x, Vec3::Zero(), Vec3::Zero(), 0.3, true, floor, mesh_of(corner));
  System p = one_bead(x, Vec3::Zero(), Vec3::Zero(), 0.3, false, floor, mesh_of(corner));
  p.edit().walls.push_back(side);
  p.set_up();
  m.compute_forces();
  p.compute_forces();
  const Vec3 fm = m.scene().beads.f[0], fp = p.scene().beads.f[0];
  figure("mesh wall: bead in a concave corner: " + g(m.scene().meshes[0].contacts.size()) +
         " contacts, force difference to two plane walls " + g((fm - fp).norm() / fp.norm()));
  EXPECT_EQ(m.scene().meshes[0].contacts.size(), 2u);
  EXPECT_LT((fm - fp).norm(), 1e-12 * fp.norm());
}

// A square plate turning about x at 2 rad/s: after 5000 steps its vertices are the exact rotation
// of the initial ones (10⁻¹² of the plate's size), and a bead then placed 0.01 a into it feels the
// force of a plane wall with the turned normal moving at the plate's velocity ω × (q − c) at the
// contact point q (10⁻¹⁰: the round-off of the rotation, over δ/a = 0.01), and the plate the
// torque (q − c) × (−F).
TEST(MeshWall, RotatingMeshCarriesItsVerticesAndContactPointsRigidly) {
  const double L = 10 * kA, omega = 2, dt = 1e-5;
  MeshWall plate = mesh_of(square(L, 1));
  plate.angular_velocity = Vec3(omega, 0, 0);
  PlaneWall unused;
  System turning = one_bead(Vec3(0, 0, 18 * kA), Vec3::Zero(), Vec3::Zero(), 0.3, true, unused,
                            plate);  // the bead out of reach
  turning.edit().beads.make_kinematic(0);
  turning.edit_integration().dt = dt;
  turning.edit_integration().auto_dt = false;
  turning.set_up();
  turning.run(5000);
  const MeshWall& turned = turning.scene().meshes[0];
  const Mat3 R = Eigen::AngleAxisd(omega * 5000 * dt, Vec3::UnitX()).toRotationMatrix();
  double worst = 0;
  for (const Vec3& v : plate.vertices)
    worst = std::max(worst, (turned.to_world(v) - (plate.centre + R * v)).norm());
  EXPECT_LT(worst, 1e-12 * L);

  const Vec3 n = R * Vec3::UnitZ();
  const Vec3 q = plate.centre + R * Vec3(0.2 * L, 0.6 * L, 0);  // off the axis
  const Vec3 x = q + 0.99 * kA * n;
  PlaneWall plane;
  plane.point = q;
  plane.normal = n;
  plane.velocity = turned.angular_velocity.cross(q - turned.centre);
  System m = one_bead(x, Vec3::Zero(), Vec3::Zero(), 0.3, true, plane, turned);
  System p = one_bead(x, Vec3::Zero(), Vec3::Zero(), 0.3, false, plane, turned);
  for (System* s : {&m, &p}) {
    s->edit().beads.make_kinematic(0);
    s->edit_integration().dt = dt;
    s->edit_integration().auto_dt = false;
    s->set_up();
    s->compute_forces();
  }
  const Vec3 fm = m.scene().beads.f[0], fp = p.scene().beads.f[0];
  const Vec3 torque = (q - turned.centre).cross(-fp);
  figure("mesh wall: rotated plate after 5000 steps: vertex error " + g(worst / L) +
         " L; contact force difference to the moving plane wall " +
         g((fm - fp).norm() / fp.norm()));
  ASSERT_GT(std::hypot(fp.dot(R * Vec3::UnitX()), fp.dot(R * Vec3::UnitY())), 0)
      << "no tangential force: the plate's velocity did not reach the contact";
  EXPECT_LT((fm - fp).norm(), 1e-10 * fp.norm());
  EXPECT_LT((m.scene().meshes[0].torque - torque).norm(), 1e-9 * torque.norm());
}

}  // namespace
