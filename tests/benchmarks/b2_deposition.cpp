// B2: 500 fibres × 20 beads settling under gravity onto a floor, fibre–fibre contacts
// with friction (linear k_n = πE_t a/2), periodic in x and y. Prints bead-steps per second by
// the wall clock and by the process CPU time (all threads), memory per bead and the time split
// (bench_timing.hpp). Under mpirun the scene is decomposed over the ranks (docs/parallel.md) and
// rank 0 prints; the time split is then that of the whole scene on one process.
//   usage: b2_deposition [steps=2000] [fibres=500] [threads=1]
#include "bench_timing.hpp"
#include "fibredem/integrate/system.hpp"
#include <cstdio>
#include <cstdlib>
#include <random>

using namespace fibredem;

int main(int argc, char** argv) {
  parallel::init_mpi(argc, argv);
  const parallel::Communicator world = parallel::Communicator::world();
  const int steps = argc > 1 ? std::atoi(argv[1]) : 2000;
  const int fibres = argc > 2 ? std::atoi(argv[2]) : 500;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 1;
  const int beads = 20;
  const double a = 10e-6, l = 2 * a, side = 2e-3 * std::sqrt(fibres / 500.0), height = 1e-3;
  System s;
  Material m;
  m.youngs_modulus = 30e9;
  m.shear_modulus = 11.5e9;
  m.transverse_modulus = 1.1e9;
  m.restitution = 0.5;
  m.friction = 0.3;
  s.edit().add_material(m);
  s.edit().domain.lo = Vec3(0, 0, 0);
  s.edit().domain.hi = Vec3(side, side, height + 0.2e-3);
  s.edit().domain.periodic[0] = s.edit().domain.periodic[1] = true;
  // Fibres on a jittered lattice of layers, in-plane orientation random, no initial overlap.
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> u(0, 1);
  const int per_layer = std::max(1, static_cast<int>(side / (beads * l * 1.05)));
  int placed = 0;
  for (int layer = 0; placed < fibres; ++layer)
    for (int gx = 0; gx < per_layer && placed < fibres; ++gx)
      for (int gy = 0; gy < per_layer && placed < fibres; ++gy, ++placed) {
        const double phi = 2 * kPi * u(rng);
        const Vec3 c(side * (gx + 0.5) / per_layer, side * (gy + 0.5) / per_layer,
                     3 * a + layer * 3 * a);
        std::vector<Vec3> centres;
        for (int k = 0; k < beads; ++k)
          centres.push_back(c +
                            (k - 0.5 * (beads - 1)) * l * Vec3(std::cos(phi), std::sin(phi), 0));
        s.edit().add_fibre(centres, a, 0);
      }
  s.edit().gravity = Vec3(0, 0, -9.81);
  s.edit_contact().normal = NormalLaw::Linear;
  PlaneWall floor;
  floor.name = "wire";
  s.edit().walls.push_back(floor);
  s.edit_integration().threads = threads;
  s.set_up();
  s.distribute(world);
  if (world.rank() > 0) std::freopen("/dev/null", "w", stdout);
  const TimeStepEstimate est = s.estimate_time_step();
  std::printf("critical step %.3g s (%s)\n", est.dt_critical, est.limited_by.c_str());
  s.run(100);  // warm-up
  bench::TimedRun timed(threads, std::max(1, steps / 10));
  for (int c = 0; c < 10; ++c) timed.run(s, (c + 1) * steps / 10 - c * steps / 10);
  timed.finish(s);
  std::printf("B2 deposition: %zu beads, %zu bonds, %zu pairs in list, dt %.3g s, kernels: %s\n",
              s.scene().beads.size(), s.scene().bonds.size(), s.neighbors().size(), s.dt(),
              s.kernel_description().c_str());
  std::printf(
      "B2 %d steps on %d rank%s × %d thread%s in %.3f s (%.3f s CPU): %.3g bead-steps/s (wall "
      "clock), %.3g (CPU time), %lld list builds\n",
      steps, world.size(), world.size() == 1 ? "" : "s", threads, threads == 1 ? "" : "s",
      timed.wall(), timed.cpu(), timed.bead_steps() / timed.wall(),
      timed.bead_steps() / timed.cpu(), static_cast<long long>(timed.builds()));
  std::printf("memory per bead: %.0f bytes\n", bench::memory_per_bead(s));
  timed.print(stdout);
  bench::print_rank_loads(world, s);
  return 0;
}
