// OpenMP threading (dem/src/parallel/threads.hpp): a run is the same bit for bit at a
// given thread count, 1 and 2 threads agree to round-off (docs/benchmarks.md, "Threads"), the
// neighbour list does not depend on the threads, and integration.threads is a case key.
#include "fibredem/case/case_file.hpp"
#include "fibredem/integrate/system.hpp"
#include "layers_fixture.hpp"
#include <gtest/gtest.h>
#include <random>

using namespace fibredem;

namespace {

constexpr double kA = 10e-6;  // bead radius [m]
constexpr int kSteps = 60;    // few: on a busy machine a two-thread step may wait for a core

// Three layers of 36 straight fibres of 20 beads (ℓ = 2a, 2.1a apart), along x and y in turn,
// each layer 0.1a into the one below and 0.05a into the floor and into a platen moving down at
// 1 m/s: bonds, fibre–fibre contacts with friction, walls and damping from the first step, and
// enough pairs for every loop to run on two threads (parallel::kMinPerThread).
System network(int threads) {
  std::mt19937 rng(6);
  System s = fibredem::testing::crossed_layers(36, 75.6 * kA, kA, rng);
  s.edit_integration().local_damping = 0.05;
  s.edit_integration().threads = threads;
  s.set_up();
  return s;
}

size_t touching(const System& s) {
  size_t n = 0;
  for (size_t k = 0; k < s.neighbors().size(); ++k) {
    const int i = s.neighbors().i[k], j = s.neighbors().j[k];
    if (s.scene().domain.minimum_image(s.scene().beads.x[i] - s.scene().beads.x[j]).norm() <
        s.scene().beads.radius[i] + s.scene().beads.radius[j])
      ++n;
  }
  return n;
}

TEST(Threads, NeighbourListDoesNotDependOnThreads) {
  const System s = network(1);
  const ContactExclusion excluded{s.contact().exclusion_bonds, &s.scene().book.bonded_pairs};
  NeighborList one, two, three;
  one.skin = two.skin = three.skin = s.neighbors().skin;
  std::vector<int> order1, order2;
  one.build(s.scene().beads, s.scene().domain, excluded, false, &order1, 1);
  two.build(s.scene().beads, s.scene().domain, excluded, false, &order2, 2);
  three.build(s.scene().beads, s.scene().domain, excluded, false, nullptr, 3);
  ASSERT_GT(one.size(), 1500u);
  EXPECT_EQ(one.i, two.i);
  EXPECT_EQ(one.j, two.j);
  EXPECT_EQ(one.i, three.i);
  EXPECT_EQ(one.j, three.j);
  EXPECT_EQ(order1, order2);
}

TEST(Threads, TwoThreadsRepeatBitForBit) {
  System a = network(2), b = network(2);
  a.run(kSteps);
  b.run(kSteps);
  EXPECT_GT(touching(a), 300u);
  EXPECT_TRUE(a.scene().beads.x == b.scene().beads.x);
  EXPECT_TRUE(a.scene().beads.v == b.scene().beads.v);
  EXPECT_TRUE(a.scene().beads.w == b.scene().beads.w);
  EXPECT_TRUE(a.scene().beads.f == b.scene().beads.f);
  EXPECT_TRUE(a.scene().beads.t == b.scene().beads.t);
  for (size_t k = 0; k < a.scene().beads.size(); ++k)
    ASSERT_TRUE(a.scene().beads.q[k].coeffs() == b.scene().beads.q[k].coeffs()) << k;
  EXPECT_TRUE(a.neighbors().i == b.neighbors().i);
  EXPECT_TRUE(a.neighbors().shear == b.neighbors().shear);
  for (size_t w = 0; w < a.scene().walls.size(); ++w) {
    EXPECT_TRUE(a.scene().walls[w].force == b.scene().walls[w].force) << a.scene().walls[w].name;
    EXPECT_TRUE(a.scene().walls[w].shear == b.scene().walls[w].shear) << a.scene().walls[w].name;
  }
  const Energies ea = a.energies(), eb = b.energies();
  EXPECT_EQ(ea.strain(), eb.strain());
}

// The order of the force sums depends on the threads; their round-off grows over the run
// (after kSteps steps: 3.4e-16 a in position, 1.6e-14 of the top speed in velocity; 6.5e-14 a and
// 3.5e-12 after 200 steps, 5.5e-13 a and 1.5e-11 after 500).
TEST(Threads, OneAndTwoThreadsAgreeToRoundOff) {
  System one = network(1), two = network(2);
  one.run(kSteps);
  two.run(kSteps);
  ASSERT_GT(touching(one), 300u);
  EXPECT_EQ(touching(one), touching(two));
  double dx = 0, dv = 0, vmax = 0;
  for (size_t k = 0; k < one.scene().beads.size(); ++k) {
    dx = std::max(dx, (one.scene().beads.x[k] - two.scene().beads.x[k]).norm());
    dv = std::max(dv, (one.scene().beads.v[k] - two.scene().beads.v[k]).norm());
    vmax = std::max(vmax, one.scene().beads.v[k].norm());
  }
  EXPECT_LT(dx / kA, 1e-12);
  EXPECT_LT(dv / vmax, 1e-10);
  const double e1 = one.energies().strain(), e2 = two.energies().strain();
  EXPECT_NEAR(e1, e2, 1e-10 * e1);
  EXPECT_NEAR(one.scene().walls[1].force.z(), two.scene().walls[1].force.z(),
              1e-8 * std::fabs(one.scene().walls[1].force.z()));
}

TEST(Threads, CaseKey) {
  const std::string text = R"([domain]
lo = ["-1 mm", "-1 mm", "-1 mm"]
hi = ["1 mm", "1 mm", "1 mm"]
[materials.pulp]
[[fibres]]
material = "pulp"
radius = "10 um"
points = [[0, 0, 0], ["200 um", 0, 0]]
[integration]
threads = 2
[[stages]]
type = "dynamics"
duration = "1 us"
)";
  const Case c = parse_case(text, "case.toml");
  EXPECT_EQ(c.system.integration().threads, 2);
  EXPECT_EQ(*c.resolved["integration"]["threads"].value<int64_t>(), 2);
  EXPECT_EQ(parse_case(text.substr(0, text.find("[integration]")) +
                           text.substr(text.find("[[stages]]")),
                       "case.toml")
                .system.integration()
                .threads,
            0);
  EXPECT_THROW(parse_case(text.substr(0, text.find("threads = 2")) + "threads = -1" +
                              text.substr(text.find("threads = 2") + 11),
                          "case.toml"),
               Error);
}

}  // namespace
