#include "threads.hpp"
#include <cstdlib>

namespace fibredem::parallel {

int thread_count(int setting) {
#ifdef _OPENMP
  if (setting > 0) return setting;
  return std::getenv("OMP_NUM_THREADS") ? omp_get_max_threads() : 1;
#else
  return 1;
#endif
}

}  // namespace fibredem::parallel
