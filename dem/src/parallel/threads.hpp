// OpenMP threading whose results depend only on the thread count: a loop runs over a
// fixed partition of its range into contiguous chunks, one per thread, and what the threads add
// to shared bead arrays goes to per-thread buffers that are added up in thread order. With one
// thread, or without OpenMP, each loop is the plain serial loop.
#pragma once
#include "fibredem/types.hpp"
#include <algorithm>
#include <utility>
#ifdef _OPENMP
#include <omp.h>
#endif

// Marks the loop bodies given to these helpers, so that GCC inlines them into both the serial
// and the threaded path and inlines the force kernels into them (else B1 ran 40 % slower).
#define FIBREDEM_LOOP_BODY __attribute__((flatten))

namespace fibredem::parallel {

// The threads of a run: `setting` if positive, else OMP_NUM_THREADS if it is set, else 1
// (always 1 without OpenMP).
int thread_count(int setting);

// The threads a loop over n items runs on: at most `threads`, and each with at least
// kMinPerThread items (a smaller share does not pay for waking a thread).
constexpr size_t kMinPerThread = 512;
inline int threads_for(size_t n, int threads) {
  return static_cast<int>(std::clamp<size_t>(n / kMinPerThread, 1, std::max(threads, 1)));
}

// Chunk t of T of [0, n): [n t / T, n (t + 1) / T).
inline std::pair<size_t, size_t> chunk(size_t n, int t, int T) {
  const size_t tt = static_cast<size_t>(t), TT = static_cast<size_t>(T);
  return {n * tt / TT, n * (tt + 1) / TT};
}

// body(t, T) on each thread t of the T that a team of `threads` gets.
template <class Body>
void for_threads(int threads, Body&& body) {
#ifdef _OPENMP
  if (threads > 1) {
#pragma omp parallel num_threads(threads)
    body(omp_get_thread_num(), omp_get_num_threads());
    return;
  }
#endif
  body(0, 1);
}

// body(t, begin, end) over the chunks of [0, n).
template <class Body>
void for_chunks(size_t n, int threads, Body&& body) {
  for_threads(threads_for(n, threads), [&](int t, int T) {
    const auto [begin, end] = chunk(n, t, T);
    body(t, begin, end);
  });
}

// The largest of body(begin, end) over the chunks of [0, n) (exact: independent of the threads).
template <class Body>
double max_over_chunks(size_t n, int threads, Body&& body) {
  double m = -kInfinity;
  for_chunks(n, threads, [&](int, size_t begin, size_t end) {
    const double v = body(begin, end);
#ifdef _OPENMP
#pragma omp critical(fibredem_max_over_chunks)
#endif
    m = std::max(m, v);
  });
  return m;
}

// Loops that add to two beads at once (bonds, contacts, segment drag): body(t, begin, end, f, tq)
// runs over the chunks of [0, n); thread 0 adds to `force` and `torque` themselves, thread t > 0
// to zeroed buffers of its own, which are then added to them bead by bead in thread order.
// `torque` is null when the loop adds no torques.
class Scatter {
 public:
  template <class Body>
  void run(size_t n, int threads, std::vector<Vec3>& force, std::vector<Vec3>* torque,
           Body&& body) {
    Vec3* const tq0 = torque ? torque->data() : nullptr;
    threads = threads_for(n, threads);
    if (threads <= 1) {
      body(0, size_t{0}, n, force.data(), tq0);
      return;
    }
    const size_t beads = force.size();
    f_.resize(threads - 1);
    t_.resize(threads - 1);
    for_threads(threads, [&](int t, int T) {
      Vec3* f = force.data();
      Vec3* tq = tq0;
      if (t > 0) {
        f = zeroed(f_[t - 1], beads);
        if (torque) tq = zeroed(t_[t - 1], beads);
      }
      const auto [begin, end] = chunk(n, t, T);
      body(t, begin, end, f, tq);
#ifdef _OPENMP
#pragma omp barrier
#endif
      const auto [lo, hi] = chunk(beads, t, T);
      for (int u = 0; u + 1 < T; ++u)
        for (size_t i = lo; i < hi; ++i) {
          force[i] += f_[u][i];
          if (torque) (*torque)[i] += t_[u][i];
        }
    });
  }

 private:
  static Vec3* zeroed(std::vector<Vec3>& v, size_t n) {
    v.assign(n, Vec3::Zero());
    return v.data();
  }
  std::vector<std::vector<Vec3>> f_, t_;  // buffers of threads 1, 2, …
};

}  // namespace fibredem::parallel
