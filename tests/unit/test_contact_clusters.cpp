// The cluster finder on a hand-made contact graph ("the cluster finder is right on a
// hand-made contact graph").
#include "fibredem/analysis/contact_clusters.hpp"
#include <gtest/gtest.h>

using namespace fibredem;

TEST(ContactClusters, HandMadeGraph) {
  // Nodes 0..8. Cluster A = {0,1,2,3} spans bottom (0) to top (3); B = {4,5} touches the bottom
  // only; C = {6,7} touches nothing; node 8 is isolated (not a cluster).
  const std::vector<std::pair<int, int>> edges = {{0, 1}, {1, 2}, {2, 3}, {4, 5}, {6, 7}, {3, 1}};
  const std::vector<double> energy = {1, 2, 3, 4, 5, 6};
  std::vector<char> bottom(9, 0), top(9, 0);
  bottom[0] = bottom[4] = 1;
  top[3] = 1;
  top[8] = bottom[8] = 1;  // an isolated bead touching both is no cluster
  const ClusterStats st = contact_clusters(9, edges, energy, bottom, top);
  EXPECT_EQ(st.clusters, 3u);
  EXPECT_EQ(st.bridging, 1u);
  EXPECT_EQ(st.contacts, 6u);
  EXPECT_DOUBLE_EQ(st.contact_energy, 21.0);
  EXPECT_DOUBLE_EQ(st.bridging_energy, 1 + 2 + 3 + 6);
  EXPECT_DOUBLE_EQ(st.bridging_share(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(st.bridging_energy_share(), 12.0 / 21.0);
}

TEST(ContactClusters, ChainBetweenTwoWalls) {
  // Three spheres of different "fibres" stacked between a floor and a ceiling, all touching.
  System s;
  Material m;
  m.transverse_modulus = 1e9;
  s.edit().add_material(m);
  const double a = 1e-5;
  for (int k = 0; k < 3; ++k) s.edit().add_fibre({Vec3(0, 0, a + k * 1.98 * a)}, a, 0);
  PlaneWall floor, ceiling;
  floor.point = Vec3(0, 0, 0.01 * a);
  ceiling.point = Vec3(0, 0, 2 * a + 2 * 1.98 * a - 0.01 * a);
  ceiling.normal = -Vec3::UnitZ();
  s.edit().walls = {floor, ceiling};
  s.edit_contact().normal = NormalLaw::Linear;
  s.edit().domain.lo = Vec3::Constant(-1e-3);
  s.edit().domain.hi = Vec3::Constant(1e-3);
  s.set_up();
  const ClusterStats st = contact_clusters(s, 0, 1);
  EXPECT_EQ(st.clusters, 1u);
  EXPECT_EQ(st.bridging, 1u);
  EXPECT_EQ(st.contacts, 2u);
  EXPECT_DOUBLE_EQ(st.contacts_per_fibre, 4.0 / 3.0);
  EXPECT_NEAR(st.bridging_energy_share(), 1.0, 1e-15);
  // Linear law: U = ½ k_n δ², k_n = π E_t a*/2, a* = a for equal beads.
  const double kn = kPi * 1e9 * a / 2, delta = 0.02 * a;
  EXPECT_NEAR(st.contact_energy, 2 * 0.5 * kn * delta * delta, 1e-9 * st.contact_energy);
}
