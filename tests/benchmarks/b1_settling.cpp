// Benchmark B1, granular settling (docs/benchmarks.md): 10,000 spheres (radius 1 mm,
// 2500 kg/m³, E = 5 MPa, ν = 0.45, restitution 0.3, friction 0.5) on a simple-cubic lattice of
// 2.5 mm (20 × 20 × 25, first layer at z = 1.25 mm, jittered in x and y by up to 0.1 mm, fixed
// seed) in a 50 × 50 mm box periodic in x and y, falling under gravity onto a flat wall at z = 0;
// Hertz with tangential history, velocity Verlet (as LIGGGHTS' fix nve/sphere), dt = 2e-5 s,
// 10,000 steps, no output during the run.
//
// Prints bead-steps per second of the timed run (System::run only; by the wall clock and by the
// process CPU time, which a busy shared machine disturbs far less), memory per bead, the split
// of the time between neighbour search, contacts, walls and integration, and the final bed (mean
// centre height, top layer, kinetic energy). The split is estimated without touching the run
// (bench_timing.hpp): before and after each tenth of the run, a copy of the scene times (CPU
// time) one neighbour-list build and each force loop; their means are scaled by the builds and
// steps of that tenth; integration and the rest is what remains of the measured run time.
//
// Under mpirun the scene is decomposed over the ranks (docs/parallel.md) and rank 0 prints; the
// time split is then that of the whole scene on one process.
//
//   b1_settling [--steps N] [--threads N] [--rcb] [--write-data FILE] [--final FILE] [--checkpoint FILE]
//     --threads N        OpenMP threads (integration.threads; default 1)
//     --rcb              on ranks: Zoltan's RCB cuts (rebalanced at 1.1), not the brick grid
//     --write-data FILE  also write the initial spheres as a LIGGGHTS data file (in.b1 reads it)
//     --final FILE       write the final positions (id x y z vx vy vz), ids from 1 as LIGGGHTS
//     --checkpoint FILE  write the final state as a checkpoint (the settled bed of skips.sh)
#include "b1_material.hpp"
#include "bench_timing.hpp"
#include "fibredem/io/output.hpp"
#include "fibredem/integrate/system.hpp"
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <random>
#include <string>

using namespace fibredem;
using bench::Clock;
using bench::seconds;

namespace {

constexpr double kRadius = bench::kB1Radius, kRho = bench::kB1Density, kPitch = 2.5e-3,
                 kBox = 50e-3, kTop = 70e-3;
constexpr int kNx = 20, kNy = 20, kNz = 25;

System make_scene() {
  System s;
  const int mat = bench::add_b1_glass(s);
  s.edit().gravity = Vec3(0, 0, -9.81);
  s.edit().domain.lo = Vec3(0, 0, 0);
  s.edit().domain.hi = Vec3(kBox, kBox, kTop);
  s.edit().domain.periodic[0] = s.edit().domain.periodic[1] = true;
  std::mt19937_64 rng(10007);
  std::uniform_real_distribution<double> jitter(-0.1e-3, 0.1e-3);
  for (int k = 0; k < kNz; ++k)
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        const double x = (i + 0.5) * kPitch + jitter(rng);
        const double y = (j + 0.5) * kPitch + jitter(rng);
        s.edit().add_fibre({Vec3(x, y, 1.25e-3 + k * kPitch)}, kRadius, mat);
      }
  PlaneWall floor;
  floor.name = "floor";
  floor.material = mat;
  s.edit().walls.push_back(floor);
  return s;
}

