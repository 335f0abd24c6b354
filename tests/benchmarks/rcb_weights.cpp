// RCB by bead counts against RCB by measured time (docs/parallel.md, "Weights by measured time"),
// on a scene whose beads cost unequally: B1's glass beads (b1_material.hpp), no gravity, periodic
// in x, y and z; in x < 40 mm a block of 20 × 10 straight fibres along x, each of 20 beads 1.99 mm
// apart (19 beam bonds), touching the four beside it (overlaps of 0.01 mm: Hertz contacts with
// friction every step); beyond it 4000 loose beads 4 mm apart (80 in x, 10 × 5 in y and z) moving
// at up to 0.05 m/s, which touch nothing. By counts RCB cuts at the block's edge, and the rank with
// the block does most of the work; by time the cut moves into the block. Under mpirun (2 ranks):
//
//   mpirun -np 2 rcb_weights [--weights beads|time] [--steps N]      (default time, 5000)
//
// Runs 1000 steps (the cuts settle), then the timed N steps; prints bead-steps per second by the
// wall clock and each rank's load.
#include "b1_material.hpp"
#include "bench_timing.hpp"
#include "fibredem/integrate/system.hpp"
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

using namespace fibredem;

namespace {

constexpr double kPitch = 1.99e-3, kGas = 4e-3;
constexpr int kBlock = 20, kLayers = 10, kGasX = 80, kGasY = 10, kGasZ = 5;

System make_scene() {
  System s;
  const int mat = bench::add_b1_glass(s);
  const double block = kBlock * kPitch;
  s.edit().domain.lo = Vec3(0, 0, 0);
  s.edit().domain.hi = Vec3(block + kGasX * kGas, block, kLayers * kPitch);
  for (bool& p : s.edit().domain.periodic) p = true;
  for (int k = 0; k < kLayers; ++k)
    for (int j = 0; j < kBlock; ++j) {
      std::vector<Vec3> fibre;
      for (int i = 0; i < kBlock; ++i)
        fibre.push_back(Vec3((i + 0.5) * kPitch, (j + 0.5) * kPitch, (k + 0.5) * kPitch));
      s.edit().add_fibre(fibre, bench::kB1Radius, mat);
    }
  const double dy = block / kGasY, dz = kLayers * kPitch / kGasZ;
  for (int k = 0; k < kGasZ; ++k)
    for (int j = 0; j < kGasY; ++j)
      for (int i = 0; i < kGasX; ++i)
        s.edit().add_fibre({Vec3(block + (i + 0.5) * kGas, (j + 0.5) * dy, (k + 0.5) * dz)},
                           bench::kB1Radius, mat);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> speed(-0.05, 0.05);
  for (size_t b = kBlock * kBlock * kLayers; b < s.scene().beads.size(); ++b)
    s.edit().beads.v[b] = Vec3(speed(rng), speed(rng), speed(rng));
  s.edit_integration().threads = 1;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  parallel::init_mpi(argc, argv);
  const parallel::Communicator world = parallel::Communicator::world();
  if (world.rank() > 0) std::freopen("/dev/null", "w", stdout);
  int64_t steps = 5000;
  Decomposition d;
  d.balance = Decomposition::Balance::Rcb;
  d.weights = Decomposition::Weights::Time;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--steps") && k + 1 < argc) {
      steps = std::atoll(argv[++k]);
    } else if (!std::strcmp(argv[k], "--weights") && k + 1 < argc) {
      const char* w = argv[++k];
      if (!std::strcmp(w, "beads"))
        d.weights = Decomposition::Weights::Beads;
      else if (std::strcmp(w, "time"))
        steps = -1;
    } else {
      steps = -1;
    }
  }
  if (steps < 1) {
    std::fprintf(stderr, "usage: %s [--weights beads|time] [--steps N]\n", argv[0]);
    return 2;
  }
  System s = make_scene();
  const double beads = static_cast<double>(s.scene().beads.size());
  s.set_up();
  s.distribute(world, d);
  s.run(1000);
  double sync = 0;
  world.max(&sync, 1);  // the ranks start together
  const auto t0 = bench::Clock::now();
  s.run(steps);
  double wall = bench::seconds(t0, bench::Clock::now());
  world.max(&wall, 1);  // the slowest rank's
  std::printf("RCB by %s, %d ranks: %.0f beads, %lld steps in %.3f s\n",
              d.weights == Decomposition::Weights::Time ? "time" : "beads", world.size(), beads,
              static_cast<long long>(steps), wall);
  std::printf("bead-steps per second: %.4e (wall clock)\n",
              beads * static_cast<double>(steps) / wall);
  bench::print_rank_loads(world, s);
  return 0;
}
