#include "fibredem/parallel/communicator.hpp"
#include "fibredem/types.hpp"
#include <cstdlib>
#include <fmt/format.h>
// The C interface only (Open MPI and MPICH otherwise pull in their C++ bindings).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <numeric>

namespace fibredem::parallel {

namespace {

MPI_Comm comm_of(int handle) { return MPI_Comm_f2c(handle); }

void check(int code, const char* call) {
  if (code != MPI_SUCCESS) throw Error(fmt::format("MPI error in {} (code {})", call, code));
}

bool started_by_launcher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr;
}

}  // namespace

void init_mpi(int& argc, char**& argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised || !started_by_launcher()) return;
  check(MPI_Init(&argc, &argv), "MPI_Init");
  // An error on one rank is reported by every rank and ends the run (Communicator::
  // first_message), so MPI's own errors return codes instead of aborting without a message.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  std::atexit([] {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) MPI_Finalize();
  });
}

Communicator Communicator::world() {
  Communicator c;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) return c;
  c.handle_ = MPI_Comm_c2f(MPI_COMM_WORLD);
  MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
  return c;
}

void Communicator::max(double* values, int n) const {
  if (size_ > 1)
    check(MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_MAX, comm_of(handle_)),
          "MPI_Allreduce");
}

void Communicator::sum(double* values, int n) const {
  if (size_ > 1)
    check(MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, comm_of(handle_)),
          "MPI_Allreduce");
}

std::vector<char> Communicator::all_gather(const std::vector<char>& mine,
                                           std::vector<size_t>* counts) const {
  if (size_ == 1) {
    if (counts) *counts = {mine.size()};
    return mine;
  }
  long long n = static_cast<long long>(mine.size());
  std::vector<long long> sizes(size_);
  check(MPI_Allgather(&n, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, comm_of(handle_)),
        "MPI_Allgather");
  std::vector<int> count(size_), offset(size_);
  long long total = 0;
  for (int r = 0; r < size_; ++r) {
    if (sizes[r] > (1LL << 31) - 1 || total > (1LL << 31) - 1)
      throw Error("a gathered message exceeds 2 GiB (MPI's int counts)");
    count[r] = static_cast<int>(sizes[r]);
    offset[r] = static_cast<int>(total);
    total += sizes[r];
  }
  std::vector<char> all(static_cast<size_t>(total));
  check(MPI_Allgatherv(mine.data(), count[rank_], MPI_BYTE, all.data(), count.data(), offset.data(),
                       MPI_BYTE, comm_of(handle_)),
        "MPI_Allgatherv");
  if (counts) counts->assign(sizes.begin(), sizes.end());
  return all;
}

std::vector<std::vector<char>> Communicator::all_to_all(
    const std::vector<std::vector<char>>& sends) const {
  if (size_ == 1) return sends;
  std::vector<int> scount(size_), rcount(size_), soff(size_), roff(size_);
  for (int r = 0; r < size_; ++r) scount[r] = static_cast<int>(sends[r].size());
  check(MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, comm_of(handle_)),
        "MPI_Alltoall");
  std::exclusive_scan(scount.begin(), scount.end(), soff.begin(), 0);
  std::exclusive_scan(rcount.begin(), rcount.end(), roff.begin(), 0);
  std::vector<char> out(soff.back() + scount.back()), in(roff.back() + rcount.back());
  for (int r = 0; r < size_; ++r)
    std::copy(sends[r].begin(), sends[r].end(), out.begin() + soff[r]);
  check(MPI_Alltoallv(out.data(), scount.data(), soff.data(), MPI_BYTE, in.data(), rcount.data(),
                      roff.data(), MPI_BYTE, comm_of(handle_)),
        "MPI_Alltoallv");
  std::vector<std::vector<char>> got(size_);
  for (int r = 0; r < size_; ++r)
    got[r].assign(in.begin() + roff[r], in.begin() + roff[r] + rcount[r]);
  return got;
}

void Communicator::exchange(const std::vector<int>& to,
                            const std::vector<std::vector<double>>& send,
                            const std::vector<int>& from,
                            std::vector<std::vector<double>>& recv) const {
  std::vector<MPI_Request> requests(to.size() + from.size());
  const MPI_Comm comm = comm_of(handle_);
  for (size_t k = 0; k < from.size(); ++k)
    check(MPI_Irecv(recv[k].data(), static_cast<int>(recv[k].size()), MPI_DOUBLE, from[k], 0, comm,
                    &requests[k]),
          "MPI_Irecv");
  for (size_t k = 0; k < to.size(); ++k)
    check(MPI_Isend(send[k].data(), static_cast<int>(send[k].size()), MPI_DOUBLE, to[k], 0, comm,
                    &requests[from.size() + k]),
          "MPI_Isend");
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE),
        "MPI_Waitall");
}

std::string Communicator::first_message(const std::string& mine) const {
  if (size_ == 1) return mine;
  std::vector<size_t> counts;
  const std::vector<char> all = all_gather(std::vector<char>(mine.begin(), mine.end()), &counts);
  size_t at = 0;
  for (size_t n : counts) {
    if (n > 0) return std::string(all.begin() + at, all.begin() + at + n);
    at += n;
  }
  return {};
}

void Communicator::abort(int code) const {
  if (size_ > 1) MPI_Abort(comm_of(handle_), code);
  std::exit(code);
}

}  // namespace fibredem::parallel