void write_data(const System& s, const char* path) {
  FILE* f = std::fopen(path, "w");
  if (!f) {
    std::perror(path);
    std::exit(2);
  }
  std::fprintf(f,
               "LIGGGHTS data file: FibreNet benchmark B1 (tests/benchmarks/b1_settling.cpp)\n\n");
  std::fprintf(f, "%zu atoms\n1 atom types\n\n", s.scene().beads.size());
  std::fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms\n\n",
               s.scene().domain.lo.x(), s.scene().domain.hi.x(), s.scene().domain.lo.y(),
               s.scene().domain.hi.y(), s.scene().domain.lo.z(), s.scene().domain.hi.z());
  for (size_t k = 0; k < s.scene().beads.size(); ++k) {
    const Vec3& x = s.scene().beads.x[k];
    std::fprintf(f, "%lld 1 %.17g %.17g %.17g %.17g %.17g\n",
                 static_cast<long long>(s.scene().beads.gid[k] + 1), 2 * s.scene().beads.radius[k],
                 kRho, x.x(), x.y(), x.z());
  }
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  parallel::init_mpi(argc, argv);
  const parallel::Communicator world = parallel::Communicator::world();
  if (world.rank() > 0) std::freopen("/dev/null", "w", stdout);
  int64_t steps = 10000;
  int threads = 1;
  const char* data = nullptr;
  const char* final_path = nullptr;
  const char* checkpoint_path = nullptr;
  Decomposition decomposition;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--steps") && k + 1 < argc)
      steps = std::atoll(argv[++k]);
    else if (!std::strcmp(argv[k], "--threads") && k + 1 < argc)
      threads = std::atoi(argv[++k]);
    else if (!std::strcmp(argv[k], "--write-data") && k + 1 < argc)
      data = argv[++k];
    else if (!std::strcmp(argv[k], "--final") && k + 1 < argc)
      final_path = argv[++k];
    else if (!std::strcmp(argv[k], "--checkpoint") && k + 1 < argc)
      checkpoint_path = argv[++k];
    else if (!std::strcmp(argv[k], "--rcb"))
      decomposition.balance = Decomposition::Balance::Rcb;
    else {
      std::fprintf(stderr,
                   "usage: %s [--steps N] [--threads N] [--rcb] [--write-data FILE] [--final FILE] "
                   "[--checkpoint FILE]\n",
                   argv[0]);
      return 2;
    }
  }

  System s = make_scene();
  if (data) write_data(s, data);
  const size_t N = s.scene().beads.size();
  const auto t_setup = Clock::now();
  s.edit_integration().threads = threads;
  s.set_up();
  s.distribute(world, decomposition);
  std::printf(
      "B1 FibreNet: %zu spheres, %lld steps, dt = %.3g s, %s, kernels: %s, %d rank%s × %d "
      "thread%s\n",
      N, static_cast<long long>(steps), s.dt(), "velocity Verlet", s.kernel_description().c_str(),
      world.size(), world.size() == 1 ? "" : "s", threads, threads == 1 ? "" : "s");
  std::printf("set-up: %.3f s\n", seconds(t_setup, Clock::now()));

  // The timed run, in ten chunks; the phases are sampled on a copy before and after each chunk.
  const int chunks = steps >= 10 ? 10 : 1;
  bench::TimedRun timed(threads, steps / chunks);
  int64_t done = 0;
  for (int c = 0; c < chunks; ++c) {
    const int64_t n = (c + 1) * steps / chunks - done;
    timed.run(s, n);
    done += n;
  }
  timed.finish(s);

  // The bed: mean centre height, top layer (mean of the 400 highest centres, plus a), energies.
  std::vector<double> z(N);
  double ke = 0;
  const double mass = s.scene().beads.mass[0], inertia = s.scene().beads.inertia[0];
  for (size_t k = 0; k < N; ++k) {
    z[k] = s.scene().beads.x[k].z();
    ke += 0.5 * mass * s.scene().beads.v[k].squaredNorm() +
          0.5 * inertia * s.scene().beads.w[k].squaredNorm();
  }
  std::sort(z.begin(), z.end());
  const double mean_z = std::accumulate(z.begin(), z.end(), 0.0) / static_cast<double>(N);
  const size_t layer = static_cast<size_t>(kNx * kNy);
  const double top =
      std::accumulate(z.end() - layer, z.end(), 0.0) / static_cast<double>(layer) + kRadius;
  size_t contacts = 0;
  for (size_t n = 0; n < s.neighbors().size(); ++n) {
    const int i = s.neighbors().i[n], j = s.neighbors().j[n];
    if (s.scene().domain.minimum_image(s.scene().beads.x[i] - s.scene().beads.x[j]).norm() <
        s.scene().beads.radius[i] + s.scene().beads.radius[j])
      ++contacts;
  }

  std::printf(
      "run: %.3f s wall, %.3f s CPU for %lld steps, %lld neighbour builds, %zu pairs in "
      "the list, %zu contacts at the end\n",
      timed.wall(), timed.cpu(), static_cast<long long>(steps),
      static_cast<long long>(s.neighbors().builds), s.neighbors().size(), contacts);
  std::printf(
      "memory per bead: %.0f bytes (bead arrays, neighbour list with history, wall history)\n",
      bench::memory_per_bead(s));
  timed.print(stdout);
  bench::print_rank_loads(world, s);
  std::printf(
      "final bed: mean height %.4f mm, top layer %.4f mm, max centre %.4f mm, "
      "kinetic energy %.4e J\n",
      1e3 * mean_z, 1e3 * top, 1e3 * z.back(), ke);

  if (checkpoint_path && world.rank() == 0) checkpoint::save(checkpoint_path, s);
  if (final_path && world.rank() == 0) {
    FILE* f = std::fopen(final_path, "w");
    if (!f) {
      std::perror(final_path);
      return 2;
    }
    for (size_t k = 0; k < N; ++k)
      std::fprintf(f, "%lld %.10e %.10e %.10e %.6e %.6e %.6e\n",
                   static_cast<long long>(s.scene().beads.gid[k] + 1), s.scene().beads.x[k].x(),
                   s.scene().beads.x[k].y(), s.scene().beads.x[k].z(), s.scene().beads.v[k].x(),
                   s.scene().beads.v[k].y(), s.scene().beads.v[k].z());
    std::fclose(f);
  }
  return 0;
}
