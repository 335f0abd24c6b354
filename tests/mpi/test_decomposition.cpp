// The DEM on several MPI ranks (dem/src/integrate/distributed_run.hpp, docs/parallel.md): ctest
// runs this binary on 1, 2 and 3 ranks; every rank steps the same scene alone and distributed
// and compares.
#include "fibredem/integrate/system.hpp"
#include "fibredem/interactions/embedded_flow.hpp"
#include "fibredem/io/output.hpp"
#include "fibredem/parallel/communicator.hpp"
#include "../validation/layers_fixture.hpp"
#include <gtest/gtest.h>
#include <cmath>
#include <map>
#include <random>

using namespace fibredem;

namespace {

constexpr double kA = 10e-6;  // bead radius [m]

// Three layers of 24 fibres of 20 beads along x and y in turn, periodic in x and y, between a
// floor and a platen moving down at 1 m/s, every bead with a random velocity of up to 1 m/s:
// bonds and contacts with friction across every subdomain boundary and the periodic ones, walls
// with history, damping, a list build every few tens of steps (skin 0.1 a), and bonds that break
// (a strength of 0.03 % strain in tension).
System network(Scheme scheme) {
  std::mt19937 rng(6);
  System s = fibredem::testing::crossed_layers(24, 60 * kA, kA, rng);
  std::uniform_real_distribution<double> speed(-1, 1);
  for (Vec3& v : s.edit().beads.v) v = Vec3(speed(rng), speed(rng), 0.3 * speed(rng));
  for (BondType& t : s.edit().bond_types) t.Fr0 = t.kn * 3e-4 * 2 * kA;
  s.edit_contact().skin = 0.1 * kA;
  s.edit_integration().scheme = scheme;
  s.edit_integration().local_damping = 0.05;
  s.edit_integration().threads = 1;
  s.set_up();
  return s;
}

// The largest distance between the beads of equal gid, over the bead radius.
double largest_gap(const System& a, const System& b) {
  std::map<int64_t, Vec3> at;
  for (size_t k = 0; k < a.scene().beads.size(); ++k)
    at[a.scene().beads.gid[k]] = a.scene().beads.x[k];
  double d = 0;
  for (size_t k = 0; k < b.scene().beads.size(); ++k)
    d = std::max(d, (at.at(b.scene().beads.gid[k]) - b.scene().beads.x[k]).norm());
  return d / kA;
}

class Decomposition : public ::testing::TestWithParam<Scheme> {};

// Bit-identical to one process is out of reach (the force sums run in another order), so: the
// same trajectories to round-off over 600 steps in three runs, the same list builds, the same
// bonds failing at the same steps, the same wall forces.
TEST_P(Decomposition, SameTrajectoriesAsOneProcess) {
  const parallel::Communicator world = parallel::Communicator::world();
  System alone = network(GetParam()), ranks = network(GetParam());
  ranks.distribute(world);
  for (int run = 0; run < 3; ++run) {
    alone.run(200);
    ranks.run(200);
    SCOPED_TRACE(::testing::Message() << "after " << 200 * (run + 1) << " steps");
    EXPECT_EQ(alone.scene().step, ranks.scene().step);
    EXPECT_LT(largest_gap(alone, ranks), 1e-10);
    EXPECT_EQ(alone.neighbors().builds, ranks.neighbors().builds);
    ASSERT_EQ(alone.scene().broken_bonds.size(), ranks.scene().broken_bonds.size());
    for (size_t k = 0; k < alone.scene().broken_bonds.size(); ++k) {
      EXPECT_EQ(alone.scene().broken_bonds[k].bond_gid, ranks.scene().broken_bonds[k].bond_gid);
      EXPECT_EQ(alone.scene().broken_bonds[k].time, ranks.scene().broken_bonds[k].time);
    }
    for (size_t w = 0; w < 2; ++w) {
      const Vec3 f1 = alone.scene().walls[w].force, f2 = ranks.scene().walls[w].force;
      EXPECT_LT((f1 - f2).norm(), 1e-8 * f1.norm()) << alone.scene().walls[w].name;
    }
  }
  EXPECT_GT(alone.neighbors().builds, 8);
  EXPECT_GT(alone.scene().broken_bonds.size(), 5u);
  const double e1 = alone.energies().strain(), e2 = ranks.energies().strain();
  EXPECT_NEAR(e1, e2, 1e-9 * e1);
  if (world.rank() == 0)
    std::printf("%d ranks: %lld list builds, %zu bonds broken, largest gap %.3g a\n", world.size(),
                static_cast<long long>(alone.neighbors().builds), alone.scene().broken_bonds.size(),
                largest_gap(alone, ranks));
}

// Threads inside ranks (hybrid): two threads on every rank, the same trajectories.
TEST(DecompositionHybrid, TwoThreadsOnEveryRank) {
  const parallel::Communicator world = parallel::Communicator::world();
  System alone = network(Scheme::SymplecticEuler), ranks = network(Scheme::SymplecticEuler);
  ranks.edit_integration().threads = 2;
  ranks.set_up();
  ranks.distribute(world);
  alone.run(300);
  ranks.run(300);
  EXPECT_LT(largest_gap(alone, ranks), 1e-10);
  EXPECT_EQ(alone.scene().broken_bonds.size(), ranks.scene().broken_bonds.size());
}

// Bond sub-steps on ranks (four per step, the impulse method): the ghosts forwarded after every
// sub-step, failures in a sub-step applied on every rank, the step's bond forces and mean
// velocities migrating with their beads. The network comes apart faster on the longer step (558
// failures in the first 200 steps), which amplifies round-off: the gap grows about five-fold every
// 200 steps, from 4e-12 to 6e-11 a on 2 ranks and 1.2e-10 a on 3 (tolerance 1e-9 a).
TEST(DecompositionSubsteps, BondSubstepsAsOneProcess) {
  const parallel::Communicator world = parallel::Communicator::world();
  auto substepped = [] {
    System s = network(Scheme::SymplecticEuler);
    s.edit_integration().local_damping = 0;  // not with sub-steps
    s.edit_integration().global_damping = 2000;
    s.edit_integration().bond_substeps = 4;
    s.set_up();
    return s;
  };
  System alone = substepped(), ranks = substepped();
  ranks.distribute(world);
  for (int run = 0; run < 3; ++run) {
    alone.run(200);
    ranks.run(200);
    SCOPED_TRACE(::testing::Message() << "after " << 200 * (run + 1) << " steps");
    EXPECT_LT(largest_gap(alone, ranks), 1e-9);
    EXPECT_EQ(alone.neighbors().builds, ranks.neighbors().builds);
    ASSERT_EQ(alone.scene().broken_bonds.size(), ranks.scene().broken_bonds.size());
    for (size_t k = 0; k < alone.scene().broken_bonds.size(); ++k)
      EXPECT_EQ(alone.scene().broken_bonds[k].time, ranks.scene().broken_bonds[k].time);
  }
  EXPECT_GT(alone.neighbors().builds, 8);
  EXPECT_GT(alone.scene().broken_bonds.size(), 5u);
  if (world.rank() == 0)
    std::printf(
        "%d ranks, 4 bond sub-steps: %lld list builds, %zu bonds broken, largest gap %.3g a\n",
        world.size(), static_cast<long long>(alone.neighbors().builds),
        alone.scene().broken_bonds.size(), largest_gap(alone, ranks));
}

// A force hook on ranks: the fibre network in water flowing down at 0.1 m/s with its dense-mat
// branch, the mat's solid fraction measured on the whole scene every 20 steps. The same
// trajectories, and the drag summed over the ranks equal to one process's; a hook that adds
// forces to given beads is refused on more than one rank.
TEST(DecompositionHooks, EmbeddedFlowAsOneProcess) {
  const parallel::Communicator world = parallel::Communicator::world();
  System alone = network(Scheme::SymplecticEuler), ranks = network(Scheme::SymplecticEuler),
         dry = network(Scheme::SymplecticEuler);
  EmbeddedFlow water;
  water.velocity = Vec3(0, 0, -0.1);
  water.density = 1000;
  water.viscosity = 1e-3;
  water.mat_refresh = 20 * alone.dt();
  Vec3 drag_alone, drag_ranks;
  alone.push_force_hook(embedded_flow_hook(alone.scene(), water, &drag_alone));
  ranks.push_force_hook(embedded_flow_hook(ranks.scene(), water, &drag_ranks));
  ranks.distribute(world);
  for (int run = 0; run < 3; ++run) {
    alone.run(100);
    ranks.run(100);
    dry.run(100);
    world.sum(drag_ranks.data(), 3);
    SCOPED_TRACE(::testing::Message() << "after " << 100 * (run + 1) << " steps");
    EXPECT_LT(largest_gap(alone, ranks), 1e-10);
    EXPECT_LT((drag_alone - drag_ranks).norm(), 1e-9 * drag_alone.norm());
  }
  EXPECT_GT(largest_gap(alone, dry), 1e-4);  // the drag moves the fibres
  EXPECT_EQ(alone.scene().broken_bonds.size(), ranks.scene().broken_bonds.size());
  if (world.rank() == 0)
    std::printf("%d ranks: drag %.6g N, largest gap %.3g a (from the dry run %.3g a)\n",
                world.size(), drag_alone.z(), largest_gap(alone, ranks), largest_gap(alone, dry));
  if (!world.distributed()) return;
  System loaded = network(Scheme::SymplecticEuler);
  loaded.push_force_hook({[](const HookStep& h) { h.scene.beads.f[0].z() -= 1e-6; }});
  loaded.distribute(world);
  try {
    loaded.run(1);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("do not run on more than one rank yet"), std::string::npos)
        << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Schemes, Decomposition,
                         ::testing::Values(Scheme::SymplecticEuler, Scheme::VelocityVerlet));

// An instability found on one rank ends the run on every rank with that rank's message.
TEST(DecompositionErrors, AnInstabilityOnOneRankStopsEveryRank) {
  const parallel::Communicator world = parallel::Communicator::world();
  System s = network(Scheme::SymplecticEuler);
  s.distribute(world);
  s.edit_integration().check_every = 1;
  s.set_up();
  s.drive().beads.v[17] = Vec3(1e6, 0, 0);
  try {
    s.run(5);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unstable at step 1"), std::string::npos) << e.what();
  }
}

// Two layers of spheres between a floor and a platen, 1 % into each other and into the walls,
// the lower layer sliding at +10 m/s and the upper one at −10 m/s in a box periodic in x and y of
// 20 a: every bead crosses the subdomain boundaries many times, carrying its wall histories and
// the histories of the pairs it slides in. Every bead also moves at `sideways` in y.
System sliding_layers(int columns = 5, double upper_speed = -10, bool jitter = false, int rows = 5,
                      double sideways = 0) {
  System s = fibredem::testing::periodic_box(Vec3(20 * kA, 20 * kA, 6 * kA), 0.5);
  for (int layer = 0; layer < 2; ++layer)
    for (int ix = 0; ix < columns; ++ix)
      for (int iy = 0; iy < rows; ++iy) {
        // With `jitter`, y a little off the rows (0.01 a per bead): no two beads share a coordinate.
        const double y = (4 * iy + 2 + (jitter ? 0.01 * (ix + 5 * iy + 25 * layer) : 0)) * kA;
        const Vec3 x((4 * ix + 1 + layer) * kA, y, (0.99 + 1.98 * layer) * kA);
        const int b = static_cast<int>(s.scene().beads.size());
        s.edit().add_fibre({x}, kA, 0);
        s.edit().beads.v[b] = Vec3(layer ? upper_speed : 10, sideways, 0);
      }
  PlaneWall floor, platen;
  floor.name = "floor";
  platen.name = "platen";
  platen.point = Vec3(0, 0, 3.96 * kA);
  platen.normal = Vec3(0, 0, -1);
  s.edit().walls = {floor, platen};
  s.edit_contact().normal = NormalLaw::Hertz;
  s.edit_integration().threads = 1;
  s.set_up();
  return s;
}

TEST(DecompositionMigration, HistoriesTravelWithTheBeads) {
  const parallel::Communicator world = parallel::Communicator::world();
  System alone = sliding_layers(), ranks = sliding_layers();
  ranks.distribute(world);
  const int steps = static_cast<int>(std::ceil(20 * kA / 10 / alone.dt()));  // a box length
  for (int run = 0; run < 4; ++run) {
    alone.run(steps / 4);
    ranks.run(steps / 4);
    EXPECT_LT(largest_gap(alone, ranks), 1e-10);
    for (size_t w = 0; w < 2; ++w) {
      const Vec3 f1 = alone.scene().walls[w].force, f2 = ranks.scene().walls[w].force;
      EXPECT_LT((f1 - f2).norm(), 1e-9 * f1.norm());
      // The wall histories, by bead gid.
      std::map<int64_t, Vec3> wall;
      for (size_t k = 0; k < alone.scene().beads.size(); ++k)
        wall[alone.scene().beads.gid[k]] = alone.scene().walls[w].shear[k];
      size_t held = 0;
      for (size_t k = 0; k < ranks.scene().beads.size(); ++k) {
        const Vec3 ref = wall.at(ranks.scene().beads.gid[k]);
        EXPECT_LT((ranks.scene().walls[w].shear[k] - ref).norm(), 1e-9 * kA);
        held += ref.norm() > 0;
      }
      EXPECT_EQ(held, 25u);
    }
    // The pair histories, by the pair's gids.
    std::map<std::pair<int64_t, int64_t>, Vec3> history;
    const NeighborList& l1 = alone.neighbors();
    const Beads& b1 = alone.scene().beads;
    for (size_t k = 0; k < l1.size(); ++k) {
      const int64_t a = b1.gid[l1.i[k]], b = b1.gid[l1.j[k]];
      history[{std::min(a, b), std::max(a, b)}] = a < b ? l1.shear[k] : Vec3(-l1.shear[k]);
    }
    const NeighborList& l2 = ranks.neighbors();
    const Beads& b2 = ranks.scene().beads;
    size_t sliding = 0;
    for (size_t k = 0; k < l2.size(); ++k) {
      const int64_t a = b2.gid[l2.i[k]], b = b2.gid[l2.j[k]];
      const Vec3 h = a < b ? l2.shear[k] : Vec3(-l2.shear[k]);
      const Vec3 ref = history.at({std::min(a, b), std::max(a, b)});
      EXPECT_LT((h - ref).norm(), 1e-9 * kA);
      sliding += ref.norm() > 0;
    }
    EXPECT_GT(sliding, 10u);
  }
}

// Zoltan's RCB on a lopsided scene (both layers in a block of two columns and two rows, a fifth
// of the box in x and y, moving together at (10, 7) m/s through the periodic box, so that no cut
// stays even): the parts stay equal within two beads where the brick grid would give one rank all
// of them, the cuts following the block (a new cut whenever a part exceeds the mean by 5 %), and
// the trajectories are one process's.
TEST(DecompositionBalance, RcbCutsALopsidedSceneEvenly) {
  const parallel::Communicator world = parallel::Communicator::world();
  System alone = sliding_layers(2, 10, true, 2, 7), ranks = sliding_layers(2, 10, true, 2, 7);
  fibredem::Decomposition rcb;
  rcb.balance = fibredem::Decomposition::Balance::Rcb;
  rcb.imbalance = 1.05;
  ranks.distribute(world, rcb);
  const int steps = static_cast<int>(std::ceil(20 * kA / 10 / alone.dt()));
  int64_t rebalances = 0;  // the cuts are kept from one run to the next
  for (int run = 0; run < 4; ++run) {
    alone.run(steps / 4);
    ranks.run(steps / 4);
    rebalances += ranks.rank_load().rebalances;
    EXPECT_LT(largest_gap(alone, ranks), 1e-10);
    double most = static_cast<double>(ranks.rank_load().owned), all = most;
    world.max(&most, 1);
    world.sum(&all, 1);
    EXPECT_LE(most, std::ceil(all / world.size()) + 2) << "after run " << run;
  }
  if (world.distributed()) {
    EXPECT_GT(rebalances, 2);
  }
  if (world.rank() == 0)
    std::printf("%d ranks: %lld new cuts\n", world.size(), (long long)rebalances);
}

// RCB by measured time: bonded fibres in the left half of the box and as many loose spheres, out
// of each other's reach, in the right half, every bead at a random velocity of up to 5 m/s, cut
// anew whenever the measured times differ by 2 %: the weighted cuts (each rank's beads weighing
// its CPU time a bead) move beads between the ranks as the clocks say, and the trajectories stay
// one process's. The counts depend on the clocks (2 ranks: 64/64 to 39/89 measured), so they are
// printed, not asserted.
TEST(DecompositionBalance, TimeWeightedCutsKeepTheTrajectories) {
  const parallel::Communicator world = parallel::Communicator::world();
  auto scene = [] {
    System s = fibredem::testing::periodic_box(Vec3(40 * kA, 20 * kA, 10 * kA), 0.3);
    for (int f = 0; f < 8; ++f) {
      std::vector<Vec3> beads;
      for (int k = 0; k < 8; ++k)
        beads.push_back(Vec3((1.25 + 2.5 * f) * kA, (2 + 2 * k) * kA, 5 * kA));
      s.edit().add_fibre(beads, kA, 0);
    }
    for (int ix = 0; ix < 8; ++ix)
      for (int iy = 0; iy < 8; ++iy)
        s.edit().add_fibre({Vec3((21.25 + 2.5 * ix) * kA, (1.25 + 2.5 * iy) * kA, 5 * kA)}, kA, 0);
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> speed(-5, 5);
    for (Vec3& v : s.edit().beads.v) v = Vec3(speed(rng), speed(rng), speed(rng));
    s.edit_contact().skin = 0.1 * kA;
    s.edit_integration().threads = 1;
    s.set_up();
    return s;
  };
  System alone = scene(), ranks = scene();
  fibredem::Decomposition timed;
  timed.balance = fibredem::Decomposition::Balance::Rcb;
  timed.weights = fibredem::Decomposition::Weights::Time;
  timed.imbalance = 1.02;
  ranks.distribute(world, timed);
  for (int run = 0; run < 4; ++run) {
    alone.run(500);
    ranks.run(500);
    EXPECT_LT(largest_gap(alone, ranks), 1e-10);
  }
  EXPECT_GT(alone.neighbors().builds, 4);
  double fewest = static_cast<double>(ranks.rank_load().owned), most = fewest;
  fewest = -fewest;
  world.max(&fewest, 1);
  world.max(&most, 1);
  fewest = -fewest;
  if (world.rank() == 0)
    std::printf("%d ranks by time: %g to %g beads a rank, %lld list builds\n", world.size(), fewest,
                most, static_cast<long long>(alone.neighbors().builds));
}

// A rank may own nothing: one fibre in a corner of the fibre scene's box, 1 % into the floor.
TEST(DecompositionMigration, RanksWithoutBeads) {
  const parallel::Communicator world = parallel::Communicator::world();
  auto corner = [] {
    System s = fibredem::testing::periodic_box(Vec3(60 * kA, 60 * kA, 10 * kA), 0.3);
    std::vector<Vec3> beads;
    for (int k = 0; k < 5; ++k) beads.push_back(Vec3((3 + 2 * k) * kA, 3 * kA, 0.99 * kA));
    s.edit().add_fibre(beads, kA, 0);
    s.edit().walls = {PlaneWall{}};
    s.edit().gravity = Vec3(0, 0, -9.81e4);
    s.edit_contact().normal = NormalLaw::Linear;
    s.edit_integration().threads = 1;
    s.set_up();
    return s;
  };
  System alone = corner(), ranks = corner();
  ranks.distribute(world);
  for (int run = 0; run < 10; ++run) {
    alone.run(200);
    ranks.run(200);
    EXPECT_LT(largest_gap(alone, ranks), 1e-10);
    const Vec3 f = alone.scene().walls[0].force;
    EXPECT_LE((f - ranks.scene().walls[0].force).norm(), 1e-9 * f.norm());
  }
  EXPECT_GT(alone.scene().beads.x[0].z(), 1.5 * kA);  // it bounced off the floor
}

// A checkpoint written by a run on all ranks goes on on one process and on all ranks, each as the
// uninterrupted run on one process.
TEST(DecompositionRestart, ACheckpointGoesOnAtAnotherRankCount) {
  const parallel::Communicator world = parallel::Communicator::world();
  System alone = network(Scheme::SymplecticEuler), ranks = network(Scheme::SymplecticEuler);
  ranks.distribute(world);
  alone.run(600);
  ranks.run(300);
  const std::string path = ::testing::TempDir() + "decomposition_restart.h5";
  if (world.rank() == 0) checkpoint::save(path, ranks);
  double barrier = 0;
  world.max(&barrier, 1);
  System on_one = checkpoint::load(path), on_all = checkpoint::load(path);
  on_all.distribute(world);
  on_one.run(300);
  on_all.run(300);
  EXPECT_LT(largest_gap(alone, on_one), 1e-10);
  EXPECT_LT(largest_gap(alone, on_all), 1e-10);
  EXPECT_EQ(alone.scene().broken_bonds.size(), on_all.scene().broken_bonds.size());
  EXPECT_EQ(alone.neighbors().builds, on_all.neighbors().builds);
  world.max(&barrier, 1);
  if (world.rank() == 0) std::remove(path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  parallel::init_mpi(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
